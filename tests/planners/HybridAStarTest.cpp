#include "PlannerTestFixtures.h"

#include "trav/planners/HybridAStar.h"

#include <ompl/base/PlannerData.h>
#include <ompl/base/goals/GoalState.h>
#include <ompl/base/objectives/PathLengthOptimizationObjective.h>
#include <ompl/util/Console.h>
#include <ompl/util/Exception.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <iostream>
#include <limits>
#include <map>
#include <random>
#include <string>
#include <thread>
#include <vector>

namespace trav::planners::test
{
    namespace
    {
        struct Quiet : ::testing::Environment
        {
            void SetUp() override
            {
                ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
            }
        };
        [[maybe_unused]] ::testing::Environment *const quiet_env = ::testing::AddGlobalTestEnvironment(new Quiet);

        struct Result
        {
            ob::PlannerStatus status;
            og::PathGeometricPtr path;
            double cost = 0.0;
            double seconds = 0.0;
            std::size_t expanded = 0;
        };

        Result run(const World &w, const std::shared_ptr<HybridAStar> &planner, const ob::ProblemDefinitionPtr &pdef,
                   double time_limit)
        {
            planner->setProblemDefinition(pdef);
            planner->setup();
            Result r;
            const auto t0 = std::chrono::steady_clock::now();
            r.status = planner->solve(time_limit);
            r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
            r.expanded = planner->expandedNodeCount();
            if (pdef->hasSolution())
            {
                r.path = std::static_pointer_cast<og::PathGeometric>(pdef->getSolutionPath());
                r.cost = r.path->cost(w.objective).value();
            }
            return r;
        }

        std::shared_ptr<HybridAStar> makePlanner(const World &w, double cell = 0.0)
        {
            auto planner = std::make_shared<HybridAStar>(w.si);
            if (cell > 0.0)
                planner->setCellSize(cell);
            if (w.se2)
                planner->setTurningRadius(w.radius);
            return planner;
        }

        void neutral(HybridAStar &planner)
        {
            planner.setNonStraightPenalty(1.0);
            planner.setReversePenalty(1.0);
            planner.setDirectionChangePenalty(0.0);
            planner.setHeuristicWeight(1.0);
            planner.setAcceptanceFactor(1.0);
        }

        bool samePath(const og::PathGeometric &a, const og::PathGeometric &b)
        {
            if (a.getStateCount() != b.getStateCount())
                return false;
            for (std::size_t i = 0; i < a.getStateCount(); ++i)
            {
                const curves::Pose2D pa = curves::PlanarCurveModel::pose(a.getState(i));
                const curves::Pose2D pb = curves::PlanarCurveModel::pose(b.getState(i));
                if (pa.x != pb.x || pa.y != pb.y || pa.yaw != pb.yaw)
                    return false;
            }
            return true;
        }

        /// 30 m x 30 m, 0.2 m cells, 1 m blocks placed at random (fixed seed) away from start and goal.
        std::shared_ptr<GridMap> clutteredMap(unsigned seed)
        {
            auto map = std::make_shared<GridMap>(30.0, 30.0, 0.2);
            std::mt19937 rng(seed);
            std::uniform_real_distribution<double> pos(0.0, 29.0);
            std::uniform_real_distribution<double> cost(1.0, 4.0);
            for (int i = 0; i < 120; ++i)
            {
                const double x = pos(rng);
                const double y = pos(rng);
                const auto near = [x, y](double cx, double cy) { return std::hypot(x + 0.5 - cx, y + 0.5 - cy) < 3.5; };
                if (near(3.0, 3.0) || near(27.0, 27.0) || near(27.0, 3.0) || near(3.0, 27.0))
                    continue;
                map->block(x, y, x + 1.0, y + 1.0);
            }
            for (int i = 0; i < 60; ++i)
            {
                const double x = pos(rng);
                const double y = pos(rng);
                map->setCost(x, y, x + 3.0, y + 3.0, static_cast<float>(cost(rng)));
            }
            return map;
        }
    }  // namespace

    TEST(HybridAStar, RejectsNonSE2Spaces)
    {
        auto space = std::make_shared<ob::RealVectorStateSpace>(2);
        space->setBounds(0.0, 1.0);
        auto si = std::make_shared<ob::SpaceInformation>(space);
        EXPECT_THROW(HybridAStar planner(si), ompl::Exception);
    }

