// Hybrid-A*'s precomputed primitives against the plugin's objective and motion validator: the fast paths
// (curves::PlanarCostFieldSource, curves::PlanarMotionSampling) must reproduce motionCost() and
// checkMotion(), and planning with them must give the same costs as planning without.
#include "PluginTestMaps.h"

#include "MotionPrimitives.h"
#include "PrimitiveTables.h"

#include "trav/planners/HybridAStar.h"
#include "trav/plugin/TraversabilitySetup.h"

#include <ompl/base/ScopedState.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/util/Console.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <cmath>
#include <iostream>
#include <random>
#include <thread>

namespace trav::plugin
{
    namespace ob = ompl::base;
    namespace og = ompl::geometric;
    namespace pd = trav::planners::detail;

    namespace
    {
        constexpr int kCells = 150;       // 30 m x 30 m at 0.2 m
        constexpr double kRadius = 5.0;   // [m]
        constexpr unsigned kBins = 72;

        /// Random traversability with a sprinkling of obstacle cells (p = 0 < lethal probability).
        std::shared_ptr<TraversabilityMap> clutteredMap(unsigned seed, int obstacles = 400)
        {
            auto map = test::randomMap(0.2, kCells, seed);
            std::mt19937 rng(seed + 100);
            std::uniform_int_distribution<int> cell(0, kCells - 1);
            for (int i = 0; i < obstacles; ++i)
            {
                const int x = cell(rng), y = cell(rng);
                // Keep the planning tests' starts and goals clear.
                const auto near = [&](double px, double py) { return std::hypot(x * 0.2 - px, y * 0.2 - py) < 3.0; };
                if (near(4.0, 4.0) || near(14.0, 10.0) || near(26.0, 4.0) || near(4.0, 26.0))
                    continue;
                map->setObserved({x, y}, 0.0F, true);
            }
            return map;
        }

        SpaceType spaces[] = {SpaceType::SE2, SpaceType::Dubins, SpaceType::ReedsShepp};

        struct Fixture
        {
            CostLayer layer;
            TraversabilityPlanning planning;
            ob::SpaceInformationPtr si;
            pd::MotionPrimitiveSet prims;
            pd::PrimitiveTables tables;
            curves::PlanarCostField field;
            double root_yaw = 0.0;

            Fixture(SpaceType space, unsigned seed, double root) : layer(clutteredMap(seed)), root_yaw(root)
            {
                PlanningOptions options;
                options.space = space;
                options.turning_radius = kRadius;
                options.footprint = {2.0, 1.0, 0.5};
                planning = makeTraversabilityPlanning(layer, options);
                si = planning.setup->getSpaceInformation();
                const double step = std::sqrt(2.0) * 0.2 * (1.0 + 1e-4);
                prims.build(step, kRadius, 2, kBins, space == SpaceType::ReedsShepp);
                field = *planning.objective->planarCostField();
                pd::PrimitiveTables::Config config;
                const curves::PlanarCurveModel model(si->getStateSpace());
                config.kind = model.kind();
                config.space_radius = model.turningRadius();
                config.cost_step = field.integration_step;
                config.check_step = planning.motion_validator->checkStep();
                config.check_yaw_step = planning.motion_validator->checkYawStep();
                tables.build(prims, root_yaw, config);
            }

            void set(ob::State *s, double x, double y, double yaw) const
            {
                double a = std::remainder(yaw, 2.0 * M_PI);
                if (a >= M_PI)
                    a -= 2.0 * M_PI;
                s->as<ob::SE2StateSpace::StateType>()->setXY(x, y);
                s->as<ob::SE2StateSpace::StateType>()->setYaw(a);
            }
        };

        struct Quiet : ::testing::Environment
        {
            void SetUp() override
            {
                ompl::msg::setLogLevel(std::getenv("TRAV_TEST_VERBOSE") != nullptr ? ompl::msg::LOG_INFO : ompl::msg::LOG_WARN);
            }
        };
        [[maybe_unused]] ::testing::Environment *const quiet_env = ::testing::AddGlobalTestEnvironment(new Quiet);
    }  // namespace

