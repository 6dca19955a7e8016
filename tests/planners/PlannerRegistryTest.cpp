#include "PlannerTestFixtures.h"

#include "trav/planners/HybridAStar.h"
#include "trav/planners/PlannerRegistry.h"

#include <ompl/base/objectives/PathLengthOptimizationObjective.h>
#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <limits>
#include <stdexcept>

namespace trav::planners::test
{
    namespace
    {
        struct Seeded : ::testing::Environment
        {
            void SetUp() override
            {
                ompl::RNG::setSeed(20240611);
                ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
            }
        };
        [[maybe_unused]] ::testing::Environment *const seeded_env = ::testing::AddGlobalTestEnvironment(new Seeded);
    }  // namespace

    TEST(PlannerRegistry, KnowsTheBuiltInNames)
    {
        std::vector<std::string> expected = {"hybrid_astar", "rrtstar", "informed_rrtstar", "bitstar",
                                             "prmstar",      "fmtstar", "lbtrrt"};
        std::sort(expected.begin(), expected.end());
        EXPECT_EQ(plannerNames(), expected);
    }

    TEST(PlannerRegistry, UnknownNameListsTheKnownOnes)
    {
        auto map = std::make_shared<GridMap>(10.0, 10.0, 0.2);
        const World w = makeWorld(Space::SE2, map);
        try
        {
            makePlanner("rrt_sharp_but_wrong", w.si);
            FAIL() << "no exception";
        }
        catch (const std::invalid_argument &e)
        {
            const std::string message = e.what();
            EXPECT_NE(message.find("rrt_sharp_but_wrong"), std::string::npos);
            for (const std::string &name : plannerNames())
                EXPECT_NE(message.find(name), std::string::npos) << name;
        }
    }

    TEST(PlannerRegistry, CustomFactories)
    {
        PlannerRegistry registry;
        EXPECT_THROW(registry.add("", [](const auto &si, const auto &) { return makePlanner("rrtstar", si); }),
                     std::invalid_argument);
        EXPECT_THROW(registry.add("x", PlannerFactory()), std::invalid_argument);
        registry.add("mine", [](const ompl::base::SpaceInformationPtr &si, const PlannerHints &) {
            return makePlanner("rrtstar", si);
        });
        EXPECT_TRUE(registry.contains("mine"));
        EXPECT_FALSE(PlannerRegistry().contains("mine"));  // instances are independent
    }

    TEST(PlannerRegistry, HintsConfigureHybridAStar)
    {
        auto map = std::make_shared<GridMap>(20.0, 20.0, 0.2);
        const World w = makeWorld(Space::SE2, map);
        PlannerHints hints;
        hints.cell_size = 0.4;
        hints.turning_radius = 3.0;
        auto planner = std::dynamic_pointer_cast<HybridAStar>(makePlanner("hybrid_astar", w.si, hints));
        ASSERT_TRUE(planner);
        EXPECT_DOUBLE_EQ(planner->getCellSize(), 0.4);
        EXPECT_DOUBLE_EQ(planner->getTurningRadius(), 3.0);
    }

    TEST(PlannerRegistry, EveryPlannerSolvesASimpleQuery)
    {
        auto map = std::make_shared<GridMap>(20.0, 20.0, 0.2);
        map->block(8.0, 0.0, 10.0, 12.0);
        // The sampling planners run on SE2 only: OMPL 1.5.2's Dubins code aborts on assertions for some state
        // pairs (FMT* meets one here), and LBTRRT's DynamicSSSP asserts on Dubins too.
        for (const Space kind : {Space::SE2, Space::Dubins})
        {
            const World w = makeWorld(kind, map, 1.5);
            PlannerHints hints;
            hints.cell_size = 0.2;
            hints.turning_radius = 1.5;
            for (const std::string &name : plannerNames())
            {
                if (kind != Space::SE2 && name != "hybrid_astar")
                    continue;
                auto pdef = makeProblem(w, 3.0, 3.0, M_PI / 2, 17.0, 3.0, -M_PI / 2, false);
                auto objective = std::make_shared<ompl::base::PathLengthOptimizationObjective>(w.si);
                // Any solution satisfies: the optimising planners return their first one.
                objective->setCostThreshold(ompl::base::Cost(std::numeric_limits<double>::infinity()));
                pdef->setOptimizationObjective(objective);
                auto planner = makePlanner(name, w.si, hints);
                planner->setProblemDefinition(pdef);
                planner->setup();
                const ompl::base::PlannerStatus status = planner->solve(ompl::base::plannerOrTerminationCondition(
                    ompl::base::exactSolnPlannerTerminationCondition(pdef),
                    ompl::base::timedPlannerTerminationCondition(name == "hybrid_astar" ? 5.0 : 2.0)));
                EXPECT_EQ(status, ompl::base::PlannerStatus::EXACT_SOLUTION) << name;
                // OMPL 1.5.2 checks long Dubins edges by their chord; only straight edges and Hybrid-A*'s
                // short pieces are checked densely enough for this test.
                if (pdef->hasExactSolution() && (kind == Space::SE2 || name == "hybrid_astar"))
                {
                    auto path = std::static_pointer_cast<og::PathGeometric>(pdef->getSolutionPath());
                    path->interpolate();
                    EXPECT_TRUE(densifiedPathValid(w, *path, 0.1)) << name;
                }
            }
        }
    }
}  // namespace trav::planners::test