    TEST(HybridAStar, CorridorKnownOptimum)
    {
        // A 2 m wide corridor along x; the optimum is the straight 24 m at cost 1/m.
        auto map = std::make_shared<GridMap>(30.0, 10.0, 0.2);
        map->block(0.0, 0.0, 30.0, 4.0);
        map->block(0.0, 6.0, 30.0, 10.0);
        for (const Space kind : {Space::SE2, Space::Dubins, Space::ReedsShepp})
        {
            const World w = makeWorld(kind, map, 3.0);
            auto planner = makePlanner(w);
            const Result r = run(w, planner, makeProblem(w, 3.0, 5.0, 0.0, 27.0, 5.0, 0.0), 5.0);
            ASSERT_EQ(r.status, ob::PlannerStatus::EXACT_SOLUTION);
            EXPECT_NEAR(r.cost, 24.0, 1e-3);
            EXPECT_TRUE(densifiedPathValid(w, *r.path, 0.1));
        }
    }

    TEST(HybridAStar, CorridorWithBendStaysInside)
    {
        // An L-shaped corridor: along x at y in [2, 5], then up along x in [22, 25].
        auto map = std::make_shared<GridMap>(30.0, 30.0, 0.2);
        map->occupied.assign(map->occupied.size(), 1);
        auto open = [&](double x0, double y0, double x1, double y1) {
            map->forCells(x0, y0, x1, y1, [&](std::size_t i) { map->occupied[i] = 0; });
        };
        open(1.0, 2.0, 25.0, 5.0);
        open(22.0, 2.0, 25.0, 28.0);
        const World w = makeWorld(Space::SE2, map, 2.0);
        auto planner = makePlanner(w);
        neutral(*planner);
        const Result r = run(w, planner, makeProblem(w, 3.0, 3.5, 0.0, 23.5, 26.0, M_PI / 2), 5.0);
        ASSERT_EQ(r.status, ob::PlannerStatus::EXACT_SOLUTION);
        EXPECT_TRUE(densifiedPathValid(w, *r.path, 0.1));
        // No path is shorter than the polyline around the inner corner (22, 5); the centre line
        // (3, 3.5) -> (23.5, 3.5) -> (23.5, 26) is a feasible-ish upper reference.
        const double bound = std::hypot(22.0 - 3.0, 5.0 - 3.5) + std::hypot(23.5 - 22.0, 26.0 - 5.0);
        EXPECT_GE(r.cost, bound - 1e-6);
        EXPECT_LE(r.cost, 20.5 + 22.5);
    }

    TEST(HybridAStar, TakesTheCheapDetour)
    {
        // Cost 1/m everywhere except a 20/m block across the straight line (x in [14, 26], y in [4, 20]).
        auto map = std::make_shared<GridMap>(40.0, 24.0, 0.2);
        map->setCost(14.0, 4.0, 26.0, 20.0, 20.0F);
        const double straight = 28.0 + 12.0 * 20.0;
        // Around the block's upper corners (the cheaper side): (4, 12) -> (14, 20) -> (26, 20) -> (36, 12).
        const double detour = 2.0 * std::hypot(10.0, 8.0) + 12.0;
        for (const Space kind : {Space::SE2, Space::Dubins})
        {
            const World w = makeWorld(kind, map, 2.0);
            auto planner = makePlanner(w);
            neutral(*planner);
            const Result r = run(w, planner, makeProblem(w, 4.0, 12.0, 0.0, 36.0, 12.0, 0.0), 10.0);
            ASSERT_EQ(r.status, ob::PlannerStatus::EXACT_SOLUTION);
            EXPECT_LT(r.cost, 0.2 * straight);
            EXPECT_GE(r.cost, 0.99 * detour);
            EXPECT_LE(r.cost, 1.04 * detour) << "expanded " << r.expanded;

            // The defaults (weight 1.5, acceptance 1.2, turn penalty 1.05) stay close to it as well.
            auto defaults = makePlanner(w);
            const Result d = run(w, defaults, makeProblem(w, 4.0, 12.0, 0.0, 36.0, 12.0, 0.0), 10.0);
            ASSERT_EQ(d.status, ob::PlannerStatus::EXACT_SOLUTION);
            EXPECT_LT(d.cost, 0.2 * straight);
            EXPECT_LE(d.cost, 1.12 * detour);
        }
    }

