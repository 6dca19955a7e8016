#include "trav/core/Error.h"
#include "trav/core/GridGeometry.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace trav
{
    TEST(GridGeometry, CellCentresAndLookupsFollowTheLowerLeftOriginConvention)
    {
        const GridGeometry g(0.2, {-30.0, 10.0}, 300, 200);
        EXPECT_EQ(g.cellCount(), 60000U);
        EXPECT_DOUBLE_EQ(g.extent().x(), 60.0);
        EXPECT_DOUBLE_EQ(g.extent().y(), 40.0);
        // Cell (0, 0) covers [-30, -29.8) x [10, 10.2): its centre is (-29.9, 10.1).
        EXPECT_NEAR(g.cellCenter({0, 0}).x(), -29.9, 1e-12);
        EXPECT_NEAR(g.cellCenter({0, 0}).y(), 10.1, 1e-12);
        for (int x : {0, 17, 299})
            for (int y : {0, 45, 199})
            {
                const CellIndex back = g.cellOf(g.cellCenter({x, y}));
                EXPECT_EQ(back, (CellIndex{x, y}));
            }
        EXPECT_EQ(g.cellOf({-30.0, 10.0}), (CellIndex{0, 0}));  // lower edges are inclusive
        EXPECT_FALSE(g.contains(Eigen::Vector2d(30.0, 20.0)));   // upper edges are exclusive
        EXPECT_TRUE(g.contains(Eigen::Vector2d(29.999, 49.999)));
        EXPECT_FALSE(g.contains(Eigen::Vector2d(-30.001, 20.0)));
        EXPECT_EQ(g.linearIndex({3, 2}), 2U * 300U + 3U);
    }

    TEST(GridGeometry, NonFiniteAndFarPointsMapOffTheGrid)
    {
        const GridGeometry g(1.0, {0.0, 0.0}, 10, 10);
        const double nan = std::numeric_limits<double>::quiet_NaN();
        EXPECT_FALSE(g.contains(g.cellOf({nan, 1.0})));
        EXPECT_FALSE(g.contains(g.cellOf({1e300, 1.0})));
        EXPECT_FALSE(g.contains(g.cellOf({-1e300, -1e300})));
    }

    TEST(GridGeometry, BadValuesAreNamed)
    {
        const auto message = [](auto make) {
            try
            {
                make();
            }
            catch (const InputError &e)
            {
                return std::string(e.what());
            }
            return std::string();
        };
        EXPECT_NE(message([] { GridGeometry(0.0, {0, 0}, 1, 1); }).find("resolution"), std::string::npos);
        EXPECT_NE(message([] { GridGeometry(-1.0, {0, 0}, 1, 1); }).find("resolution"), std::string::npos);
        EXPECT_NE(message([] { GridGeometry(std::nan(""), {0, 0}, 1, 1); }).find("resolution"), std::string::npos);
        EXPECT_NE(message([] { GridGeometry(1.0, {std::nan(""), 0}, 1, 1); }).find("origin"), std::string::npos);
        EXPECT_NE(message([] { GridGeometry(1.0, {0, 0}, 0, 1); }).find("size"), std::string::npos);
    }
}  // namespace trav
