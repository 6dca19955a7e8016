#include "trav/core/GridAlgorithms.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

namespace trav
{
    TEST(EuclideanDistanceTransform, MatchesBruteForce)
    {
        std::mt19937 rng(7);
        std::bernoulli_distribution obstacle(0.03);
        const int nx = 37;
        const int ny = 23;
        MaskLayer blocked = MaskLayer::Zero(nx, ny);
        for (int y = 0; y < ny; ++y)
            for (int x = 0; x < nx; ++x)
                blocked(x, y) = obstacle(rng) ? 1 : 0;
        const FloatLayer d = euclideanDistanceTransform(blocked, 0.2);
        for (int y = 0; y < ny; ++y)
            for (int x = 0; x < nx; ++x)
            {
                double best = std::numeric_limits<double>::infinity();
                for (int v = 0; v < ny; ++v)
                    for (int u = 0; u < nx; ++u)
                        if (blocked(u, v) != 0)
                            best = std::min(best, 0.2 * std::hypot(u - x, v - y));
                ASSERT_NEAR(d(x, y), best, 1e-5) << "cell " << x << ", " << y;
            }
    }

    TEST(EuclideanDistanceTransform, IsInfiniteWithoutObstacles)
    {
        const FloatLayer d = euclideanDistanceTransform(MaskLayer::Zero(5, 4), 1.0);
        EXPECT_TRUE(std::isinf(d(2, 2)));
    }

    TEST(SegmentIntegral, IsExactForPiecewiseConstantFields)
    {
        const GridGeometry g(1.0, {0.0, 0.0}, 4, 4);
        FloatLayer f = FloatLayer::Constant(4, 4, 1.0F);
        f(1, 0) = 3.0F;
        // Along row 0 from x = 0.5 to x = 2.5: 0.5 * 1 + 1 * 3 + 0.5 * 1.
        EXPECT_NEAR(segmentIntegral(f, g, {0.5, 0.5}, {2.5, 0.5}, 9.0), 4.0, 1e-12);
        // Diagonal through cells (0,0), (1,1), (2,2): length sqrt(2) each, all cost 1.
        EXPECT_NEAR(segmentIntegral(f, g, {0.0, 0.0}, {3.0, 3.0}, 9.0), 3.0 * std::sqrt(2.0), 1e-12);
        // Off the grid the outside value counts: 1 m inside at cost 1, 1 m outside at 9.
        EXPECT_NEAR(segmentIntegral(f, g, {3.0, 0.5}, {5.0, 0.5}, 9.0), 10.0, 1e-12);
        // Reversing the segment gives the same integral.
        EXPECT_NEAR(segmentIntegral(f, g, {2.5, 0.5}, {0.5, 0.5}, 9.0), 4.0, 1e-12);
        EXPECT_EQ(segmentIntegral(f, g, {1.0, 1.0}, {1.0, 1.0}, 9.0), 0.0);
    }

    TEST(SegmentIntegral, IsAdditiveAlongSplitSegments)
    {
        std::mt19937 rng(3);
        std::uniform_real_distribution<float> value(1.0F, 5.0F);
        std::uniform_real_distribution<double> coordinate(-1.0, 11.0);
        const GridGeometry g(0.5, {0.0, 0.0}, 20, 20);
        FloatLayer f(20, 20);
        for (int y = 0; y < 20; ++y)
            for (int x = 0; x < 20; ++x)
                f(x, y) = value(rng);
        for (int trial = 0; trial < 200; ++trial)
        {
            const Eigen::Vector2d a(coordinate(rng), coordinate(rng));
            const Eigen::Vector2d b(coordinate(rng), coordinate(rng));
            const double t = std::uniform_real_distribution<double>(0.0, 1.0)(rng);
            const Eigen::Vector2d m = a + t * (b - a);
            const double whole = segmentIntegral(f, g, a, b, 2.0);
            const double split = segmentIntegral(f, g, a, m, 2.0) + segmentIntegral(f, g, m, b, 2.0);
            ASSERT_NEAR(whole, split, 1e-9 * (1.0 + whole));
            // Bounded by the field's range times the length.
            ASSERT_GE(whole, 1.0 * (b - a).norm() - 1e-9);
            ASSERT_LE(whole, 5.0 * (b - a).norm() + 1e-9);
        }
    }
}  // namespace trav