    TEST(HybridAStar, NeverReturnsInvalidPaths)
    {
        for (unsigned seed = 1; seed <= 3; ++seed)
        {
            auto map = clutteredMap(seed);
            for (const Space kind : {Space::SE2, Space::Dubins, Space::ReedsShepp})
            {
                const World w = makeWorld(kind, map, 2.5);
                auto planner = makePlanner(w);
                const Result r = run(w, planner, makeProblem(w, 3.0, 3.0, 0.3, 27.0, 27.0, 1.2), 10.0);
                ASSERT_TRUE(r.path) << "seed " << seed;
                EXPECT_EQ(r.status, ob::PlannerStatus::EXACT_SOLUTION) << "seed " << seed;
                EXPECT_TRUE(densifiedPathValid(w, *r.path, 0.1)) << "seed " << seed;
                if (kind != Space::ReedsShepp)
                {
                    EXPECT_FALSE(usesReverse(*r.path));
                }
                const curves::Pose2D end = curves::PlanarCurveModel::pose(r.path->getStates().back());
                EXPECT_NEAR(end.x, 27.0, 1e-9);
                EXPECT_NEAR(end.y, 27.0, 1e-9);
            }
        }
    }

    TEST(HybridAStar, StopsWithinEightExpansionsOfItsTerminationCondition)
    {
        // 60 m x 60 m at 0.2 m (300 x 300 cells); the goal is walled in, so the search cannot finish and only the
        // termination condition ends it. A time limit is that condition on a clock; counting its polls instead
        // makes the property exact and independent of the machine's load (the wall-clock behaviour is measured by
        // `trav bench`, not asserted here).
        auto map = std::make_shared<GridMap>(60.0, 60.0, 0.2);
        map->block(48.0, 48.0, 58.0, 49.0);
        map->block(48.0, 57.0, 58.0, 58.0);
        map->block(48.0, 48.0, 49.0, 58.0);
        map->block(57.0, 48.0, 58.0, 58.0);
        for (const Space kind : {Space::SE2, Space::ReedsShepp})
        {
            const World w = makeWorld(kind, map, 5.0);
            for (const unsigned allowed_polls : {1u, 5u, 200u})
            {
                auto planner = makePlanner(w);
                planner->setProblemDefinition(makeProblem(w, 5.0, 5.0, 0.0, 53.0, 53.0, 0.0));
                planner->setup();
                unsigned polls = 0;
                const ob::PlannerTerminationCondition ptc([&] { return ++polls > allowed_polls; });
                const ob::PlannerStatus status = planner->solve(ptc);
                EXPECT_TRUE(status == ob::PlannerStatus::APPROXIMATE_SOLUTION || status == ob::PlannerStatus::TIMEOUT)
                    << status.asString();
                // The search polls the condition every 8 expansions (and inside the heuristic's lazy search), and
                // returns at the first true.
                EXPECT_LE(planner->expandedNodeCount(), 8u * (allowed_polls + 1)) << "polls allowed " << allowed_polls;
                EXPECT_EQ(polls, allowed_polls + 1);
            }
        }
    }

    TEST(HybridAStar, ApproximateWhenUnreachable)
    {
        auto map = std::make_shared<GridMap>(12.0, 12.0, 0.25);
        map->block(7.0, 7.0, 11.0, 7.5);
        map->block(7.0, 10.5, 11.0, 11.0);
        map->block(7.0, 7.0, 7.5, 11.0);
        map->block(10.5, 7.0, 11.0, 11.0);
        const World w = makeWorld(Space::SE2, map, 1.5);
        auto planner = makePlanner(w);
        planner->setHeadingBins(36);
        auto pdef = makeProblem(w, 2.0, 2.0, 0.0, 9.0, 9.0, 0.0);
        const Result r = run(w, planner, pdef, 20.0);
        ASSERT_EQ(r.status, ob::PlannerStatus::APPROXIMATE_SOLUTION);
        ASSERT_TRUE(r.path);
        EXPECT_TRUE(pdef->hasApproximateSolution());
        EXPECT_GT(r.path->getStateCount(), 1U);
        EXPECT_TRUE(densifiedPathValid(w, *r.path, 0.1));
        const curves::Pose2D end = curves::PlanarCurveModel::pose(r.path->getStates().back());
        EXPECT_LT(std::hypot(end.x - 9.0, end.y - 9.0), 4.0);
        EXPECT_LT(r.seconds, 10.0);
    }

