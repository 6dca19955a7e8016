#include "trav/core/Error.h"
#include "trav/core/TraversabilityMap.h"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

namespace trav
{
    TEST(TraversabilityMap, StartsUnobservedAndStoresCells)
    {
        TraversabilityMap m(GridGeometry(0.5, {1.0, 2.0}, 4, 3));
        EXPECT_EQ(m.observedCount(), 0U);
        m.setObserved({2, 1}, 0.25F, false);
        m.setObserved({3, 2}, 0.0F, true);
        EXPECT_TRUE(m.observed({2, 1}));
        EXPECT_FLOAT_EQ(m.probability({2, 1}), 0.25F);
        EXPECT_TRUE(m.lethal({3, 2}));
        EXPECT_EQ(m.observedCount(), 2U);
        m.setUnobserved({3, 2});
        EXPECT_FALSE(m.lethal({3, 2}));
        EXPECT_EQ(m.observedCount(), 1U);
    }

    TEST(TraversabilityMap, LookupIsExactAtCentresAndUnknownOffTheGrid)
    {
        TraversabilityMap m(GridGeometry(1.0, {0.0, 0.0}, 2, 2));
        m.setObserved({0, 0}, 0.0F);
        m.setObserved({1, 0}, 1.0F);
        m.setObserved({0, 1}, 0.5F);
        const CellState at_centre = m.at({1.5, 0.5});
        EXPECT_TRUE(at_centre.on_grid);
        EXPECT_TRUE(at_centre.observed);
        EXPECT_FLOAT_EQ(at_centre.probability, 1.0F);
        const CellState off = m.at({-0.1, 0.5});
        EXPECT_FALSE(off.on_grid);
        EXPECT_FALSE(off.observed);
        EXPECT_FALSE(off.lethal);
        // Bilinear: exact at centres, the mean of the two neighbours half-way between them, unobserved
        // cell (1, 1) left out.
        EXPECT_FLOAT_EQ(*m.interpolatedProbability({0.5, 0.5}), 0.0F);
        EXPECT_FLOAT_EQ(*m.interpolatedProbability({1.0, 0.5}), 0.5F);
        EXPECT_NEAR(*m.interpolatedProbability({1.0, 1.0}), (0.0 + 1.0 + 0.5) / 3.0, 1e-6);
        EXPECT_FALSE(m.interpolatedProbability({1.5, 1.5 + 1.0}).has_value());
    }

    TEST(TraversabilityMap, RejectsBadProbabilitiesAndCells)
    {
        TraversabilityMap m(GridGeometry(1.0, {0.0, 0.0}, 2, 2));
        EXPECT_THROW(m.setObserved({0, 0}, 1.5F), InputError);
        EXPECT_THROW(m.setObserved({0, 0}, std::nanf("")), InputError);
        EXPECT_THROW(m.setObserved({2, 0}, 0.5F), std::out_of_range);  // indexing off the grid: a bug, not input
        EXPECT_THROW(m.probability({0, -1}), std::out_of_range);
        FloatLayer p = FloatLayer::Constant(2, 2, 0.5F);
        MaskLayer observed = MaskLayer::Ones(2, 2);
        MaskLayer lethal = MaskLayer::Zero(2, 2);
        p(1, 1) = -0.1F;
        try
        {
            m.setLayers(p, observed, lethal);
            FAIL() << "a negative probability was accepted";
        }
        catch (const InputError &e)
        {
            EXPECT_NE(std::string(e.what()).find("(1, 1)"), std::string::npos) << e.what();
        }
        EXPECT_THROW(m.setLayers(FloatLayer::Zero(3, 2), observed, lethal), InputError);
    }
}  // namespace trav
