#include "trav/online/AllocatorTuning.h"

#include <cstdlib>  // defines __GLIBC__ under glibc

#if defined(__GLIBC__)
#include <malloc.h>
#endif

// A sanitizer's allocator replaces glibc's and ignores mallopt.
#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
#define TRAV_SANITIZER_ALLOCATOR 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer) || __has_feature(thread_sanitizer)
#define TRAV_SANITIZER_ALLOCATOR 1
#endif
#endif

namespace trav::online
{
    bool keepFreedMemoryForReuse()
    {
#if defined(__GLIBC__) && !defined(TRAV_SANITIZER_ALLOCATOR)
        constexpr int kLargestHeapBlock = 32 * 1024 * 1024;  // glibc's maximum mmap threshold on 64-bit
        constexpr int kKeptFreeMemory = 1024 * 1024 * 1024;
        return mallopt(M_MMAP_THRESHOLD, kLargestHeapBlock) == 1 && mallopt(M_TRIM_THRESHOLD, kKeptFreeMemory) == 1;
#else
        return false;
#endif
    }

    std::optional<HeapUsage> heapUsage()
    {
#if defined(__GLIBC__) && !defined(TRAV_SANITIZER_ALLOCATOR) && (__GLIBC__ > 2 || __GLIBC_MINOR__ >= 33)
        const struct mallinfo2 info = mallinfo2();
        constexpr double kMiB = 1024.0 * 1024.0;
        return HeapUsage{static_cast<double>(info.uordblks + info.hblkhd) / kMiB, static_cast<double>(info.fordblks) / kMiB};
#else
        return std::nullopt;
#endif
    }
}  // namespace trav::online