    TEST(PrimitiveFastPath, HeadingBinsLandExactly)
    {
        for (const SpaceType space : spaces)
        {
            Fixture f(space, 1, 0.37);
            std::vector<pd::PrimitiveDelta> deltas;
            f.prims.tabulate(f.root_yaw, deltas);
            const double bin = 2.0 * M_PI / kBins;
            for (unsigned k = 0; k < kBins; ++k)
                for (std::size_t p = 0; p < f.prims.size(); ++p)
                {
                    if (!f.tables.hasCheck(p))
                        continue;
                    std::size_t count = 0;
                    const pd::PoseOffset *poses = f.tables.checkPoses(static_cast<int>(k), p, count);
                    ASSERT_GT(count, 0U);
                    const pd::PoseOffset &end = poses[count - 1];
                    const pd::PrimitiveDelta &d = deltas[k * f.prims.size() + p];
                    // The tabulated motion ends on the primitive's end and turns by whole bins.
                    EXPECT_NEAR(end.dx, d.dx, 1e-12);
                    EXPECT_NEAR(end.dy, d.dy, 1e-12);
                    EXPECT_DOUBLE_EQ(end.dyaw, f.prims.primitives()[p].bins * bin);
                }
        }
    }

    TEST(PrimitiveFastPath, PrimitiveCostEqualsObjectiveMotionCost)
    {
        // The objective samples the real curve by OMPL's interpolation, the tables by closed-form arcs:
        // the sample positions agree to round-off (SE2, Reeds-Shepp: costs to ~1e-12 relative), except
        // that OMPL's Dubins solution of an arc carries its 1e-6 tolerances (DUBINS_EPS), which moves the
        // samples by up to ~1e-7 of the length. Tolerance: 1e-6 relative.
        std::mt19937 rng(7);
        std::uniform_real_distribution<double> pos(3.0, 27.0);
        for (const SpaceType space : spaces)
        {
            Fixture f(space, 2, -1.1);
            ob::State *a = f.si->allocState();
            ob::State *b = f.si->allocState();
            std::vector<pd::PrimitiveDelta> deltas;
            f.prims.tabulate(f.root_yaw, deltas);
            std::size_t compared = 0;
            double worst = 0.0;
            for (unsigned k = 0; k < kBins; ++k)
                for (std::size_t p = 0; p < f.prims.size(); ++p)
                {
                    if (!f.tables.hasCost(p))
                        continue;
                    for (int trial = 0; trial < 4; ++trial)
                    {
                        const double x = pos(rng), y = pos(rng);
                        const double yaw = f.root_yaw + k * f.prims.binSize();
                        const pd::PrimitiveDelta &d = deltas[k * f.prims.size() + p];
                        f.set(a, x, y, yaw);
                        f.set(b, x + d.dx, y + d.dy, yaw + f.prims.primitives()[p].bins * f.prims.binSize());
                        const double expected = f.planning.objective->motionCost(a, b).value();
                        const double got = f.tables.cost(f.field, x, y, static_cast<int>(k), p);
                        worst = std::max(worst, std::abs(got - expected) / expected);
                        EXPECT_NEAR(got, expected, 1e-6 * expected)
                            << toString(space) << " k " << k << " p " << p << " at " << x << ", " << y;
                        ++compared;
                    }
                }
            // Every primitive of the default set (one tight arc per side) has tables; gentle arcs only in SE2.
            EXPECT_GE(compared, 4U * kBins * (space == SpaceType::ReedsShepp ? 6U : 3U)) << toString(space);
            RecordProperty("worst_relative_error_" + toString(space), std::to_string(worst));
            std::cout << "[ info     ] " << toString(space) << ": " << compared
                      << " primitive costs, worst relative difference " << worst << std::endl;
            f.si->freeState(a);
            f.si->freeState(b);
        }
    }

