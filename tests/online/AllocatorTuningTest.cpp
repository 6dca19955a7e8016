// The allocator setting the live programs call at start-up takes effect under glibc (it silently did nothing
// once, when the C library's macros were not yet defined where it tested for glibc): a freed network-sized
// buffer stays in the heap for the next frame, as heapUsage() shows.
#include "trav/online/AllocatorTuning.h"

#include <gtest/gtest.h>

#include <cstddef>
#include <cstdlib>
#include <optional>

#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
#define SANITIZER_ALLOCATOR 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer) || __has_feature(thread_sanitizer)
#define SANITIZER_ALLOCATOR 1
#endif
#endif

namespace trav::online
{
    namespace
    {
        TEST(AllocatorTuning, AppliesUnderGlibc)
        {
#if defined(SANITIZER_ALLOCATOR)
            EXPECT_FALSE(keepFreedMemoryForReuse());  // the sanitizer's allocator ignores mallopt
#elif defined(__GLIBC__)
            EXPECT_TRUE(keepFreedMemoryForReuse());
            const std::optional<HeapUsage> before = heapUsage();
            ASSERT_TRUE(before.has_value());
            constexpr std::size_t kBlock = 20u << 20;  // a network-sized activation buffer
            void *block = std::malloc(kBlock);
            ASSERT_NE(block, nullptr);
            const HeapUsage allocated = *heapUsage();
            EXPECT_GE(allocated.in_use_mib - before->in_use_mib, 20.0);
            std::free(block);
            const HeapUsage freed = *heapUsage();
            // Kept by the heap (not unmapped, not trimmed): the next frame's buffer reuses it without page faults.
            EXPECT_GE(freed.kept_free_mib, 20.0);
            EXPECT_NEAR(freed.in_use_mib, before->in_use_mib, 1.0);
#else
            EXPECT_FALSE(keepFreedMemoryForReuse());
            EXPECT_FALSE(heapUsage().has_value());
#endif
        }

        TEST(AllocatorTuning, HeapUsageIsKnownOnlyWithGlibcsAllocator)
        {
#if defined(__GLIBC__) && !defined(SANITIZER_ALLOCATOR)
            const std::optional<HeapUsage> usage = heapUsage();
            ASSERT_TRUE(usage.has_value());
            EXPECT_GT(usage->in_use_mib, 0.0);  // gtest itself holds heap memory
            EXPECT_GE(usage->kept_free_mib, 0.0);
#else
            EXPECT_FALSE(heapUsage().has_value());
#endif
        }
    }  // namespace
}  // namespace trav::online
