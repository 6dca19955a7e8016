#include "YamlFields.h"

#include "../common/YamlFile.h"

#include "trav/core/Error.h"
#include "trav/core/InputLimits.h"

#include <charconv>
#include <cmath>
#include <sstream>
#include <system_error>

namespace trav::io::detail
{
    YAML::Node loadYamlFile(const std::string &path, const std::string &what)
    {
        return yaml_file::load(path, what + " '" + path + "'");
    }

    YamlFields::YamlFields(YAML::Node node, std::string file, std::string prefix)
      : node_(std::move(node))
      , file_(std::move(file))
      , prefix_(std::move(prefix))
    {
        if (!node_.IsMap())
        {
            const std::string where =
                prefix_.empty() ? "the document" : "field '" + prefix_.substr(0, prefix_.size() - 1) + "'";
            throw InputError("'" + file_ + "': " + where + " must be a mapping of keys to values");
        }
    }

    bool YamlFields::has(const std::string &key) const
    {
        return node_[key].IsDefined() && !node_[key].IsNull();
    }

    YAML::Node YamlFields::node(const std::string &key) const
    {
        return node_[key];
    }

    void YamlFields::fail(const std::string &key, const std::string &why) const
    {
        throw InputError("'" + file_ + "': field '" + prefix_ + key + "': " + why);
    }

    YAML::Node YamlFields::requireScalar(const std::string &key, const char *expected) const
    {
        const YAML::Node value = node_[key];
        if (!value.IsDefined() || value.IsNull())
            fail(key, std::string("missing (required: ") + expected + ")");
        if (!value.IsScalar())
            fail(key, std::string("wrong type: expected ") + expected + ", got a " +
                          (value.IsSequence() ? "list" : "mapping"));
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

    std::vector<double> YamlFields::requireNumberList(const std::string &key, std::size_t count) const
    {
        const YAML::Node value = node_[key];
        const std::string expected = "a list of " + std::to_string(count) + " numbers";
        if (!value.IsDefined() || value.IsNull())
            fail(key, "missing (required: " + expected + ")");
        if (!value.IsSequence())
            fail(key, "wrong type: expected " + expected);
        if (value.size() != count)
            fail(key, "expected " + expected + ", got " + std::to_string(value.size()) + " elements");
        std::vector<double> numbers;
        for (std::size_t i = 0; i < count; ++i)
        {
            double number = 0.0;
            if (!value[i].IsScalar())
                fail(key, "element " + std::to_string(i) + " is not a number");
            try
            {
                number = value[i].as<double>();
            }
            catch (const YAML::Exception &)
            {
                fail(key, "element " + std::to_string(i) + " is not a number: '" + value[i].Scalar() + "'");
            }
            if (!std::isfinite(number))
                fail(key, "element " + std::to_string(i) + " must be finite, got '" + value[i].Scalar() + "'");
            numbers.push_back(number);
        }
        return numbers;
    }

    bool YamlFields::requireIntOrBool(const std::string &key) const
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

    std::string formatNumber(double value)
    {
        char buffer[64];
        const std::to_chars_result result = std::to_chars(buffer, buffer + sizeof(buffer), value);
        std::string text(buffer, result.ptr);
        // Keep it a YAML float even when it prints as an integer ("1" -> "1.0").
        if (text.find_first_of(".eEn") == std::string::npos)
            text += ".0";
        return text;
    }

    std::string quoted(const std::string &text)
    {
        std::string out = "\"";
        for (const char c : text)
        {
            if (c == '"' || c == '\\')
                out += '\\';
            out += c;
        }
        return out + '"';
    }
}  // namespace trav::io::detail
