#pragma once
/// \file
/// \brief Internal helpers of trav::drive: trav's one YAML field reader (src/common/YamlFields.h) under
/// drive's name, and the field kinds only drive.yaml has (class ids).

#include "../common/YamlFields.h"

#include <yaml-cpp/yaml.h>

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace trav::drive::detail
{
    using yaml_file::YamlFields;

    /// \brief Loads a YAML file. \throws InputError naming the file (and line/column for syntax errors).
    YAML::Node loadYamlFile(const std::string &path);

    /// \brief A class id: an integer scalar in [0, 65535], or std::nullopt.
    std::optional<std::uint16_t> parseClassId(const YAML::Node &node);
    /// \brief The required list `key` of `fields` of class ids (integers in [0, 65535]); may be empty.
    std::vector<std::uint16_t> requireIdList(const YamlFields &fields, const std::string &key);
}  // namespace trav::drive::detail