    TEST(PrimitiveFastPath, PrimitiveChecksEqualCheckMotion)
    {
        std::mt19937 rng(11);
        std::uniform_real_distribution<double> pos(1.0, 29.0);
        for (const SpaceType space : spaces)
        {
            Fixture f(space, 3, 2.9);
            ob::State *a = f.si->allocState();
            ob::State *b = f.si->allocState();
            ob::State *probe = f.si->allocState();
            std::vector<pd::PrimitiveDelta> deltas;
            f.prims.tabulate(f.root_yaw, deltas);
            std::size_t invalid = 0, compared = 0;
            for (int trial = 0; trial < 20000; ++trial)
            {
                const unsigned k = rng() % kBins;
                const std::size_t p = rng() % f.prims.size();
                if (!f.tables.hasCheck(p))
                    continue;
                const double x = pos(rng), y = pos(rng);
                const double yaw = f.root_yaw + k * f.prims.binSize();
                const pd::PrimitiveDelta &d = deltas[k * f.prims.size() + p];
                f.set(a, x, y, yaw);
                f.set(b, x + d.dx, y + d.dy, yaw + f.prims.primitives()[p].bins * f.prims.binSize());
                if (!f.si->isValid(a))
                    continue;
                std::size_t count = 0;
                const pd::PoseOffset *poses = f.tables.checkPoses(static_cast<int>(k), p, count);
                bool fast = true;
                for (std::size_t i = 0; fast && i < count; ++i)
                {
                    f.set(probe, x + poses[i].dx, y + poses[i].dy, yaw + poses[i].dyaw);
                    fast = f.si->isValid(probe);
                }
                const bool exact = f.si->checkMotion(a, b);
                EXPECT_EQ(fast, exact) << toString(space) << " k " << k << " p " << p << " at " << x << ", " << y;
                invalid += exact ? 0 : 1;
                ++compared;
            }
            EXPECT_GT(invalid, 50U) << "the map should block some motions";
            EXPECT_GT(compared, 2500U);
            f.si->freeState(a);
            f.si->freeState(b);
            f.si->freeState(probe);
        }
    }

    TEST(PrimitiveFastPath, CurveLengthUpperBoundIsAFeasibleLength)
    {
        std::mt19937 rng(5);
        std::uniform_real_distribution<double> pos(0.0, 30.0);
        std::uniform_real_distribution<double> yaw(-M_PI, M_PI);
        for (const SpaceType space : {SpaceType::Dubins, SpaceType::ReedsShepp})
        {
            Fixture f(space, 1, 0.0);
            const curves::PlanarCurveModel model(f.si->getStateSpace());
            ob::State *a = f.si->allocState();
            ob::State *b = f.si->allocState();
            for (int i = 0; i < 5000; ++i)
            {
                const curves::Pose2D pa{pos(rng), pos(rng), yaw(rng)};
                const curves::Pose2D pb{pos(rng), pos(rng), yaw(rng)};
                f.set(a, pa.x, pa.y, pa.yaw);
                f.set(b, pb.x, pb.y, pb.yaw);
                const double exact = model.length(a, b);
                const pd::TrigPose ta{pa.x, pa.y, pa.yaw, std::cos(pa.yaw), std::sin(pa.yaw)};
                const pd::TrigPose tb{pb.x, pb.y, pb.yaw, std::cos(pb.yaw), std::sin(pb.yaw)};
                const double bound = pd::curveLengthUpperBound(ta, tb, kRadius, space == SpaceType::ReedsShepp);
                EXPECT_GE(bound, exact - 1e-9 * std::max(1.0, exact)) << toString(space) << " sample " << i;
                // Not a useless bound: CSC is at most a few turns longer than the optimum.
                EXPECT_LE(bound, exact + 4.0 * M_PI * kRadius);
            }
            f.si->freeState(a);
            f.si->freeState(b);
        }
    }