    TEST(HybridAStar, AnApproximateSolutionEndsAtTheExpandedNodeClosestToTheGoal)
    {
        // A boxed-in goal (SE2) and a forward-only car that would have to reverse (Dubins): the approximate
        // path must end where the space's distance() to the goal is smallest among the expanded nodes (those
        // with children in the planner data are a subset of them), and report that distance.
        auto boxed = std::make_shared<GridMap>(12.0, 12.0, 0.25);
        boxed->block(7.0, 7.0, 11.0, 7.5);
        boxed->block(7.0, 10.5, 11.0, 11.0);
        boxed->block(7.0, 7.0, 7.5, 11.0);
        boxed->block(10.5, 7.0, 11.0, 11.0);
        auto corridor = std::make_shared<GridMap>(30.0, 20.0, 0.2);
        corridor->block(12.0, 7.0, 24.0, 9.0);
        corridor->block(12.0, 11.0, 24.0, 13.0);
        corridor->block(22.0, 7.0, 24.0, 13.0);
        struct Case
        {
            Space space;
            std::shared_ptr<GridMap> map;
            double radius;
            double start[3];
            double goal[3];
        };
        const Case cases[] = {{Space::SE2, boxed, 1.5, {2.0, 2.0, 0.0}, {9.0, 9.0, 0.0}},
                              {Space::Dubins, corridor, 3.0, {20.0, 10.0, 0.0}, {4.0, 4.0, M_PI}}};
        for (const Case &c : cases)
        {
            const World w = makeWorld(c.space, c.map, c.radius);
            auto planner = makePlanner(w);
            planner->setHeadingBins(36);
            auto pdef = makeProblem(w, c.start[0], c.start[1], c.start[2], c.goal[0], c.goal[1], c.goal[2]);
            const Result r = run(w, planner, pdef, 5.0);
            ASSERT_EQ(r.status, ob::PlannerStatus::APPROXIMATE_SOLUTION);
            ASSERT_TRUE(r.path);
            const ob::State *goal = pdef->getGoal()->as<ob::GoalState>()->getState();
            const double reported = pdef->getSolutionDifference();
            EXPECT_NEAR(reported, w.si->distance(r.path->getStates().back(), goal), 1e-9);
            ob::PlannerData data(w.si);
            planner->getPlannerData(data);
            double closest_parent = std::numeric_limits<double>::infinity();
            std::vector<unsigned int> children;
            for (unsigned int v = 0; v < data.numVertices(); ++v)
                if (data.getEdges(v, children) > 0)
                    closest_parent = std::min(closest_parent, w.si->distance(data.getVertex(v).getState(), goal));
            EXPECT_LE(reported, closest_parent + 1e-9);
        }
    }

    TEST(HybridAStar, ClearThenSolveRepeatsTheResult)
    {
        auto map = clutteredMap(7);
        const World w = makeWorld(Space::ReedsShepp, map, 2.5);
        auto planner = makePlanner(w);
        auto pdef = makeProblem(w, 3.0, 3.0, 0.0, 27.0, 27.0, M_PI);
        const Result first = run(w, planner, pdef, 10.0);
        ASSERT_EQ(first.status, ob::PlannerStatus::EXACT_SOLUTION);
        ob::PlannerData data(w.si);
        planner->getPlannerData(data);
        EXPECT_GE(data.numVertices(), first.expanded);
        EXPECT_GE(data.numStartVertices(), 1U);
        EXPECT_EQ(data.numGoalVertices(), 1U);

        planner->clear();
        pdef->clearSolutionPaths();
        const Result second = run(w, planner, pdef, 10.0);
        ASSERT_EQ(second.status, ob::PlannerStatus::EXACT_SOLUTION);
        EXPECT_TRUE(samePath(*first.path, *second.path));
        EXPECT_EQ(first.expanded, second.expanded);

        // Solving again without clear() repeats it too.
        pdef->clearSolutionPaths();
        const Result third = run(w, planner, pdef, 10.0);
        EXPECT_TRUE(samePath(*first.path, *third.path));
    }

