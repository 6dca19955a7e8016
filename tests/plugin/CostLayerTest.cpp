// Snapshots: a planner keeps one consistent map for a whole solve while a producer publishes newer ones.
// Run this under ThreadSanitizer (CI's TSan job builds with -DTRAV_TSAN=ON).
#include "PluginTestMaps.h"

#include "trav/core/Error.h"
#include "trav/plugin/TraversabilitySetup.h"

#include <ompl/geometric/planners/rrt/RRTConnect.h>
#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>

#include <gtest/gtest.h>

#include <atomic>
#include <thread>

namespace trav::plugin
{
    namespace og = ompl::geometric;
    using test::se2State;

    namespace
    {
        // A 30 m map with a wall across it whose gap moves with `phase`.
        std::shared_ptr<TraversabilityMap> mapWithGap(int phase)
        {
            auto map = test::uniformMap(0.2, 150, 1.0F);
            const int gap_start = 20 + (phase * 7) % 90;
            for (int y = 0; y < 150; ++y)
                if (y < gap_start || y >= gap_start + 35)
                    for (int x = 70; x < 75; ++x)
                        map->setObserved({x, y}, 0.0F, true);
            return map;
        }
    }  // namespace

    TEST(CostLayer, PublishesVersionsInOrder)
    {
        CostLayer layer;
        EXPECT_EQ(layer.latest(), nullptr);
        EXPECT_EQ(layer.version(), 0U);
        EXPECT_EQ(layer.publish(test::uniformMap(1.0, 4, 1.0F), 1.5), 1U);
        EXPECT_EQ(layer.publish(test::uniformMap(1.0, 4, 0.5F), 2.5), 2U);
        EXPECT_EQ(layer.latest()->version, 2U);
        EXPECT_DOUBLE_EQ(layer.latest()->stamp, 2.5);
        EXPECT_THROW(layer.publish(nullptr), InputError);
        EXPECT_THROW(PlanningContext(PlanningOptions{}, CostLayer{}), InputError);
    }

    TEST(CostLayer, PlannerSeesOneSnapshotPerSolveWhileMapsArrive)
    {
        ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
        ompl::RNG::setSeed(5);
        CostLayer layer(mapWithGap(0));
        PlanningOptions options;
        options.space = SpaceType::SE2;
        options.footprint = {1.0, 0.6, 0.2};
        auto planning = makeTraversabilityPlanning(layer, options);
        og::SimpleSetup &ss = *planning.setup;
        ss.setPlanner(std::make_shared<og::RRTConnect>(ss.getSpaceInformation()));
        ss.setStartAndGoalStates(se2State(ss.getStateSpace(), 5, 15, 0), se2State(ss.getStateSpace(), 25, 15, 0));

        std::atomic<bool> done{false};
        std::thread producer([&] {
            for (int phase = 1; !done.load(); ++phase)
            {
                layer.publish(mapWithGap(phase), phase);
                std::this_thread::sleep_for(std::chrono::milliseconds(2));
            }
        });

        int solves_on_distinct_maps = 0;
        std::uint64_t last_version = 0;
        for (int round = 0; round < 12; ++round)
        {
            // Wait for a map the planner has not seen yet, so every round plans on a new snapshot.
            while (layer.version() == last_version)
                std::this_thread::yield();
            planning.context->refresh(layer);
            const auto pinned = planning.context->sharedMap();
            ss.clear();
            const auto status = ss.solve(0.5);
            // Nothing the producer did reached this solve: the context holds the same map, and the path
            // is valid on it, motion by motion.
            ASSERT_EQ(planning.context->sharedMap(), pinned);
            if (status == ompl::base::PlannerStatus::EXACT_SOLUTION)
            {
                const og::PathGeometric &path = ss.getSolutionPath();
                for (std::size_t i = 0; i + 1 < path.getStateCount(); ++i)
                    ASSERT_TRUE(planning.motion_validator->checkMotion(path.getState(i), path.getState(i + 1)));
            }
            if (pinned->snapshot().version != last_version)
                ++solves_on_distinct_maps;
            last_version = pinned->snapshot().version;
        }
        done = true;
        producer.join();
        EXPECT_EQ(solves_on_distinct_maps, 12);
    }
}  // namespace trav::plugin
