// The one exact line integral that the objective and Hybrid-A*'s primitive tables share (SegmentIntegral.h).
#include "trav/curves/PlanarCostField.h"
#include "trav/curves/SegmentIntegral.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <vector>

namespace trav::curves
{
    namespace
    {
        /// A field of `size_x` x `size_y` cells of edge `resolution` with its lower-left corner at the origin.
        PlanarCostField field(double resolution, int size_x, int size_y, float value, double outside)
        {
            PlanarCostField f;
            f.resolution = resolution;
            f.size_x = size_x;
            f.size_y = size_y;
            f.state_cost.assign(static_cast<std::size_t>(size_x * size_y), value);
            f.outside_cost = outside;
            f.integration_step = resolution;
            return f;
        }

        float &at(PlanarCostField &f, int x, int y)
        {
            return f.state_cost[static_cast<std::size_t>(y * f.size_x + x)];
        }
    }  // namespace

    TEST(SegmentIntegral, IsExactForPiecewiseConstantFields)
    {
        PlanarCostField f = field(1.0, 4, 4, 1.0F, 9.0);
        at(f, 1, 0) = 3.0F;
        // Along row 0 from x = 0.5 to x = 2.5: 0.5 * 1 + 1 * 3 + 0.5 * 1.
        EXPECT_NEAR(segmentIntegral(f, 0.5, 0.5, 2.5, 0.5), 4.0, 1e-12);
        // Diagonal through cells (0,0), (1,1), (2,2): length sqrt(2) each, all cost 1.
        EXPECT_NEAR(segmentIntegral(f, 0.0, 0.0, 3.0, 3.0), 3.0 * std::sqrt(2.0), 1e-12);
        // Off the grid the outside value counts: 1 m inside at cost 1, 1 m outside at 9.
        EXPECT_NEAR(segmentIntegral(f, 3.0, 0.5, 5.0, 0.5), 10.0, 1e-12);
        // Reversing the segment gives the same integral.
        EXPECT_NEAR(segmentIntegral(f, 2.5, 0.5, 0.5, 0.5), 4.0, 1e-12);
        EXPECT_EQ(segmentIntegral(f, 1.0, 1.0, 1.0, 1.0), 0.0);
        // Inside one cell: value x length.
        EXPECT_NEAR(segmentIntegral(f, 1.1, 0.2, 1.7, 0.9), 3.0 * std::hypot(0.6, 0.7), 1e-12);
    }

    TEST(SegmentIntegral, AnInfiniteCellMakesItInfiniteOnlyWhenCrossed)
    {
        PlanarCostField f = field(0.5, 6, 6, 2.0F, 1.0);
        at(f, 3, 3) = std::numeric_limits<float>::infinity();
        EXPECT_TRUE(std::isinf(segmentIntegral(f, 0.2, 1.7, 2.8, 1.7)));  // row 3 through column 3
        EXPECT_NEAR(segmentIntegral(f, 0.2, 1.2, 2.8, 1.2), 2.0 * 2.6, 1e-12);  // row 2 beside it
        EXPECT_NEAR(segmentIntegral(f, 1.5, 0.2, 1.5, 1.2), 2.0 * 1.0, 1e-12);  // up the boundary x = 1.5: column 3,
        // rows 0-2 (on a boundary the cell on the far side counts)
    }

    TEST(SegmentIntegral, IsAdditiveAlongSplitSegmentsAndTheOverloadsAgree)
    {
        std::mt19937 rng(3);
        std::uniform_real_distribution<float> value(1.0F, 5.0F);
        std::uniform_real_distribution<double> coordinate(-1.0, 11.0);
        PlanarCostField f = field(0.5, 20, 20, 1.0F, 2.0);
        for (float &v : f.state_cost)
            v = value(rng);
        const CellGridPlacement grid{0.5, 0.0, 0.0, 20, 20};
        const auto value_of = [&](long x, long y) -> double { return at(f, static_cast<int>(x), static_cast<int>(y)); };
        for (int trial = 0; trial < 200; ++trial)
        {
            const double ax = coordinate(rng), ay = coordinate(rng), bx = coordinate(rng), by = coordinate(rng);
            const double t = std::uniform_real_distribution<double>(0.0, 1.0)(rng);
            const double mx = ax + t * (bx - ax), my = ay + t * (by - ay);
            const double whole = segmentIntegral(f, ax, ay, bx, by);
            ASSERT_EQ(whole, segmentIntegral(grid, value_of, 2.0, ax, ay, bx, by));
            const double split = segmentIntegral(f, ax, ay, mx, my) + segmentIntegral(f, mx, my, bx, by);
            ASSERT_NEAR(whole, split, 1e-9 * (1.0 + whole));
            // Bounded by the field's range (outside 2) times the length.
            const double length = std::hypot(bx - ax, by - ay);
            ASSERT_GE(whole, 1.0 * length - 1e-9);
            ASSERT_LE(whole, 5.0 * length + 1e-9);
        }
    }
}  // namespace trav::curves