    TEST(HybridAStar, TwoPlannersOnTwoThreadsAreIndependent)
    {
        auto map = clutteredMap(11);
        const World w = makeWorld(Space::Dubins, map, 2.5);
        auto query_a = [&] { return makeProblem(w, 3.0, 3.0, 0.0, 27.0, 27.0, 0.0); };
        auto query_b = [&] { return makeProblem(w, 27.0, 3.0, M_PI / 2, 3.0, 27.0, M_PI); };
        const Result ref_a = run(w, makePlanner(w), query_a(), 10.0);
        const Result ref_b = run(w, makePlanner(w), query_b(), 10.0);
        ASSERT_TRUE(ref_a.path && ref_b.path);

        Result par_a;
        Result par_b;
        auto pa = makePlanner(w);
        auto pb = makePlanner(w);
        auto pdef_a = query_a();
        auto pdef_b = query_b();
        std::thread ta([&] { par_a = run(w, pa, pdef_a, 10.0); });
        std::thread tb([&] { par_b = run(w, pb, pdef_b, 10.0); });
        ta.join();
        tb.join();
        ASSERT_TRUE(par_a.path && par_b.path);
        EXPECT_TRUE(samePath(*ref_a.path, *par_a.path));
        EXPECT_TRUE(samePath(*ref_b.path, *par_b.path));
    }

    TEST(HybridAStar, DubinsAndReedsSheppSolveATurnAround)
    {
        auto map = std::make_shared<GridMap>(30.0, 30.0, 0.2);
        map->block(10.0, 12.0, 20.0, 18.0);
        for (const Space kind : {Space::Dubins, Space::ReedsShepp})
        {
            const World w = makeWorld(kind, map, 3.0);
            auto planner = makePlanner(w);
            const Result r = run(w, planner, makeProblem(w, 5.0, 8.0, 0.0, 5.0, 22.0, M_PI), 10.0);
            ASSERT_EQ(r.status, ob::PlannerStatus::EXACT_SOLUTION);
            EXPECT_TRUE(densifiedPathValid(w, *r.path, 0.1));
            EXPECT_TRUE(r.path->check());
            if (kind == Space::Dubins)
            {
                EXPECT_FALSE(usesReverse(*r.path));
            }
        }
    }

    TEST(HybridAStar, ReedsSheppReversesOutOfADeadEnd)
    {
        // A 2 m wide pocket along x, closed at x = 22; the start faces its end; R = 3 m cannot turn inside.
        auto map = std::make_shared<GridMap>(30.0, 20.0, 0.2);
        map->block(12.0, 7.0, 24.0, 9.0);
        map->block(12.0, 11.0, 24.0, 13.0);
        map->block(22.0, 7.0, 24.0, 13.0);
        const World rs = makeWorld(Space::ReedsShepp, map, 3.0);
        auto planner = makePlanner(rs);
        const Result r = run(rs, planner, makeProblem(rs, 20.0, 10.0, 0.0, 4.0, 4.0, M_PI), 10.0);
        ASSERT_EQ(r.status, ob::PlannerStatus::EXACT_SOLUTION);
        EXPECT_TRUE(usesReverse(*r.path));
        EXPECT_TRUE(densifiedPathValid(rs, *r.path, 0.1));

        const World dubins = makeWorld(Space::Dubins, map, 3.0);
        auto forward_only = makePlanner(dubins);
        const Result d = run(dubins, forward_only, makeProblem(dubins, 20.0, 10.0, 0.0, 4.0, 4.0, M_PI), 10.0);
        EXPECT_EQ(d.status, ob::PlannerStatus::APPROXIMATE_SOLUTION);
    }

    TEST(HybridAStar, WorksWithoutObjectiveAndWithoutGridSource)
    {
        auto map = clutteredMap(3);
        const World w = makeWorld(Space::SE2, map, 2.5);
        // No objective: path length (SE2 distance), no PlanarCostGridSource.
        auto planner = makePlanner(w);
        auto pdef = makeProblem(w, 3.0, 3.0, 0.0, 27.0, 27.0, 0.0, false);
        planner->setProblemDefinition(pdef);
        ASSERT_EQ(planner->solve(10.0), ob::PlannerStatus::EXACT_SOLUTION);
        EXPECT_TRUE(pdef->hasOptimizationObjective());
        auto path = std::static_pointer_cast<og::PathGeometric>(pdef->getSolutionPath());
        EXPECT_TRUE(densifiedPathValid(w, *path, 0.1));
        EXPECT_GT(planner->effectiveCellSize(), 0.0);
        EXPECT_NEAR(planner->effectiveCellSize(), 30.0 / 300.0, 1e-12);
    }