    TEST(PrimitiveFastPath, PlanningWithAndWithoutTablesCostsTheSame)
    {
        // Admissible settings (weight 1, acceptance 1, neutral penalties): both searches are optimal on the
        // same lattice, so they find the same cost (up to the round-off between the two cost routes); every
        // path's motions pass checkMotion().
        for (const SpaceType space : spaces)
        {
            CostLayer layer(clutteredMap(4, 40));
            PlanningOptions options;
            options.space = space;
            options.turning_radius = 3.0;
            options.footprint = {2.0, 1.0, 0.5};
            for (const bool admissible : {true, false})
            {
                double costs[2] = {0.0, 0.0};
                std::size_t expanded[2] = {0, 0};
                for (const bool tables : {false, true})
                {
                    auto planning = makeTraversabilityPlanning(layer, options);
                    og::SimpleSetup &ss = *planning.setup;
                    auto planner = std::make_shared<planners::HybridAStar>(ss.getSpaceInformation());
                    planner->setUsePrimitiveTables(tables);
                    planner->setTurningRadius(options.turning_radius);
                    if (admissible)
                    {
                        planner->setNonStraightPenalty(1.0);
                        planner->setReversePenalty(1.0);
                        planner->setHeuristicWeight(1.0);
                        planner->setAcceptanceFactor(1.0);
                    }
                    ss.setPlanner(planner);
                    ss.setStartAndGoalStates(test::se2State(ss.getStateSpace(), 4, 4, 0.3),
                                             test::se2State(ss.getStateSpace(), 14, 10, 1.9), 1e-3);
                    ASSERT_EQ(ss.solve(60.0), ob::PlannerStatus::EXACT_SOLUTION) << toString(space);
                    const og::PathGeometric &path = ss.getSolutionPath();
                    for (std::size_t i = 0; i + 1 < path.getStateCount(); ++i)
                        ASSERT_TRUE(ss.getSpaceInformation()->checkMotion(path.getState(i), path.getState(i + 1)));
                    costs[tables ? 1 : 0] = path.cost(planning.objective).value();
                    expanded[tables ? 1 : 0] = planner->expandedNodeCount();
                }
                // Admissible: both optimal on the same lattice. Defaults (weighted): the two cost routes differ
                // by round-off, which may break ties differently, so only a loose agreement is required.
                EXPECT_NEAR(costs[1], costs[0], (admissible ? 1e-6 : 0.1) * costs[0])
                    << toString(space) << (admissible ? " admissible" : " defaults") << ", expanded " << expanded[0]
                    << " / " << expanded[1];
            }
        }
    }

    TEST(PrimitiveFastPath, TwoPlannersOnTwoThreadsMatchSequentialRuns)
    {
        // The tables live in each planner: planners on two threads give the sequential results.
        CostLayer layer(clutteredMap(6, 40));
        PlanningOptions options;
        options.space = SpaceType::ReedsShepp;
        options.turning_radius = 3.0;
        options.footprint = {2.0, 1.0, 0.5};
        struct Run
        {
            TraversabilityPlanning planning;
            std::shared_ptr<planners::HybridAStar> planner;
            double cost = -1.0;
            std::size_t expanded = 0;
        };
        const auto prepare = [&](double gx, double gy) {
            Run r;
            r.planning = makeTraversabilityPlanning(layer, options);
            og::SimpleSetup &ss = *r.planning.setup;
            r.planner = std::make_shared<planners::HybridAStar>(ss.getSpaceInformation());
            ss.setPlanner(r.planner);
            ss.setStartAndGoalStates(test::se2State(ss.getStateSpace(), 4, 4, 0.0),
                                     test::se2State(ss.getStateSpace(), gx, gy, 1.0), 1e-3);
            return r;
        };
        const auto solve = [](Run &r) {
            if (r.planning.setup->solve(30.0) == ob::PlannerStatus::EXACT_SOLUTION)
                r.cost = r.planning.setup->getSolutionPath().cost(r.planning.objective).value();
            r.expanded = r.planner->expandedNodeCount();
        };
        Run seq_a = prepare(26, 4), seq_b = prepare(4, 26);
        solve(seq_a);
        solve(seq_b);
        ASSERT_GT(seq_a.cost, 0.0);
        ASSERT_GT(seq_b.cost, 0.0);
        Run par_a = prepare(26, 4), par_b = prepare(4, 26);
        std::thread ta([&] { solve(par_a); });
        std::thread tb([&] { solve(par_b); });
        ta.join();
        tb.join();
        EXPECT_EQ(par_a.cost, seq_a.cost);
        EXPECT_EQ(par_b.cost, seq_b.cost);
        EXPECT_EQ(par_a.expanded, seq_a.expanded);
        EXPECT_EQ(par_b.expanded, seq_b.expanded);
    }
}  // namespace trav::plugin
