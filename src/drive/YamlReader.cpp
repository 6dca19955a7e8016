#include "YamlReader.h"

#include "../common/YamlFile.h"

#include "trav/core/Error.h"
#include "trav/core/InputLimits.h"

#include <cmath>
#include <limits>
#include <sstream>

namespace trav::drive::detail
{
    namespace
    {
        const char *kindOf(const YAML::Node &node)
        {
            if (node.IsSequence())
                return "list";
            if (node.IsMap())
                return "mapping";
            return "scalar";
        }

        std::optional<long long> parseInteger(const YAML::Node &node)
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
    }  // namespace

    YAML::Node loadYamlFile(const std::string &path)
    {
        return yaml_file::load(path, path);
    }

    YamlFields::YamlFields(YAML::Node node, std::string file, std::string prefix)
      : node_(std::move(node))
      , file_(std::move(file))
      , prefix_(std::move(prefix))
    {
        if (!node_.IsMap())
        {
            const std::string what = prefix_.empty() ? "the document" : prefix_;
            throw InputError(file_ + ": " + what + ": must be a mapping of keys to values");
        }
    }

    std::string YamlFields::where(const std::string &key) const
    {
        return file_ + ": " + (prefix_.empty() ? key : prefix_ + "." + key);
    }

    void YamlFields::fail(const std::string &key, const std::string &why) const
    {
        throw InputError(where(key) + ": " + why);
    }

    bool YamlFields::has(const std::string &key) const
    {
        const YAML::Node value = node_[key];
        return value.IsDefined() && !value.IsNull();
    }

    YamlFields YamlFields::requireMapping(const std::string &key) const
    {
        if (!has(key))
            fail(key, "missing (required: a mapping)");
        const YAML::Node value = node_[key];
        if (!value.IsMap())
            fail(key, std::string("wrong type: expected a mapping, got a ") + kindOf(value));
        return YamlFields(value, file_, prefix_.empty() ? key : prefix_ + "." + key);
    }

    YAML::Node YamlFields::requireSequence(const std::string &key) const
    {
        if (!has(key))
            fail(key, "missing (required: a list)");
        const YAML::Node value = node_[key];
        if (!value.IsSequence())
            fail(key, std::string("wrong type: expected a list, got a ") + kindOf(value));
        return value;
    }

    YAML::Node YamlFields::requireScalar(const std::string &key, const char *expected) const
    {
        if (!has(key))
            fail(key, std::string("missing (required: ") + expected + ")");
        const YAML::Node value = node_[key];
        if (!value.IsScalar())
            fail(key, std::string("wrong type: expected ") + expected + ", got a " + kindOf(value));
        return value;
    }

    std::string YamlFields::requireString(const std::string &key) const
    {
        const std::string text = requireScalar(key, "a string").Scalar();
        if (text.empty())
            fail(key, "must not be empty");
        return text;
    }

    double YamlFields::requireNumber(const std::string &key) const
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

    std::optional<double> YamlFields::optionalNumber(const std::string &key) const
    {
        if (!has(key))
            return std::nullopt;
        return requireNumber(key);
    }

    long long YamlFields::requireInteger(const std::string &key) const
    {
        const YAML::Node value = requireScalar(key, "an integer");
        const std::optional<long long> number = parseInteger(value);
        if (!number)
            fail(key, "wrong type: expected an integer, got '" + value.Scalar() + "'");
        return *number;
    }

    std::vector<double> YamlFields::requireNumberList(const std::string &key, std::size_t count) const
    {
        const std::string expected = "a list of " + std::to_string(count) + " numbers";
        if (!has(key))
            fail(key, "missing (required: " + expected + ")");
        const YAML::Node value = node_[key];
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

    std::optional<std::uint16_t> parseClassId(const YAML::Node &node)
    {
        const std::optional<long long> number = parseInteger(node);
        if (!number || *number < 0 || *number > std::numeric_limits<std::uint16_t>::max())
            return std::nullopt;
        return static_cast<std::uint16_t>(*number);
    }

    std::vector<std::uint16_t> YamlFields::requireIdList(const std::string &key) const
    {
        const YAML::Node value = requireSequence(key);
        std::vector<std::uint16_t> ids;
        for (std::size_t i = 0; i < value.size(); ++i)
        {
            const std::optional<std::uint16_t> id = parseClassId(value[i]);
            if (!id)
                fail(key, "element " + std::to_string(i) + " is not a class id (an integer in [0, 65535])");
            ids.push_back(*id);
        }
        return ids;
    }

    void YamlFields::rejectUnknownKeys(const std::vector<std::string> &known) const
    {
        for (const auto &entry : node_)
        {
            const std::string key = entry.first.Scalar();
            bool is_known = false;
            for (const std::string &name : known)
                is_known = is_known || name == key;
            if (is_known)
                continue;
            std::string list;
            for (const std::string &name : known)
                list += (list.empty() ? "" : ", ") + name;
            fail(key, "unknown field (known here: " + list + ")");
        }
    }
}  // namespace trav::drive::detail