    TEST(HybridAStar, GoalRegionWithoutSampling)
    {
        // A goal that only answers isSatisfied: reached by expansion, no analytic connection.
        struct DiscGoal : ob::Goal
        {
            explicit DiscGoal(const ob::SpaceInformationPtr &si) : ob::Goal(si)
            {
            }
            bool isSatisfied(const ob::State *st) const override
            {
                const auto *s = st->as<ob::SE2StateSpace::StateType>();
                return std::hypot(s->getX() - 20.0, s->getY() - 20.0) < 1.0;
            }
        };
        auto map = std::make_shared<GridMap>(30.0, 30.0, 0.2);
        const World w = makeWorld(Space::Dubins, map, 2.0);
        auto pdef = makeProblem(w, 5.0, 5.0, 0.0, 20.0, 20.0, 0.0);
        pdef->setGoal(std::make_shared<DiscGoal>(w.si));
        auto planner = makePlanner(w, 0.5);  // no goal state, no heuristic: keep the lattice small
        planner->setHeadingBins(36);
        planner->setProblemDefinition(pdef);
        ASSERT_EQ(planner->solve(10.0), ob::PlannerStatus::EXACT_SOLUTION);
        auto path = std::static_pointer_cast<og::PathGeometric>(pdef->getSolutionPath());
        const curves::Pose2D end = curves::PlanarCurveModel::pose(path->getStates().back());
        EXPECT_LT(std::hypot(end.x - 20.0, end.y - 20.0), 1.0);
    }

    TEST(HybridAStar, SolvesRandomQueriesOn300x300Map)
    {
        // 60 m x 60 m at 0.2 m (300 x 300 cells), smooth costs 1..3 /m, 40 square obstacles; 40 m queries,
        // Dubins R = 5 m, 72 headings, default parameters, 1 s each. The median time is printed, not asserted
        // (a busy machine would fail it): `trav bench` measures it (docs/BENCHMARKS.md).
        auto map = std::make_shared<GridMap>(60.0, 60.0, 0.2);
        std::mt19937 rng(5);
        std::uniform_real_distribution<double> pos(0.0, 60.0);
        std::uniform_real_distribution<double> amplitude(-1.0, 1.0);
        std::uniform_real_distribution<double> scale(3.0, 10.0);
        std::vector<double> field(map->cost.size(), 0.0);
        for (int b = 0; b < 60; ++b)
        {
            const double cx = pos(rng), cy = pos(rng), s = scale(rng), a = amplitude(rng);
            for (int iy = 0; iy < map->size_y; ++iy)
                for (int ix = 0; ix < map->size_x; ++ix)
                {
                    const double dx = (ix + 0.5) * 0.2 - cx, dy = (iy + 0.5) * 0.2 - cy;
                    field[static_cast<std::size_t>(iy * map->size_x + ix)] +=
                        a * std::exp(-(dx * dx + dy * dy) / (2 * s * s));
                }
        }
        const auto [lo, hi] = std::minmax_element(field.begin(), field.end());
        for (std::size_t i = 0; i < field.size(); ++i)
            map->cost[i] = static_cast<float>(1.0 + 2.0 * (field[i] - *lo) / (*hi - *lo));
        for (int b = 0; b < 40; ++b)
        {
            const double cx = pos(rng), cy = pos(rng), r = 0.3 + 1.2 * (rng() % 100) / 100.0;
            map->block(cx - r, cy - r, cx + r, cy + r);
        }
        const World w = makeWorld(Space::Dubins, map, 5.0);
        auto planner = makePlanner(w);
        std::uniform_real_distribution<double> coord(2.0, 58.0);
        std::uniform_real_distribution<double> yaw(-3.1, 3.1);
        std::vector<double> times;
        int solved = 0;
        std::mt19937 queries(4);
        while (times.size() < 15)
        {
            const double x0 = coord(queries), y0 = coord(queries);
            double x1 = 0.0, y1 = 0.0;
            do
            {
                x1 = coord(queries);
                y1 = coord(queries);
            } while (std::abs(std::hypot(x1 - x0, y1 - y0) - 40.0) > 1.0);
            const double a0 = yaw(queries), a1 = yaw(queries);
            auto pdef = makeProblem(w, x0, y0, a0, x1, y1, a1);
            if (!w.si->isValid(pdef->getStartState(0)) ||
                !w.si->isValid(pdef->getGoal()->as<ob::GoalState>()->getState()))
                continue;
            planner->clear();
            const Result r = run(w, planner, pdef, 1.0);
            times.push_back(r.seconds);
            solved += r.status == ob::PlannerStatus::EXACT_SOLUTION ? 1 : 0;
        }
        std::sort(times.begin(), times.end());
        const double median_ms = 1e3 * times[times.size() / 2];
        RecordProperty("median_ms", std::to_string(median_ms));
        std::cout << "[ perf     ] median " << median_ms << " ms over " << times.size() << " queries, " << solved
                  << " solved" << std::endl;
        EXPECT_GE(solved, 10);  // its time is a benchmark's (docs/BENCHMARKS.md, trav bench), not a test's
    }

