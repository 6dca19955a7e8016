// install() / makeTraversabilityPlanning(): one call makes OMPL's planners plan on the map.
#include "PluginTestMaps.h"

#include "trav/core/Error.h"
#include "trav/plugin/TraversabilitySetup.h"

#include <ompl/base/spaces/DubinsStateSpace.h>
#include <ompl/base/spaces/ReedsSheppStateSpace.h>
#include <ompl/geometric/planners/rrt/RRTstar.h>
#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>

#include <gtest/gtest.h>

namespace trav::plugin
{
    namespace ob = ompl::base;
    namespace og = ompl::geometric;
    using test::se2State;

    TEST(Setup, RefusesASpaceThatIsNotTheOneAskedFor)
    {
        CostLayer layer(test::uniformMap(0.2, 50, 1.0F));
        PlanningOptions options;
        options.space = SpaceType::Dubins;
        auto context = std::make_shared<PlanningContext>(options, layer);
        og::SimpleSetup rs(std::make_shared<ob::ReedsSheppStateSpace>(5.0));
        EXPECT_THROW(install(rs, context), InputError);
        og::SimpleSetup wrong_radius(std::make_shared<ob::DubinsStateSpace>(2.0));
        try
        {
            install(wrong_radius, context);
            FAIL() << "a turning radius mismatch was accepted";
        }
        catch (const InputError &e)
        {
            EXPECT_NE(std::string(e.what()).find("turning radius"), std::string::npos) << e.what();
        }
        og::SimpleSetup right(std::make_shared<ob::DubinsStateSpace>(5.0));
        const TraversabilityPlanning planning = install(right, context);
        EXPECT_EQ(right.getOptimizationObjective(), planning.objective);
        const auto &bounds = right.getStateSpace()->as<ob::SE2StateSpace>()->getBounds();
        EXPECT_DOUBLE_EQ(bounds.high[0], 10.0);
        EXPECT_DOUBLE_EQ(bounds.high[1], 10.0);
    }

    TEST(Setup, OmplRrtStarFindsAValidPathAroundAWall)
    {
        ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
        ompl::RNG::setSeed(3);
        auto map = test::uniformMap(0.2, 150, 1.0F);
        for (int y = 0; y < 110; ++y)
            for (int x = 70; x < 75; ++x)
                map->setObserved({x, y}, 0.0F, true);
        CostLayer layer(map);
        PlanningOptions options;
        options.space = SpaceType::ReedsShepp;
        options.turning_radius = 3.0;
        options.footprint = {2.0, 1.0, 0.5};
        auto planning = makeTraversabilityPlanning(layer, options);
        og::SimpleSetup &ss = *planning.setup;
        auto rrt = std::make_shared<og::RRTstar>(ss.getSpaceInformation());
        rrt->setRange(4.0);
        ss.setPlanner(rrt);
        ss.setStartAndGoalStates(se2State(ss.getStateSpace(), 5, 5, 0), se2State(ss.getStateSpace(), 25, 5, 0), 0.5);
        // Any path is good enough, so RRT* stops at its first one: deterministic for the seed, whatever
        // the machine's load.
        planning.objective->setCostThreshold(ob::Cost(1e9));
        ASSERT_EQ(ss.solve(30.0), ob::PlannerStatus::EXACT_SOLUTION);
        og::PathGeometric path = ss.getSolutionPath();
        path.interpolate();
        for (std::size_t i = 0; i + 1 < path.getStateCount(); ++i)
            ASSERT_TRUE(planning.motion_validator->checkMotion(path.getState(i), path.getState(i + 1)));
        // Around the wall's end at y = 22 m: the path climbs above it.
        double highest = 0.0;
        for (std::size_t i = 0; i < path.getStateCount(); ++i)
            highest = std::max(highest, path.getState(i)->as<ob::SE2StateSpace::StateType>()->getY());
        EXPECT_GT(highest, 22.0);
        // The path cost is the objective's integral: on a p = 1 map, its length.
        EXPECT_GT(path.cost(planning.objective).value(), 2.0 * (22.0 - 5.0));
    }
}  // namespace trav::plugin
