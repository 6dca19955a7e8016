#pragma once
/// \file
/// \brief Reading the fields of a YAML mapping with checks, the one way trav does it (private, header only:
/// io, drive and learning include it, learning also when it builds alone). Every error is an InputError
/// "<file>: field '<path>': <why>", the path the field's place in the document ("trav.lethal",
/// "cameras[0].K", "loss.tau").

#include "trav/core/Error.h"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <cstddef>
#include <optional>
#include <set>
#include <string>
#include <utility>
#include <vector>

namespace trav::yaml_file
{
    /// \brief The fields of one YAML mapping.
    class YamlFields
    {
    public:
        /// \param node the mapping; \param file the YAML file (for messages); \param path the mapping's own
        /// place in the document ("" for the document itself, "vehicle", "cameras[0]").
        /// \throws InputError when `node` is not a mapping.
        YamlFields(YAML::Node node, std::string file, std::string path = "")
          : node_(std::move(node)), file_(std::move(file)), path_(std::move(path))
        {
            if (!node_.IsMap())
                throw InputError(file_ + ": " + (path_.empty() ? "the document" : "field '" + path_ + "'") +
                                 " must be a mapping of keys to values");
        }

        /// \brief The mapping itself.
        const YAML::Node &node() const
        {
            return node_;
        }
        /// \brief The value of `key` (undefined when absent), marked as read.
        YAML::Node node(const std::string &key) const
        {
            read_.insert(key);
            return node_[key];
        }
        /// \brief Whether the key is present with a non-null value.
        bool has(const std::string &key) const
        {
            const YAML::Node value = node(key);
            return value.IsDefined() && !value.IsNull();
        }

        /// \brief "<file>: field '<path>.<key>'".
        std::string where(const std::string &key) const
        {
            return file_ + ": field '" + pathOf(key) + "'";
        }
        /// \brief Throws InputError("<file>: field '<path>.<key>': <why>").
        [[noreturn]] void fail(const std::string &key, const std::string &why) const
        {
            throw InputError(where(key) + ": " + why);
        }

        /// \brief The fields of a required nested mapping.
        YamlFields requireMapping(const std::string &key) const
        {
            if (!has(key))
                fail(key, "missing (required: a mapping)");
            const YAML::Node value = node(key);
            if (!value.IsMap())
                fail(key, std::string("wrong type: expected a mapping, got a ") + kindOf(value));
            return YamlFields(value, file_, pathOf(key));
        }
        /// \brief The fields of an optional nested mapping (an empty one when absent or null).
        YamlFields optionalMapping(const std::string &key) const
        {
            if (!has(key))
                return YamlFields(YAML::Node(YAML::NodeType::Map), file_, pathOf(key));
            return requireMapping(key);
        }
        /// \brief A required sequence (its elements unchecked).
        YAML::Node requireSequence(const std::string &key) const
        {
            if (!has(key))
                fail(key, "missing (required: a list)");
            const YAML::Node value = node(key);
            if (!value.IsSequence())
                fail(key, std::string("wrong type: expected a list, got a ") + kindOf(value));
            return value;
        }

