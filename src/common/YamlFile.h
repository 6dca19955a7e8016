#pragma once
/// \file
/// \brief Loading a YAML file, the one way trav does it (private, header only: io, drive, eval and learning
/// include it, learning also when it builds alone). Before yaml-cpp parses: a regular file within
/// limits::kMaxTextFileBytes whose flow collections nest at most limits::kMaxNestingDepth deep (yaml-cpp's
/// parser recurses per level). After: no mapping repeats a key (yaml-cpp silently keeps the first), within
/// limits::kMaxYamlNodes node visits (aliases can make a small file a huge tree).

#include "trav/core/Error.h"
#include "trav/core/InputLimits.h"

#include <yaml-cpp/yaml.h>

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <string>

namespace trav::yaml_file
{
    namespace detail
    {
        /// The deepest nesting of flow collections ([ ] and { }) outside quotes and comments.
        inline int flowDepth(const std::string &text)
        {
            int depth = 0;
            int deepest = 0;
            char quote = 0;
            bool comment = false;
            for (std::size_t i = 0; i < text.size(); ++i)
            {
                const char c = text[i];
                if (comment)
                {
                    comment = c != '\n';
                    continue;
                }
                if (quote != 0)
                {
                    if (quote == '"' && c == '\\')
                        ++i;
                    else if (c == quote)
                        quote = 0;
                    continue;
                }
                if (c == '"' || c == '\'')
                    quote = c;
                else if (c == '#' && (i == 0 || text[i - 1] == ' ' || text[i - 1] == '\t' || text[i - 1] == '\n'))
                    comment = true;
                else if (c == '[' || c == '{')
                    deepest = std::max(deepest, ++depth);
                else if ((c == ']' || c == '}') && depth > 0)
                    --depth;
            }
            return deepest;
        }

        inline void requireUniqueKeys(const YAML::Node &node, const std::string &where, const std::string &path,
                                      int depth, std::int64_t &visits)
        {
            if (++visits > limits::kMaxYamlNodes)
                throw InputError(where + ": more than " + std::to_string(limits::kMaxYamlNodes) +
                                 " nodes once its aliases are expanded (limits::kMaxYamlNodes)");
            if (depth > limits::kMaxNestingDepth)
                throw InputError(where + ": nested more than " + std::to_string(limits::kMaxNestingDepth) +
                                 " levels deep (limits::kMaxNestingDepth)");
            if (node.IsMap())
            {
                std::set<std::string> keys;
                for (const auto &entry : node)
                {
                    // A key that is a map, a list or null (`? {a: 1}: x`, `: x`) names no field; the readers
                    // convert keys to strings, which such a key makes throw yaml-cpp's exception (a fuzz finding).
                    if (!entry.first.IsScalar())
                        throw InputError(where + ": line " + std::to_string(entry.first.Mark().line + 1) + ": a key " +
                                         (path.empty() ? "" : "in '" + path + "' ") + "must be a plain name");
                    const std::string key = entry.first.Scalar();
                    const std::string field = path.empty() ? key : path + "." + key;
                    if (!keys.insert(key).second)
                        throw InputError(where + ": field '" + field + "' is given twice");
                    requireUniqueKeys(entry.second, where, field, depth + 1, visits);
                }
            }
            else if (node.IsSequence())
            {
                for (std::size_t i = 0; i < node.size(); ++i)
                    requireUniqueKeys(node[i], where, path + "[" + std::to_string(i) + "]", depth + 1, visits);
            }
        }
    }  // namespace detail

    /// \brief The YAML document in \p path. \p where starts every message (e.g. "map YAML 'x.yaml'").
    /// \throws InputError for a missing or irregular file, one beyond the limits, a syntax error (with its
    /// line and column), a repeated key or a key that is not a plain name.
    inline YAML::Node load(const std::string &path, const std::string &where)
    {
        requireRegularFile(path, where);
        std::error_code error;
        const std::uintmax_t bytes = std::filesystem::file_size(path, error);
        if (error || bytes > static_cast<std::uintmax_t>(limits::kMaxTextFileBytes))
            throw InputError(where + ": " + (error ? "cannot read its size" : std::to_string(bytes) + " bytes") +
                             ", the limit is " + std::to_string(limits::kMaxTextFileBytes) +
                             " bytes (limits::kMaxTextFileBytes)");
        std::ifstream in(path, std::ios::binary);
        std::ostringstream text;
        text << in.rdbuf();
        if (!in && !in.eof())
            throw InputError(where + ": cannot read the file");
        if (detail::flowDepth(text.str()) > limits::kMaxNestingDepth)
            throw InputError(where + ": nested more than " + std::to_string(limits::kMaxNestingDepth) +
                             " levels deep (limits::kMaxNestingDepth)");
        YAML::Node root;
        try
        {
            root = YAML::Load(text.str());
        }
        catch (const YAML::Exception &e)
        {
            std::ostringstream message;
            message << where << ": YAML syntax error at line " << e.mark.line + 1 << ", column " << e.mark.column + 1
                    << ": " << e.msg;
            throw InputError(message.str());
        }
        std::int64_t visits = 0;
        detail::requireUniqueKeys(root, where, "", 0, visits);
        return root;
    }
}  // namespace trav::yaml_file
