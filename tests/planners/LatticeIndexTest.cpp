// Tests of HybridAStar's private closed-set index (planners/src/LatticeIndex.h).
#include "LatticeIndex.h"

#include <gtest/gtest.h>

#include <cstdint>
#include <random>
#include <unordered_map>

namespace trav::planners::test
{
    TEST(LatticeIndex, DenseAndHashedModesAgreeWithAMap)
    {
        // Node 0 and untouched cells must stay distinct in both modes.
        for (const std::int64_t cells : {std::int64_t{300} * 300 * 72, detail::LatticeIndex::kMaxDenseCells + 1})
        {
            detail::LatticeIndex index;
            index.configure(cells);
            EXPECT_EQ(index.denseMode(), cells <= detail::LatticeIndex::kMaxDenseCells);
            std::mt19937_64 rng(7);
            std::uniform_int_distribution<std::int64_t> cell(0, cells - 1);
            for (int round = 0; round < 3; ++round)
            {
                std::unordered_map<std::int64_t, int> truth;
                for (int node = 0; node < 5000; ++node)
                {
                    const std::int64_t c = cell(rng);
                    if (truth.count(c) != 0)
                        continue;
                    EXPECT_EQ(index.find(c), -1);
                    index.insert(c, node);
                    truth[c] = node;
                }
                for (const auto &[c, node] : truth)
                    ASSERT_EQ(index.find(c), node);
                // Every other round through configure() of the same lattice, else clear(): both forget all.
                if (round % 2 == 0)
                    index.clear();
                else
                    index.configure(cells);
                for (const auto &entry : truth)
                    ASSERT_EQ(index.find(entry.first), -1);
            }
        }
    }
}  // namespace trav::planners::test
