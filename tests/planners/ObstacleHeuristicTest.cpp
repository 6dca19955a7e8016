// Tests of HybridAStar's private 2D heuristic (planners/src/ObstacleHeuristic.h).
#include "ObstacleHeuristic.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

namespace trav::planners::test
{
    namespace
    {
        curves::PlanarCostGrid uniformGrid(int n, double res, float cost)
        {
            curves::PlanarCostGrid grid;
            grid.resolution = res;
            grid.origin_x = -1.0;
            grid.origin_y = 2.0;
            grid.size_x = n;
            grid.size_y = n;
            grid.min_state_cost.assign(static_cast<std::size_t>(n * n), cost);
            return grid;
        }
    }  // namespace

    TEST(ObstacleHeuristic, NeverExceedsTheStraightLineInUniformCost)
    {
        detail::ObstacleHeuristic h;
        h.setGrid(uniformGrid(100, 0.2, 2.0F));
        std::mt19937 rng(5);
        std::uniform_real_distribution<double> x(-1.0, 19.0);
        std::uniform_real_distribution<double> y(2.0, 22.0);
        for (int goal = 0; goal < 5; ++goal)
        {
            const double gx = x(rng);
            const double gy = y(rng);
            ASSERT_TRUE(h.reset(gx, gy, x(rng), y(rng)));
            for (int i = 0; i < 200; ++i)
            {
                const double px = x(rng);
                const double py = y(rng);
                const double bound = h.lowerBound(px, py, nullptr);
                const double straight = 2.0 * std::hypot(px - gx, py - gy);
                EXPECT_LE(bound, straight + 1e-9);
                // ... and it is tight up to the octile factor and the end cells.
                EXPECT_GE(bound, std::cos(M_PI / 8) * straight - 4.0 * 0.2 * 2.0);
            }
        }
    }

    TEST(ObstacleHeuristic, IsLazy)
    {
        detail::ObstacleHeuristic h;
        h.setGrid(uniformGrid(300, 0.2, 1.0F));
        ASSERT_TRUE(h.reset(10.0, 30.0, 20.0, 30.0));
        const double v = h.lowerBound(20.0, 30.0, nullptr);
        EXPECT_GT(v, std::cos(M_PI / 8) * 10.0 - 0.3);  // 10 m at 1/m, scaled, less the end cells
        EXPECT_LE(v, 10.0);
        EXPECT_LT(h.settledCount(), 300U * 300U / 20U);
    }

    TEST(ObstacleHeuristic, WallsAndCostsShapeTheBound)
    {
        // A wall across x = 10 m (cells 50) with a gap at the top; costs 1/m.
        auto grid = uniformGrid(100, 0.2, 1.0F);
        grid.origin_x = 0.0;
        grid.origin_y = 0.0;
        for (int iy = 0; iy < 90; ++iy)
            grid.min_state_cost[static_cast<std::size_t>(iy * 100 + 50)] = curves::PlanarCostGrid::blocked();
        detail::ObstacleHeuristic h;
        h.setGrid(grid);
        ASSERT_TRUE(h.reset(5.0, 1.0, 15.0, 1.0));
        // Around the wall: up to y = 18 and back down, much more than the 10 m straight line.
        const double around = h.lowerBound(15.0, 1.0, nullptr);
        EXPECT_GT(around, 30.0);
        EXPECT_LE(around, 2.0 * std::hypot(5.0, 17.0) + 1e-9);

        // Seal the gap: the other side becomes unreachable.
        for (int iy = 90; iy < 100; ++iy)
            grid.min_state_cost[static_cast<std::size_t>(iy * 100 + 50)] = curves::PlanarCostGrid::blocked();
        h.setGrid(grid);
        ASSERT_TRUE(h.reset(5.0, 1.0, 15.0, 1.0));
        EXPECT_EQ(h.lowerBound(15.0, 1.0, nullptr), std::numeric_limits<double>::infinity());
        EXPECT_LT(h.lowerBound(2.0, 1.0, nullptr), 3.0);
        EXPECT_EQ(h.lowerBound(-5.0, 1.0, nullptr), 0.0);  // outside the grid
        // A goal in a blocked cell switches the heuristic off.
        EXPECT_FALSE(h.reset(10.1, 1.0, 15.0, 1.0));
        EXPECT_EQ(h.lowerBound(15.0, 1.0, nullptr), 0.0);
    }

    TEST(ObstacleHeuristic, ChargesTheCheaperCellOfEachEdge)
    {
        // A cheap lane (cost 1) through expensive ground (cost 10): the bound follows the lane's cost.
        auto grid = uniformGrid(100, 0.2, 10.0F);
        grid.origin_x = 0.0;
        grid.origin_y = 0.0;
        for (int ix = 0; ix < 100; ++ix)
            grid.min_state_cost[static_cast<std::size_t>(50 * 100 + ix)] = 1.0F;
        detail::ObstacleHeuristic h;
        h.setGrid(grid);
        ASSERT_TRUE(h.reset(1.0, 10.1, 19.0, 10.1));
        const double along = h.lowerBound(19.0, 10.1, nullptr);
        EXPECT_LE(along, 18.0);
        EXPECT_GE(along, 0.9 * 18.0 * std::cos(M_PI / 8));
    }
}  // namespace trav::planners::test
