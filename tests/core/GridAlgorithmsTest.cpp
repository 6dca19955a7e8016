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
}  // namespace trav
