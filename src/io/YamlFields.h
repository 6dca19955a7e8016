#pragma once
/// \file
/// \brief Internal helpers of trav::io: loading a map YAML file, trav's one YAML field reader
/// (src/common/YamlFields.h) under io's name, and writing numbers and strings into YAML text.

#include "../common/YamlFields.h"

#include <yaml-cpp/yaml.h>

#include <string>

namespace trav::io::detail
{
    /// \brief Loads a YAML file. \throws InputError naming the file (and line/column for syntax errors).
    YAML::Node loadYamlFile(const std::string &path, const std::string &what);

    using yaml_file::YamlFields;

    /// \brief The shortest text that reads back as exactly the same double.
    std::string formatNumber(double value);
    /// \brief A double-quoted YAML string.
    std::string quoted(const std::string &text);
}  // namespace trav::io::detail