        /// \brief A required non-empty scalar string.
        std::string requireString(const std::string &key) const
        {
            const std::string text = requireScalar(key, "a string").Scalar();
            if (text.empty())
                fail(key, "must not be empty");
            return text;
        }
        /// \brief A required finite number.
        double requireNumber(const std::string &key) const
        {
            const YAML::Node value = requireScalar(key, "a number");
            double number = 0.0;
            try
            {
                number = value.as<double>();
            }
            catch (const YAML::Exception &)
            {
                fail(key, "wrong type: expected a number, got '" + value.Scalar() + "'");
            }
            if (!std::isfinite(number))
                fail(key, "must be finite, got '" + value.Scalar() + "'");
            return number;
        }
        /// \brief An optional finite number.
        std::optional<double> optionalNumber(const std::string &key) const
        {
            if (!has(key))
                return std::nullopt;
            return requireNumber(key);
        }
        /// \brief A required integer (no decimal point or exponent).
        long long requireInteger(const std::string &key) const
        {
            const YAML::Node value = requireScalar(key, "an integer");
            const std::optional<long long> number = integerOf(value);
            if (!number)
                fail(key, "wrong type: expected an integer, got '" + value.Scalar() + "'");
            return *number;
        }
        /// \brief A required list of exactly `count` finite numbers.
        std::vector<double> requireNumberList(const std::string &key, std::size_t count) const
        {
            const std::string expected = "a list of " + std::to_string(count) + " numbers";
            if (!has(key))
                fail(key, "missing (required: " + expected + ")");
            const YAML::Node value = node(key);
            if (!value.IsSequence())
                fail(key, "wrong type: expected " + expected + ", got a " + kindOf(value));
            if (value.size() != count)
                fail(key, "expected " + expected + ", got " + std::to_string(value.size()) + " elements");
            std::vector<double> numbers;
            for (std::size_t i = 0; i < count; ++i)
            {
                const std::string element = "element " + std::to_string(i);
                if (!value[i].IsScalar())
                    fail(key, element + " is not a number");
                double number = 0.0;
                try
                {
                    number = value[i].as<double>();
                }
                catch (const YAML::Exception &)
                {
                    fail(key, element + " is not a number: '" + value[i].Scalar() + "'");
                }
                if (!std::isfinite(number))
                    fail(key, element + " must be finite, got '" + value[i].Scalar() + "'");
                numbers.push_back(number);
            }
            return numbers;
        }
        /// \brief A required boolean given as an integer (non-zero = true) or a YAML boolean, like nav2's
        /// `negate`.
        bool requireIntOrBool(const std::string &key) const
        {
            const YAML::Node value = requireScalar(key, "an integer or a boolean");
            try
            {
                return value.as<int>() != 0;  // nav2: as<int>, then as<bool>
            }
            catch (const YAML::Exception &)
            {
            }
            try
            {
                return value.as<bool>();
            }
            catch (const YAML::Exception &)
            {
                fail(key, "wrong type: expected an integer (0 or 1) or a boolean, got '" + value.Scalar() + "'");
            }
        }
        /// \brief Reads an optional field into `value` with yaml-cpp's conversion to T, leaving `value` as it
        /// is when the key is absent. \return whether the key was present.
        template <typename T>
        bool read(const std::string &key, T &value) const
        {
            if (!has(key))
                return false;
            const YAML::Node field = node(key);
            try
            {
                value = field.as<T>();
            }
            catch (const YAML::Exception &)
            {
                fail(key, "wrong value" + (field.IsScalar() ? " '" + field.Scalar() + "'" : std::string()));
            }
            return true;
        }

        /// \brief Fails on the first key that is not in `known` (usually a typo).
        void rejectUnknownKeys(const std::vector<std::string> &known) const
        {
            for (const auto &entry : node_)
            {
                const std::string key = entry.first.Scalar();
                bool is_known = false;
                for (const std::string &name : known)
                    is_known = is_known || name == key;
                if (!is_known)
                    failUnknown(key, known);
            }
        }
        /// \brief Fails on the first key that no accessor has asked for (the readers' own list of fields).
        void rejectUnread() const
        {
            for (const auto &entry : node_)
            {
                const std::string key = entry.first.Scalar();
                if (read_.count(key) == 0)
                    failUnknown(key, std::vector<std::string>(read_.begin(), read_.end()));
            }
        }

        /// \brief The integer a scalar holds (no decimal point or exponent), or std::nullopt.
        static std::optional<long long> integerOf(const YAML::Node &node)
        {
            if (!node.IsScalar())
                return std::nullopt;
            try
            {
                const long long value = node.as<long long>();
                // yaml-cpp accepts "12.0" for no integer type, but be explicit about what counts.
                if (node.Scalar().find_first_of(".eE") != std::string::npos)
                    return std::nullopt;
                return value;
            }
            catch (const YAML::Exception &)
            {
                return std::nullopt;
            }
        }

    private:
        static const char *kindOf(const YAML::Node &node)
        {
            if (node.IsSequence())
                return "list";
            if (node.IsMap())
                return "mapping";
            return "scalar";
        }
        std::string pathOf(const std::string &key) const
        {
            return path_.empty() ? key : path_ + "." + key;
        }
        YAML::Node requireScalar(const std::string &key, const char *expected) const
        {
            if (!has(key))
                fail(key, std::string("missing (required: ") + expected + ")");
            const YAML::Node value = node(key);
            if (!value.IsScalar())
                fail(key, std::string("wrong type: expected ") + expected + ", got a " + kindOf(value));
            return value;
        }
        [[noreturn]] void failUnknown(const std::string &key, const std::vector<std::string> &known) const
        {
            std::string list;
            for (const std::string &name : known)
                list += (list.empty() ? "" : ", ") + name;
            fail(key, "unknown field (known here: " + list + ")");
        }

        YAML::Node node_;
        std::string file_;
        std::string path_;
        mutable std::set<std::string> read_;  // keys asked for, for rejectUnread()
    };
}  // namespace trav::yaml_file
