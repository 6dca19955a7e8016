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
