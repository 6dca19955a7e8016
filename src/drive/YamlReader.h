#pragma once
/// \file
/// \brief Internal helpers of trav::drive: validated reading of YAML fields with messages that name the
/// file and the field ("<file>: <prefix><key>: <why>"). The approach of trav::io's YamlFields, with the
/// field-path message format of drive.yaml and a few more field kinds.

#include <yaml-cpp/yaml.h>

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace trav::drive::detail
{
    /// \brief Loads a YAML file. \throws InputError naming the file (and line/column for syntax errors).
    YAML::Node loadYamlFile(const std::string &path);

    /// \brief The fields of one YAML mapping, read with checks; every error names the file and the field.
    class YamlFields
    {
    public:
        /// \param node the mapping; \param file the YAML file (for messages);
        /// \param prefix the mapping's own field path ("" for the document, "vehicle", "cameras[0]")
        /// \throws InputError when `node` is not a mapping.
        YamlFields(YAML::Node node, std::string file, std::string prefix = "");

        /// \brief The mapping itself.
        const YAML::Node &node() const
        {
            return node_;
        }
        /// \brief Whether the key is present with a non-null value.
        bool has(const std::string &key) const;
        /// \brief The fields of a required nested mapping.
        YamlFields requireMapping(const std::string &key) const;
        /// \brief A required sequence (its elements unchecked).
        YAML::Node requireSequence(const std::string &key) const;

        /// \brief A required non-empty scalar string.
        std::string requireString(const std::string &key) const;
        /// \brief A required finite number.
        double requireNumber(const std::string &key) const;
        /// \brief An optional finite number.
        std::optional<double> optionalNumber(const std::string &key) const;
        /// \brief A required integer.
        long long requireInteger(const std::string &key) const;
        /// \brief A required list of exactly `count` finite numbers.
        std::vector<double> requireNumberList(const std::string &key, std::size_t count) const;
        /// \brief A required list of class ids (integers in [0, 65535]); may be empty.
        std::vector<std::uint16_t> requireIdList(const std::string &key) const;

        /// \brief Fails on the first key that is not in `known` (usually a typo).
        void rejectUnknownKeys(const std::vector<std::string> &known) const;

        /// \brief The message prefix of a field: "<file>: <prefix>.<key>".
        std::string where(const std::string &key) const;
        /// \brief Throws InputError("<file>: <prefix>.<key>: <why>").
        [[noreturn]] void fail(const std::string &key, const std::string &why) const;

    private:
        YAML::Node requireScalar(const std::string &key, const char *expected) const;

        YAML::Node node_;
        std::string file_;
        std::string prefix_;
    };

    /// \brief A class id: an integer scalar in [0, 65535], or std::nullopt.
    std::optional<std::uint16_t> parseClassId(const YAML::Node &node);
}  // namespace trav::drive::detail
