// The live cost layer on its own thread while Hybrid-A* plans on the maps it published (issue 5: "it can run on
// its own thread while planners solve on earlier snapshots"). CI's TSan job runs this: three threads touch the
// layer's data (perception calls update(), the obstacle detector runs beside it, the planner reads snapshots).
//
// LibTorch's OpenMP runtime is not instrumented for ThreadSanitizer (its barriers are invisible to it), so the
// test runs LibTorch's intra-op work on one thread: the threads under test are this test's and trav's own.
#include "trav/drive/Drive.h"
#include "trav/learning/ModelFiles.h"
#include "trav/online/TraversabilityCostLayer.h"
#include "trav/planners/HybridAStar.h"
#include "trav/plugin/CostLayer.h"
#include "trav/plugin/TraversabilitySetup.h"

#include "TempDir.h"
#include "TinyLiveSetup.h"

#include <ATen/Parallel.h>
#include <gtest/gtest.h>
#include <ompl/base/ScopedState.h>
#include <ompl/base/spaces/SE2StateSpace.h>
#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <thread>

namespace trav::online
{
    namespace
    {
        constexpr int kCells = 64;  // a 12.8 m BEV keeps the test fast under ThreadSanitizer

        /// Everything a map holds, folded into one number: a snapshot must not change while it is planned on.
        double checksum(const TraversabilityMap &map)
        {
            double sum = 0.0;
            const GridGeometry &grid = map.geometry();
            for (int y = 0; y < grid.sizeY(); ++y)
                for (int x = 0; x < grid.sizeX(); ++x)
                {
                    const CellIndex cell{x, y};
                    sum += (x + 1.0) * (y + 2.0) *
                           (map.probability(cell) + 2.0 * map.observed(cell) + 4.0 * map.lethal(cell));
                }
            return sum;
        }
    }  // namespace

    TEST(LiveLayerConcurrency, HybridAStarPlansOnEachSnapshotWhileTheLayerUpdatesOnItsOwnThread)
    {
        at::set_num_threads(1);
        ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
        ompl::RNG::setSeed(3);
        const test::TempDir folder;
        constexpr int kFeatureDim = 8;
        test::simulateShortDrive(24, folder.file("drive"));
        test::saveTinyModel(kCells, kFeatureDim, folder.file("model"));

        const drive::Drive drive = drive::Drive::open(folder.file("drive"));
        CostLayerOptions options;
        options.bev.rows = options.bev.cols = kCells;
        options.map.cells = kCells;
        ASSERT_TRUE(options.concurrent_obstacles);  // the detector's own thread is part of what is tested
        plugin::CostLayer maps;
        TraversabilityCostLayer perception(drive.spec(), learning::TraversabilityModel::load(folder.file("model")),
                                           options, PrototypeBank(kFeatureDim),
                                           [&maps](std::shared_ptr<const TraversabilityMap> map, double stamp) {
                                               maps.publish(std::move(map), stamp);
                                           });

        // Perception publishes map v, then waits until the planner has taken v before it computes v + 1: every
        // update after the first runs while a solve on the previous snapshot is in progress.
        std::atomic<std::uint64_t> taken_version{0};
        std::atomic<bool> planner_stopped{false}, driving{true};
        std::size_t published = 0;
        std::thread perception_thread([&] {
            for (const drive::Frame &frame : drive.frames())
            {
                const CostLayerFrame result = perception.update(liveFrameFromDrive(drive, frame));
                if (!result.published)
                    continue;
                ++published;
                while (taken_version.load() < maps.version() && !planner_stopped.load())
                    std::this_thread::sleep_for(std::chrono::microseconds(200));
            }
            driving = false;
        });

        int solves = 0, exact = 0;
        std::uint64_t planned_version = 0;
        while (driving.load() || maps.version() != planned_version)
        {
            const auto snapshot = maps.latest();
            if (!snapshot || snapshot->version == planned_version)
            {
                std::this_thread::sleep_for(std::chrono::microseconds(200));
                continue;
            }
            planned_version = snapshot->version;
            const double before = checksum(*snapshot->map);
            taken_version = planned_version;  // perception goes on with the next frame now

            // From the vehicle's pose at the map's stamp to 3 m ahead of it, on exactly this snapshot.
            const auto pose = drive.poses().poseAt(snapshot->stamp);
            EXPECT_TRUE(pose.has_value()) << "map " << planned_version;
            if (!pose)
                continue;
            plugin::CostLayer pinned(snapshot->map, snapshot->stamp);
            plugin::PlanningOptions planning_options;
            planning_options.space = plugin::SpaceType::ReedsShepp;
            planning_options.turning_radius = 2.0;
            planning_options.footprint = {1.0, 0.6, 0.2};
            planning_options.unknown_policy = plugin::UnknownPolicy::AllowAtCost;
            planning_options.lethal_probability = 0.0;
            auto planning = plugin::makeTraversabilityPlanning(pinned, planning_options);
            ompl::geometric::SimpleSetup &ss = *planning.setup;
            const double yaw = std::atan2((*pose)(1, 0), (*pose)(0, 0));
            const Eigen::Vector2d position = pose->translation().head<2>();
            ompl::base::ScopedState<ompl::base::SE2StateSpace> start(ss.getStateSpace()), goal(ss.getStateSpace());
            start->setXY(position.x(), position.y());
            start->setYaw(yaw);
            goal->setXY(position.x() + 3.0 * std::cos(yaw), position.y() + 3.0 * std::sin(yaw));
            goal->setYaw(yaw);
            ss.setStartAndGoalStates(start, goal);
            ss.setPlanner(std::make_shared<planners::HybridAStar>(ss.getSpaceInformation()));
            ++solves;
            if (ss.solve(0.2) == ompl::base::PlannerStatus::EXACT_SOLUTION)
            {
                ++exact;
                const ompl::geometric::PathGeometric &path = ss.getSolutionPath();
                for (std::size_t i = 0; i + 1 < path.getStateCount(); ++i)
                    EXPECT_TRUE(planning.motion_validator->checkMotion(path.getState(i), path.getState(i + 1)))
                        << "map " << planned_version << ", motion " << i;
            }
            // Newer maps arrived meanwhile; this one is as it was.
            EXPECT_EQ(checksum(*snapshot->map), before) << "map " << planned_version;
        }
        planner_stopped = true;
        perception_thread.join();

        ASSERT_GT(published, 10u);
        EXPECT_EQ(maps.version(), published);
        EXPECT_EQ(solves, static_cast<int>(published));  // one solve per snapshot: the handshake held
        EXPECT_GT(exact, 0) << "no solve reached the goal: the test plans on nothing";
        std::cout << published << " maps published, " << exact << " of " << solves << " solves reached the goal\n";
    }
}  // namespace trav::online
