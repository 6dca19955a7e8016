// Tests of the 2D heuristic's private priority queue (planners/src/MonotoneQueue.h).
#include "MonotoneQueue.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <utility>
#include <vector>

namespace trav::planners::test
{
    TEST(MonotoneQueue, PopsADijkstraLikeSequenceInKeyOrder)
    {
        // Keys pushed are never below the last popped, as in A* with a consistent heuristic: each pop pushes
        // a few keys a random non-negative step above it. A sorted multiset is the reference.
        std::mt19937 rng(3);
        std::uniform_real_distribution<float> step(0.0F, 2.0F);
        std::uniform_int_distribution<int> fanout(0, 3);
        detail::MonotoneQueue queue;
        std::vector<std::pair<float, int>> reference;
        int next_value = 0;
        queue.push(0.0F, next_value);
        reference.emplace_back(0.0F, next_value++);
        float last = 0.0F;
        std::size_t pops = 0;
        while (!queue.empty() && pops < 20000)
        {
            const detail::MonotoneQueue::Entry e = queue.pop();
            ++pops;
            ASSERT_GE(e.key, last);
            const auto smallest = std::min_element(reference.begin(), reference.end());
            ASSERT_EQ(e.key, smallest->first);  // the same key (ties may come in another value order)
            const auto it = std::find(reference.begin(), reference.end(), std::make_pair(e.key, e.value));
            ASSERT_NE(it, reference.end());
            reference.erase(it);
            last = e.key;
            for (int k = fanout(rng) + (pops < 50 ? 1 : 0); k > 0; --k)
            {
                const float key = e.key + (k == 1 ? 0.0F : step(rng));  // equal keys too
                queue.push(key, next_value);
                reference.emplace_back(key, next_value++);
            }
            EXPECT_EQ(queue.size(), reference.size());
        }
        EXPECT_GT(pops, 1000U);
    }

    TEST(MonotoneQueue, AKeyBelowTheLastPoppedIsQueuedAtIt)
    {
        detail::MonotoneQueue queue;
        queue.push(5.0F, 1);
        queue.push(7.0F, 2);
        EXPECT_EQ(queue.pop().value, 1);
        queue.push(std::nextafter(5.0F, 0.0F), 3);  // a rounding below 5
        const detail::MonotoneQueue::Entry e = queue.pop();
        EXPECT_EQ(e.value, 3);
        EXPECT_EQ(e.key, 5.0F);
        EXPECT_EQ(queue.pop().value, 2);
        EXPECT_TRUE(queue.empty());
    }

    TEST(MonotoneQueue, ARebuildTakesLowerKeys)
    {
        detail::MonotoneQueue queue;
        for (int i = 0; i < 100; ++i)
            queue.push(10.0F + static_cast<float>(i), i);
        EXPECT_EQ(queue.pop().value, 0);
        std::vector<detail::MonotoneQueue::Entry> entries;
        queue.drainInto(entries);
        EXPECT_TRUE(queue.empty());
        ASSERT_EQ(entries.size(), 99U);
        for (detail::MonotoneQueue::Entry &e : entries)
            e.key = static_cast<float>(100 - e.value);  // reversed, and below the old keys
        queue.rebuild(entries);
        EXPECT_EQ(queue.size(), 99U);
        for (int expected = 99; expected >= 50; --expected)
            EXPECT_EQ(queue.pop().value, expected);
        queue.push(150.0F, 1000);  // after every other key (99 the largest)
        EXPECT_EQ(queue.pop().value, 49);
        for (int expected = 48; expected >= 1; --expected)
            EXPECT_EQ(queue.pop().value, expected);
        EXPECT_EQ(queue.pop().value, 1000);
        EXPECT_TRUE(queue.empty());
    }
}  // namespace trav::planners::test