    TEST(HybridAStar, EveryParameterIsSettableByName)
    {
        auto map = std::make_shared<GridMap>(20.0, 20.0, 0.2);
        const World w = makeWorld(Space::SE2, map, 2.0);
        HybridAStar planner(w.si);
        const std::map<std::string, std::string> values = {
            {"cell_size", "0.25"},           {"heading_bins", "36"},         {"turning_radius", "3.5"},
            {"curvature_count", "2"},        {"step_length", "0.5"},         {"non_straight_penalty", "1.2"},
            {"reverse_penalty", "3"},        {"direction_change_penalty", "2"}, {"heuristic_weight", "1.5"},
            {"use_obstacle_heuristic", "0"}, {"analytic_expansion_ratio", "2"}, {"acceptance_factor", "1.1"},
            {"obstacle_heuristic_downsample", "3"}, {"use_primitive_tables", "0"},
            {"use_curve_length_table", "0"}};
        std::vector<std::string> names;
        planner.params().getParamNames(names);
        EXPECT_EQ(names.size(), values.size());
        for (const std::string &name : names)
        {
            const auto it = values.find(name);
            ASSERT_NE(it, values.end()) << "undocumented parameter " << name;
            EXPECT_TRUE(planner.params().setParam(name, it->second)) << name;
            std::string got;
            ASSERT_TRUE(planner.params().getParam(name, got));
            EXPECT_DOUBLE_EQ(std::stod(got), std::stod(it->second)) << name;
        }
        // Invalid values are rejected and the old value kept.
        for (const auto &[name, bad] : std::map<std::string, std::string>{{"heuristic_weight", "0.5"},
                                                                           {"non_straight_penalty", "0.9"},
                                                                           {"reverse_penalty", "0"},
                                                                           {"direction_change_penalty", "-1"},
                                                                           {"heading_bins", "2"},
                                                                           {"turning_radius", "0"},
                                                                           {"cell_size", "-1"},
                                                                           {"curvature_count", "0"},
                                                                           {"acceptance_factor", "0.99"},
                                                                           {"obstacle_heuristic_downsample", "0"},
                                                                           {"analytic_expansion_ratio", "0"}})
        {
            planner.params().setParam(name, bad);
            std::string got;
            planner.params().getParam(name, got);
            EXPECT_DOUBLE_EQ(std::stod(got), std::stod(values.at(name))) << name;
        }
        // The configured planner still solves.
        auto pdef = makeProblem(w, 3.0, 3.0, 0.0, 17.0, 15.0, 1.0);
        planner.setProblemDefinition(pdef);
        EXPECT_EQ(planner.solve(10.0), ob::PlannerStatus::EXACT_SOLUTION);
        EXPECT_DOUBLE_EQ(planner.effectiveCellSize(), 0.25);
        EXPECT_DOUBLE_EQ(planner.effectiveTurningRadius(), 3.5);
        EXPECT_DOUBLE_EQ(planner.effectiveStepLength(), 0.5);
    }

    TEST(HybridAStar, SpaceRadiusWinsOverTheParameter)
    {
        auto map = std::make_shared<GridMap>(20.0, 20.0, 0.2);
        const World w = makeWorld(Space::ReedsShepp, map, 4.0);
        HybridAStar planner(w.si);
        planner.setTurningRadius(1.0);  // warns
        planner.setProblemDefinition(makeProblem(w, 3.0, 3.0, 0.0, 15.0, 15.0, 1.0));
        planner.setup();
        EXPECT_NEAR(planner.effectiveTurningRadius(), 4.0, 1e-9);
        EXPECT_DOUBLE_EQ(planner.effectiveCellSize(), 0.2);  // the objective's grid resolution
    }
}  // namespace trav::planners::test
