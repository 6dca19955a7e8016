#pragma once
/// \file
/// \brief Internal helpers of trav::io: validated reading of YAML fields with messages that name the file
/// and the field, and writing numbers and strings into YAML text.

#include <yaml-cpp/yaml.h>

#include <string>
#include <vector>

namespace trav::io::detail
{
    /// \brief Loads a YAML file. \throws InputError naming the file (and line/column for syntax errors).
    YAML::Node loadYamlFile(const std::string &path, const std::string &what);

    /// \brief The fields of one YAML mapping, read with checks; every error names the file and the field.
    class YamlFields
    {
    public:
        /// \param node the mapping; \param file the YAML file (for messages);
        /// \param prefix prepended to field names in messages, e.g. "trav."
        YamlFields(YAML::Node node, std::string file, std::string prefix = "");

        bool has(const std::string &key) const;
        YAML::Node node(const std::string &key) const;

        /// \brief A required non-empty scalar string.
        std::string requireString(const std::string &key) const;
        /// \brief A required finite number.
        double requireNumber(const std::string &key) const;
        /// \brief A required list of exactly `count` finite numbers.
        std::vector<double> requireNumberList(const std::string &key, std::size_t count) const;
        /// \brief A required boolean given as an integer (non-zero = true) or a YAML boolean, like nav2's
        /// `negate`.
        bool requireIntOrBool(const std::string &key) const;

        /// \brief Throws InputError("<file>: field '<prefix><key>': <why>").
        [[noreturn]] void fail(const std::string &key, const std::string &why) const;

    private:
        YAML::Node requireScalar(const std::string &key, const char *expected) const;

        YAML::Node node_;
        std::string file_;
        std::string prefix_;
    };

    /// \brief The shortest text that reads back as exactly the same double.
    std::string formatNumber(double value);
    /// \brief A double-quoted YAML string.
    std::string quoted(const std::string &text);
}  // namespace trav::io::detail
