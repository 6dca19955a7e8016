// trav drive's pieces with hand-computed answers: the footprint check against a flat world's ground truth and
// the pure-pursuit follower on a straight line and on a circle.
#include "app/ClosedLoopDrive.h"

#include "trav/sim/World.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

namespace trav::app
{
    namespace
    {
        constexpr double kPi = 3.14159265358979323846;

        /// A flat asphalt world with one 1 m x 1 m x 1 m rock box centred at (10, 0).
        sim::World worldWithRock()
        {
            sim::FlatWorldSpec spec;
            sim::WorldObject rock;
            rock.shape = sim::ObjectShape::Box;
            rock.surface = sim::SurfaceClass::Rock;
            rock.centre = Eigen::Vector3d(10.0, 0.0, 0.5);
            rock.half_extents = Eigen::Vector3d(0.5, 0.5, 0.5);
            spec.objects.push_back(rock);
            return sim::makeFlatWorld(spec);
        }

        std::vector<curves::Pose2D> straightLine(double length)
        {
            std::vector<curves::Pose2D> path;
            for (double x = 0.0; x <= length + 1e-9; x += 0.1)
                path.push_back({x, 0.0, 0.0});
            return path;
        }
    }  // namespace

    TEST(ClosedLoopFootprint, CountsTheSamplesOverAKnownObstacle)
    {
        const sim::World world = worldWithRock();
        drive::VehicleGeometry geometry;  // 4.5 m x 2 m (the default car)
        geometry.rear_overhang = 1.0;
        // Far from the rock: (45 + 1) x (20 + 1) samples at 0.1 m, none on an obstacle.
        const FootprintCheck free = checkFootprint(world, geometry, {0.0, 0.0, 0.0});
        EXPECT_EQ(free.samples, 46u * 21u);
        EXPECT_EQ(free.non_traversable, 0u);
        EXPECT_FALSE(free.collision());
        // Rear axle at (8.55, 0.05): samples at x = 7.55 + 0.1 i, y = -0.95 + 0.1 j. The rock covers
        // [9.5, 10.5] x [-0.5, 0.5]: i = 20..29 and j = 5..14, so 10 x 10 samples are on it.
        const FootprintCheck hit = checkFootprint(world, geometry, {8.55, 0.05, 0.0});
        EXPECT_EQ(hit.non_traversable, 100u);
        EXPECT_TRUE(hit.collision());
        // Turned by 90 degrees with the rear axle at (10, -2): the body spans x in [9, 11], y in [-3, 1.5].
        EXPECT_TRUE(checkFootprint(world, geometry, {10.0, -2.0, kPi / 2}).collision());
        // Beside the rock (body y in [0.85, 2.85], a 0.35 m gap): no collision.
        EXPECT_FALSE(checkFootprint(world, geometry, {8.0, 1.85, 0.0}).collision());
        // Leaving the 120 m x 120 m world: samples off it are unknown, not collisions.
        const FootprintCheck edge = checkFootprint(world, geometry, {59.0, 0.0, 0.0});
        EXPECT_GT(edge.unknown, 0u);
        EXPECT_FALSE(edge.collision());
    }

    TEST(ClosedLoopFollower, FollowsAStraightLineAndStopsBeforeItsEnd)
    {
        sim::VehicleOptions vehicle;
        PathFollower follower(vehicle, 5.0, 2.0);
        follower.setPath(straightLine(60.0));
        VehicleMotion state;
        state.rear_axle = {0.0, 0.5};  // half a metre off the line, at rest
        double driven = 0.0, worst_after_settling = 0.0, top_speed = 0.0;
        for (int i = 0; i < 30000; ++i)  // 30 s at 1 kHz
        {
            driven += follower.step(state, 0.001);
            top_speed = std::max(top_speed, state.speed);
            if (state.rear_axle.x() > 20.0)
                worst_after_settling = std::max(worst_after_settling, std::abs(state.rear_axle.y()));
        }
        EXPECT_LT(worst_after_settling, 0.02);      // within 2 cm of the line after 20 m
        EXPECT_NEAR(top_speed, 5.0, 1e-9);           // reaches the cruise speed
        EXPECT_DOUBLE_EQ(state.speed, 0.0);          // and stops
        EXPECT_GT(state.rear_axle.x(), 60.0 - 0.5 - 0.1);  // 0.5 m short of the end (kStopMargin)
        EXPECT_LT(state.rear_axle.x(), 60.0);
        EXPECT_NEAR(driven, state.rear_axle.x(), 0.05);
        EXPECT_LT(std::abs(state.steering), 0.01);
    }

    TEST(ClosedLoopFollower, TracksACircleAtItsRadius)
    {
        // Pure pursuit on a circle of radius R is exact in steady state: the circle through the rear axle,
        // tangent to the heading, through a target at chord L on the same circle is that circle.
        const double R = 10.0;
        std::vector<curves::Pose2D> path;
        for (double a = -kPi / 2; a <= 3.0 * kPi / 2; a += 0.01)  // counter-clockwise from (0, -R)
            path.push_back({R * std::cos(a), R * std::sin(a), a + kPi / 2});
        sim::VehicleOptions vehicle;
        PathFollower follower(vehicle, 3.0, 2.0);  // 3 m/s: lookahead 3 m; steering atan(2.8 / 10) < 0.5
        follower.setPath(path);
        VehicleMotion state;
        state.rear_axle = {0.0, -R};
        state.yaw = 0.0;
        double worst = 0.0;
        for (int i = 0; i < 15000; ++i)  // 15 s: about 40 m of the 63 m circle
        {
            follower.step(state, 0.001);
            if (i > 5000)
                worst = std::max(worst, std::abs(state.rear_axle.norm() - R));
        }
        EXPECT_LT(worst, 0.05);
        EXPECT_NEAR(state.speed, 3.0, 1e-6);
    }

    TEST(ClosedLoopOptions, ValidateNamesTheOption)
    {
        ClosedLoopOptions options;
        options.model = "m";
        options.out = "o";
        EXPECT_EQ(options.validate(), "");
        options.frames_per_second = 0.0;
        EXPECT_NE(options.validate().find("frames_per_second"), std::string::npos);
        options.frames_per_second = 2.0;
        options.horizon = 2.0;
        EXPECT_NE(options.validate().find("horizon"), std::string::npos);
        options.horizon = 20.0;
        options.cruise_speed = 100.0;
        EXPECT_NE(options.validate().find("cruise_speed"), std::string::npos);
        options.cruise_speed = 5.0;
        options.planning.space = plugin::SpaceType::ReedsShepp;
        EXPECT_NE(options.validate().find("dubins"), std::string::npos);
    }
}  // namespace trav::app
