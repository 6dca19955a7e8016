#include "Text.h"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <system_error>

namespace trav::drive::detail
{
    namespace
    {
        bool allDigits(const std::string &text)
        {
            return std::all_of(text.begin(), text.end(), [](unsigned char c) { return std::isdigit(c) != 0; });
        }

        std::string withoutLeadingZeros(const std::string &digits)
        {
            const std::size_t first = digits.find_first_not_of('0');
            return first == std::string::npos ? std::string() : digits.substr(first);
        }

        std::string withoutTrailingZeros(const std::string &digits)
        {
            const std::size_t last = digits.find_last_not_of('0');
            return last == std::string::npos ? std::string() : digits.substr(0, last + 1);
        }

        int sign(int value)
        {
            return (value > 0) - (value < 0);
        }
    }  // namespace

    std::vector<std::string> splitCsvLine(std::string line)
    {
        if (!line.empty() && line.back() == '\r')
            line.pop_back();
        std::vector<std::string> cells;
        std::size_t start = 0;
        while (true)
        {
            const std::size_t comma = line.find(',', start);
            cells.push_back(line.substr(start, comma - start));
            if (comma == std::string::npos)
                return cells;
            start = comma + 1;
        }
    }

    bool isDecimalStamp(const std::string &text)
    {
        const std::size_t dot = text.find('.');
        const std::string whole = text.substr(0, dot);
        if (whole.empty() || !allDigits(whole))
            return false;
        if (dot == std::string::npos)
            return true;
        const std::string fraction = text.substr(dot + 1);
        return !fraction.empty() && allDigits(fraction);
    }

    int compareDecimalStamps(const std::string &a, const std::string &b)
    {
        const std::size_t dot_a = a.find('.');
        const std::size_t dot_b = b.find('.');
        const std::string whole_a = withoutLeadingZeros(a.substr(0, dot_a));
        const std::string whole_b = withoutLeadingZeros(b.substr(0, dot_b));
        if (whole_a.size() != whole_b.size())
            return whole_a.size() < whole_b.size() ? -1 : 1;
        if (const int whole = whole_a.compare(whole_b); whole != 0)
            return sign(whole);
        const std::string fraction_a = dot_a == std::string::npos ? "" : withoutTrailingZeros(a.substr(dot_a + 1));
        const std::string fraction_b = dot_b == std::string::npos ? "" : withoutTrailingZeros(b.substr(dot_b + 1));
        return sign(fraction_a.compare(fraction_b));  // equal prefixes: the longer one is larger
    }

    std::optional<double> parseFiniteDouble(const std::string &text)
    {
        double value = 0.0;
        const char *begin = text.data();
        const char *end = begin + text.size();
        if (begin != end && *begin == '+')
            ++begin;
        const std::from_chars_result result = std::from_chars(begin, end, value);
        if (result.ec != std::errc() || result.ptr != end || !std::isfinite(value))
            return std::nullopt;
        return value;
    }

    std::string formatNumber(double value)
    {
        char buffer[64];
        const std::to_chars_result result = std::to_chars(buffer, buffer + sizeof(buffer), value);
        return std::string(buffer, result.ptr);
    }

    std::string quotedYaml(const std::string &text)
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

    bool isSafeName(const std::string &name)
    {
        if (name.empty() || name == "." || name == "..")
            return false;
        return std::all_of(name.begin(), name.end(), [](unsigned char c) {
            return std::isalnum(c) != 0 || c == '.' || c == '_' || c == '-';
        });
    }

    std::string relativePathProblem(const std::string &path)
    {
        if (path.empty())
            return "must not be empty";
        if (path.find_first_of(",\n\r") != std::string::npos)
            return "must not contain ',' or line breaks";
        const std::filesystem::path p(path);
        if (p.is_absolute())
            return "must be relative to the drive folder, got '" + path + "'";
        for (const auto &part : p)
            if (part == "..")
                return "must stay inside the drive folder (no '..'), got '" + path + "'";
        return "";
    }
}  // namespace trav::drive::detail
