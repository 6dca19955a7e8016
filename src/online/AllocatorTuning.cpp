#include "trav/online/AllocatorTuning.h"

#include <cstdlib>  // defines __GLIBC__ under glibc

#if defined(__GLIBC__)
#include <malloc.h>
#endif

namespace trav::online
{
    bool keepFreedMemoryForReuse()
    {
#if defined(__GLIBC__)
        constexpr int kLargestHeapBlock = 32 * 1024 * 1024;  // glibc's maximum mmap threshold on 64-bit
        constexpr int kKeptFreeMemory = 1024 * 1024 * 1024;
        return mallopt(M_MMAP_THRESHOLD, kLargestHeapBlock) == 1 && mallopt(M_TRIM_THRESHOLD, kKeptFreeMemory) == 1;
#else
        return false;
#endif
    }
}  // namespace trav::online
