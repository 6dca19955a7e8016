#include "SimTestSupport.h"

#include "trav/sim/Vehicle.h"

#include <cmath>

namespace trav::sim::test
{
    namespace
    {
        double headingOf(const Eigen::Isometry3d &T)
        {
            return std::atan2(T.linear()(1, 0), T.linear()(0, 0));
        }

        double wrap(double angle)
        {
            return std::atan2(std::sin(angle), std::cos(angle));
        }
    }  // namespace

    class ScenarioDrive : public ::testing::TestWithParam<Scenario>
    {
    };

    TEST_P(ScenarioDrive, WheelsStayOnTraversableGroundAroundTheWholeLoop)
    {
        const World world = makeWorld(GetParam(), 4);
        const VehicleOptions options;
        const double duration = world.route().length / options.min_speed;  // at least one full loop
        const std::vector<VehicleState> track = driveRoute(world, options, duration, 4);
        double travelled = 0.0;
        int off_route = 0;
        for (std::size_t k = 0; k < track.size(); ++k)
        {
            const Eigen::Isometry3d &T = track[k].T_world_vehicle;
            for (const Eigen::Vector3d &wheel : options.geometry.wheelContactPoints())
            {
                const Eigen::Vector3d p = T * wheel;
                if (!world.isTraversable(p.x(), p.y()) && ++off_route <= 5)
                    ADD_FAILURE() << "pose " << k << ": wheel on " << toString(world.materialAt(p.x(), p.y()))
                                  << " at (" << p.x() << ", " << p.y() << ")";
            }
            if (k > 0)
                travelled += (T.translation() - track[k - 1].T_world_vehicle.translation()).norm();
        }
        EXPECT_EQ(off_route, 0);
        EXPECT_GT(travelled, world.route().length);
    }

    INSTANTIATE_TEST_SUITE_P(Scenarios, ScenarioDrive, ::testing::ValuesIn(kAllScenarios), scenarioName);

    TEST(Vehicle, PosesAreAt50HzWithBoundedCurvatureAndSpeed)
    {
        const World world = makeWorld(Scenario::MountainRoad, 5);
        const VehicleOptions options;
        const std::vector<VehicleState> track = driveRoute(world, options, 60.0, 5);
        ASSERT_EQ(track.size(), 3001u);
        const double max_curvature = 1.0 / options.minTurningRadius();
        EXPECT_NEAR(options.minTurningRadius(), 2.8 / std::tan(0.5), 1e-12);
        double fastest = 0.0;
        double slowest = 1e9;
        for (std::size_t k = 0; k < track.size(); ++k)
        {
            ASSERT_EQ(track[k].stamp_ns, static_cast<std::int64_t>(k) * 20000000);
            ASSERT_LT((track[k].T_world_vehicle.linear().transpose() * track[k].T_world_vehicle.linear() -
                       Eigen::Matrix3d::Identity())
                          .cwiseAbs()
                          .maxCoeff(),
                      1e-9);
            if (k == 0)
                continue;
            const Eigen::Isometry3d &a = track[k - 1].T_world_vehicle;
            const Eigen::Isometry3d &b = track[k].T_world_vehicle;
            const double distance = (b.translation() - a.translation()).head<2>().norm();
            ASSERT_GT(distance, 0.0);
            EXPECT_LE(std::abs(wrap(headingOf(b) - headingOf(a))) / distance, max_curvature * 1.01) << k;
            const double speed = distance / 0.02;
            fastest = std::max(fastest, speed);
            slowest = std::min(slowest, speed);
        }
        EXPECT_GE(slowest, options.min_speed * 0.95);
        EXPECT_LE(fastest, options.max_speed * 1.01);
        EXPECT_GT(fastest - slowest, 0.5);  // the speed varies
    }

    TEST(Vehicle, PosesSitOnTheTerrain)
    {
        const World world = makeWorld(Scenario::OffroadSummer, 6);
        const VehicleOptions options;
        const std::vector<VehicleState> track = driveRoute(world, options, 30.0, 6);
        double largest_tilt = 0.0;
        for (const VehicleState &state : track)
        {
            const Eigen::Isometry3d &T = state.T_world_vehicle;
            double mean_gap = 0.0;
            for (const Eigen::Vector3d &wheel : options.geometry.wheelContactPoints())
            {
                const Eigen::Vector3d p = T * wheel;
                mean_gap += (p.z() - world.heightAt(p.x(), p.y())) / 4.0;
            }
            EXPECT_NEAR(mean_gap, 0.0, 0.03);
            largest_tilt = std::max(largest_tilt, std::acos(T.linear()(2, 2)));
        }
        EXPECT_GT(largest_tilt, 0.01);  // the terrain is not flat
        EXPECT_LT(largest_tilt, 0.35);
    }

    TEST(Vehicle, OdometryDriftAccumulatesSlowly)
    {
        const World world = makeWorld(Scenario::OffroadSummer, 7);
        const std::vector<VehicleState> truth = driveRoute(world, VehicleOptions{}, 40.0, 7);
        const std::vector<Eigen::Isometry3d> drifted = driftedPoses(truth, OdometryDriftOptions{}, 7);
        ASSERT_EQ(drifted.size(), truth.size());
        EXPECT_TRUE(drifted.front().isApprox(truth.front().T_world_vehicle));
        const auto error = [&](std::size_t k) {
            return (drifted[k].translation() - truth[k].T_world_vehicle.translation()).norm();
        };
        double travelled = 0.0;
        for (std::size_t k = 1; k < truth.size(); ++k)
            travelled += (truth[k].T_world_vehicle.translation() - truth[k - 1].T_world_vehicle.translation()).norm();
        const std::size_t quarter = truth.size() / 4;
        EXPECT_GT(error(truth.size() - 1), error(quarter));
        EXPECT_GT(error(truth.size() - 1), 0.002 * travelled);
        EXPECT_LT(error(truth.size() - 1), 0.05 * travelled);
        EXPECT_NE(driftedPoses(truth, OdometryDriftOptions{}, 8).back().translation(), drifted.back().translation());
    }

    TEST(Vehicle, BadOptionsAreNamed)
    {
        VehicleOptions options;
        options.max_steering = 0.0;
        EXPECT_NE(options.validate().find("max_steering"), std::string::npos);
        options = VehicleOptions{};
        options.max_speed = 1.0;
        EXPECT_NE(options.validate().find("max_speed"), std::string::npos);
        options = VehicleOptions{};
        options.geometry.wheelbase = -1.0;
        EXPECT_NE(options.validate().find("geometry.wheelbase"), std::string::npos);
        const World world = makeFlatWorld(FlatWorldSpec{});
        EXPECT_THROW(driveRoute(world, options, 1.0, 1), InputError);
        EXPECT_THROW(driveRoute(world, VehicleOptions{}, -1.0, 1), InputError);
        EXPECT_EQ(driveRoute(world, VehicleOptions{}, 0.0, 1).size(), 1u);
    }
}  // namespace trav::sim::test
