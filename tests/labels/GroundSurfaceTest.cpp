// The ground estimate follows slopes, ignores what stands on the ground, and says where it knows nothing.
#include "trav/core/Error.h"
#include "trav/labels/GroundSurface.h"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <limits>
#include <random>

namespace trav::labels
{
    namespace
    {
        /// Points every `spacing` metres on z = height(x, y) within `radius` of the origin, with noise.
        std::vector<Eigen::Vector3f> sampleSurface(const std::function<double(double, double)> &height, double radius,
                                                   double spacing = 0.1, double noise = 0.01)
        {
            std::mt19937 random(5);
            std::normal_distribution<double> jitter(0.0, noise > 0.0 ? noise : 1.0);
            std::vector<Eigen::Vector3f> points;
            for (double x = -radius; x <= radius; x += spacing)
                for (double y = -radius; y <= radius; y += spacing)
                    if (std::hypot(x, y) <= radius)
                        points.emplace_back(x, y, height(x, y) + (noise > 0.0 ? jitter(random) : 0.0));
            return points;
        }

        TEST(GroundSurface, FollowsAFlatGround)
        {
            const GroundSurface ground = GroundSurface::estimate(sampleSurface([](double, double) { return -1.5; }, 10.0));
            for (const auto &[x, y] : {std::pair{0.0, 0.0}, {5.0, -3.0}, {-8.0, 4.0}})
            {
                ASSERT_TRUE(ground.heightAt(x, y)) << x << ", " << y;
                EXPECT_NEAR(*ground.heightAt(x, y), -1.5, 0.03);
            }
            EXPECT_GT(ground.groundCellCount(), 1000u);
        }

        TEST(GroundSurface, FollowsSteepSlopes)
        {
            for (const double degrees : {15.0, 30.0})
            {
                const double gradient = std::tan(degrees * 3.14159265358979323846 / 180.0);
                const auto slope = [gradient](double x, double y) { return gradient * (0.8 * x + 0.6 * y); };
                const GroundSurface ground = GroundSurface::estimate(sampleSurface(slope, 10.0));
                for (const auto &[x, y] : {std::pair{0.0, 0.0}, {6.0, 2.0}, {-5.0, -5.0}})
                {
                    ASSERT_TRUE(ground.heightAt(x, y)) << degrees << " deg at " << x << ", " << y;
                    EXPECT_NEAR(*ground.heightAt(x, y), slope(x, y), 0.05) << degrees << " deg";
                }
            }
        }

        TEST(GroundSurface, IgnoresABoxStandingOnIt)
        {
            // A 2 m x 2 m x 1.5 m box at (5, 0): only its top is sampled (as if its walls were hidden).
            std::vector<Eigen::Vector3f> points;
            for (const Eigen::Vector3f &p : sampleSurface([](double, double) { return 0.0; }, 10.0))
                if (std::abs(p.x() - 5.0) > 1.0 || std::abs(p.y()) > 1.0)
                    points.push_back(p);
            for (const Eigen::Vector3f &p : sampleSurface([](double, double) { return 1.5; }, 10.0))
                if (std::abs(p.x() - 5.0) <= 1.0 && std::abs(p.y()) <= 1.0)
                    points.push_back(p);
            const GroundSurface ground = GroundSurface::estimate(points);
            for (const auto &[x, y] : {std::pair{5.0, 0.0}, {4.2, 0.8}, {5.9, -0.5}})
            {
                ASSERT_TRUE(ground.heightAt(x, y)) << x << ", " << y;
                EXPECT_NEAR(*ground.heightAt(x, y), 0.0, 0.05) << x << ", " << y;
            }
        }

        TEST(GroundSurface, HasNoGroundWhereThereAreNoPoints)
        {
            const GroundSurface ground = GroundSurface::estimate(sampleSurface([](double, double) { return 0.0; }, 5.0));
            EXPECT_FALSE(ground.heightAt(20.0, 0.0));
            EXPECT_FALSE(ground.heightAt(100.0, 0.0));  // off the extent
            EXPECT_FALSE(ground.heightAt(std::numeric_limits<double>::quiet_NaN(), 0.0));
            EXPECT_FALSE(GroundSurface::estimate({}).heightAt(0.0, 0.0));
            EXPECT_FALSE(GroundSurface().heightAt(0.0, 0.0));
        }

        TEST(GroundSurface, SkipsNonFinitePoints)
        {
            std::vector<Eigen::Vector3f> points = sampleSurface([](double, double) { return 0.0; }, 5.0);
            const float nan = std::numeric_limits<float>::quiet_NaN();
            points.insert(points.begin(), 100, Eigen::Vector3f(nan, 0.0f, 0.0f));
            points.emplace_back(1.0f, 1.0f, std::numeric_limits<float>::infinity());
            const GroundSurface ground = GroundSurface::estimate(points);
            ASSERT_TRUE(ground.heightAt(1.0, 1.0));
            EXPECT_NEAR(*ground.heightAt(1.0, 1.0), 0.0, 0.03);
        }

        TEST(GroundSurface, HeightAndFootAlongATiltedUp)
        {
            const GroundSurface ground =
                GroundSurface::estimate(sampleSurface([](double, double) { return 0.0; }, 5.0, 0.1, 0.0));
            // Up tilted by 20 deg about y: a point 1 m above the ground along up stands 0.342 m beside its foot.
            const double tilt = 20.0 * 3.14159265358979323846 / 180.0;
            const Eigen::Vector3d up(std::sin(tilt), 0.0, std::cos(tilt));
            const Eigen::Vector3d foot(2.0, 1.0, 0.0);
            const auto height_and_foot = ground.heightAndFoot(foot + 1.0 * up, up);
            ASSERT_TRUE(height_and_foot);
            EXPECT_NEAR(height_and_foot->first, 1.0, 0.03);
            EXPECT_NEAR((height_and_foot->second - foot).head<2>().norm(), 0.0, 0.03);
            EXPECT_FALSE(ground.heightAndFoot(Eigen::Vector3d(2.0, 1.0, 1.0), Eigen::Vector3d::UnitX()));
        }

        TEST(GroundSurface, RejectsBadOptions)
        {
            GroundOptions options;
            EXPECT_EQ(options.validate(), "");
            options.cell_size = 0.0;
            EXPECT_NE(options.validate().find("cell_size"), std::string::npos);
            EXPECT_THROW(GroundSurface::estimate({}, options), InputError);
            options = GroundOptions();
            options.max_slope_deg = 95.0;
            EXPECT_NE(options.validate().find("max_slope_deg"), std::string::npos);
            options = GroundOptions();
            options.min_patch_cells = 2;
            EXPECT_NE(options.validate().find("min_patch_cells"), std::string::npos);
        }
    }  // namespace
}  // namespace trav::labels
