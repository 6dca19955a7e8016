#pragma once
/// \file
/// \brief Private: the integer mixer of the planners' open-addressing tables (the closed set's hashed mode, the
/// curve-length table): MurmurHash3's 64-bit finaliser step, so that neighbouring lattice keys spread apart.

#include <cstddef>
#include <cstdint>

namespace trav::planners::detail
{
    inline std::size_t mixKey(std::uint64_t key)
    {
        key ^= key >> 33U;
        key *= 0xff51afd7ed558ccdULL;
        key ^= key >> 33U;
        return static_cast<std::size_t>(key);
    }
}  // namespace trav::planners::detail
