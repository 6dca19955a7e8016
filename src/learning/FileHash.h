#pragma once
/// \file
/// \brief Private: the FNV-1a 64-bit hash of a file, as 16 hex digits (detects corrupted weights files).

#include "trav/core/Error.h"

#include <cstdint>
#include <cstdio>
#include <fstream>
#include <string>
#include <vector>

namespace trav::learning
{
    /// \throws InputError naming the file when it cannot be read.
    inline std::string fnv1a64File(const std::string &path)
    {
        std::ifstream in(path, std::ios::binary);
        if (!in)
            throw InputError(path + ": cannot read");
        std::uint64_t hash = 14695981039346656037ull;
        std::vector<char> buffer(1 << 16);
        while (in)
        {
            in.read(buffer.data(), static_cast<std::streamsize>(buffer.size()));
            for (std::streamsize i = 0; i < in.gcount(); ++i)
            {
                hash ^= static_cast<unsigned char>(buffer[static_cast<std::size_t>(i)]);
                hash *= 1099511628211ull;
            }
        }
        char text[17];
        std::snprintf(text, sizeof text, "%016llx", static_cast<unsigned long long>(hash));
        return text;
    }
}  // namespace trav::learning
