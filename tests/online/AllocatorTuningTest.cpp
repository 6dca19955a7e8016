// The allocator setting the live programs call at start-up takes effect under glibc (it silently did nothing
// once, when the C library's macros were not yet defined where it tested for glibc).
#include "trav/online/AllocatorTuning.h"

#include <gtest/gtest.h>

#include <cstdlib>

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
            void *block = std::malloc(20u << 20);  // a network-sized buffer still allocates and frees
            ASSERT_NE(block, nullptr);
            std::free(block);
#else
            EXPECT_FALSE(keepFreedMemoryForReuse());
#endif
        }
    }  // namespace
}  // namespace trav::online
