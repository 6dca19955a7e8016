// Unit tests of the objective: the cost model, along real curves, and the admissibility of its bounds.
#include "PluginTestMaps.h"

#include "trav/plugin/TraversabilitySetup.h"

#include <ompl/base/goals/GoalState.h>

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace trav::plugin
{
    namespace ob = ompl::base;
    using test::se2State;

    namespace
    {
        struct Fixture
        {
            CostLayer layer;
            TraversabilityPlanning planning;

            Fixture(std::shared_ptr<TraversabilityMap> map, SpaceType space, PlanningOptions options = {})
            {
                layer.publish(std::move(map));
                options.space = space;
                options.turning_radius = 3.0;
                options.unknown_policy = UnknownPolicy::AllowAtCost;
                planning = makeTraversabilityPlanning(layer, options);
                planning.setup->getSpaceInformation()->setup();
            }
            const ob::StateSpacePtr &space() const
            {
                return planning.setup->getStateSpace();
            }
        };

        double randomIn(std::mt19937 &rng, double lo, double hi)
        {
            return std::uniform_real_distribution<double>(lo, hi)(rng);
        }
    }  // namespace

    class ObjectiveOnEverySpace : public ::testing::TestWithParam<SpaceType>
    {
    };

    TEST_P(ObjectiveOnEverySpace, UniformMapCostIsCurveLengthTimesStateCost)
    {
        // p = 0.5 with the default linear cost 1 + 4 (1 - p) = 3 per metre.
        Fixture f(test::uniformMap(0.2, 200, 0.5F), GetParam());
        const double cost_per_metre = 3.0;
        std::mt19937 rng(11);
        for (int trial = 0; trial < 100; ++trial)
        {
            const auto a = se2State(f.space(), randomIn(rng, 5, 35), randomIn(rng, 5, 35), randomIn(rng, -M_PI, M_PI));
            const auto b = se2State(f.space(), randomIn(rng, 5, 35), randomIn(rng, 5, 35), randomIn(rng, -M_PI, M_PI));
            // The expected length comes from OMPL itself: Dubins / Reeds-Shepp distance() is the curve's
            // length; for SE2 the chord.
            const double length = GetParam() == SpaceType::SE2
                                      ? std::hypot(b->getX() - a->getX(), b->getY() - a->getY())
                                      : f.space()->distance(a.get(), b.get());
            const double cost = f.planning.objective->motionCost(a.get(), b.get()).value();
            ASSERT_NEAR(cost, cost_per_metre * length, 1e-6 * (1.0 + cost)) << "trial " << trial;
            if (GetParam() != SpaceType::SE2)
            {
                const double chord = std::hypot(b->getX() - a->getX(), b->getY() - a->getY());
                ASSERT_GE(cost, cost_per_metre * chord - 1e-9);  // a curve, not the chord
            }
        }
    }

    TEST_P(ObjectiveOnEverySpace, MotionCostIsAdditiveAlongASplitMotion)
    {
        Fixture f(test::randomMap(0.2, 200, 5), GetParam());
        std::mt19937 rng(12);
        for (int trial = 0; trial < 60; ++trial)
        {
            const auto a = se2State(f.space(), randomIn(rng, 8, 32), randomIn(rng, 8, 32), randomIn(rng, -M_PI, M_PI));
            const auto b = se2State(f.space(), randomIn(rng, 8, 32), randomIn(rng, 8, 32), randomIn(rng, -M_PI, M_PI));
            ob::ScopedState<ob::SE2StateSpace> m(f.space());
            f.space()->interpolate(a.get(), b.get(), randomIn(rng, 0.2, 0.8), m.get());
            const auto &objective = *f.planning.objective;
            const double whole = objective.motionCost(a.get(), b.get()).value();
            const double split = objective.motionCost(a.get(), m.get()).value() + objective.motionCost(m.get(), b.get()).value();
            // SE2 segments are integrated exactly; curves are sampled at a quarter cell.
            const double tolerance = GetParam() == SpaceType::SE2 ? 1e-9 * whole : 0.01 * whole;
            ASSERT_NEAR(whole, split, tolerance) << "trial " << trial;
        }
    }

    TEST_P(ObjectiveOnEverySpace, HeuristicsNeverExceedTheTrueCost)
    {
        Fixture f(test::randomMap(0.2, 200, 9), GetParam());
        const auto &objective = *f.planning.objective;
        std::mt19937 rng(13);
        for (int trial = 0; trial < 300; ++trial)
        {
            const auto a = se2State(f.space(), randomIn(rng, 1, 39), randomIn(rng, 1, 39), randomIn(rng, -M_PI, M_PI));
            const auto b = se2State(f.space(), randomIn(rng, 1, 39), randomIn(rng, 1, 39), randomIn(rng, -M_PI, M_PI));
            const double cost = objective.motionCost(a.get(), b.get()).value();
            ASSERT_LE(objective.motionCostHeuristic(a.get(), b.get()).value(), cost + 1e-9);
            ob::GoalState goal(f.planning.setup->getSpaceInformation());
            goal.setState(b);
            goal.setThreshold(0.5);
            ASSERT_LE(objective.costToGo(a.get(), &goal).value(), cost + 1e-9);
        }
    }

    INSTANTIATE_TEST_SUITE_P(Spaces, ObjectiveOnEverySpace,
                             ::testing::Values(SpaceType::SE2, SpaceType::Dubins, SpaceType::ReedsShepp),
                             [](const auto &info) { return toString(info.param); });

    TEST(Objective, CostIsMonotoneInTraversability)
    {
        double previous = std::numeric_limits<double>::infinity();
        for (const float p : {0.0F, 0.1F, 0.3F, 0.5F, 0.9F, 1.0F})
        {
            Fixture f(test::uniformMap(0.2, 100, p), SpaceType::Dubins);
            const auto a = se2State(f.space(), 4, 4, 0.3);
            const auto b = se2State(f.space(), 15, 12, 1.0);
            const double cost = f.planning.objective->motionCost(a.get(), b.get()).value();
            EXPECT_LT(cost, previous) << "p = " << p;
            previous = cost;
        }
    }

    TEST(Objective, IntegratesEachCellItCrosses)
    {
        // A straight 10 m SE2 motion over a 1 m stripe of p = 0: 9 m at cost 1 and 1 m at cost 5.
        auto map = test::uniformMap(0.5, 40, 1.0F);
        for (int y = 0; y < 40; ++y)
            for (int x = 10; x < 12; ++x)
                map->setObserved({x, y}, 0.0F);
        Fixture f(map, SpaceType::SE2);
        const auto a = se2State(f.space(), 1.0, 3.0, 0.0);
        const auto b = se2State(f.space(), 11.0, 3.0, 0.0);
        EXPECT_NEAR(f.planning.objective->motionCost(a.get(), b.get()).value(), 9.0 + 5.0, 1e-9);
        EXPECT_NEAR(f.planning.objective->stateCost(se2State(f.space(), 5.25, 3.0, 0.0).get()).value(), 5.0, 1e-9);
        // The planar cost grid keeps the state cost where states may be, +inf right on obstacles.
        const curves::PlanarCostGrid &grid = *f.planning.objective->planarCostGrid();
        EXPECT_EQ(grid.size_x, 40);
        EXPECT_FLOAT_EQ(grid.min_state_cost[static_cast<std::size_t>(3 * 40 + 2)], 1.0F);
        EXPECT_TRUE(std::isinf(grid.min_state_cost[static_cast<std::size_t>(3 * 40 + 10)]));
        // The same objects for as long as the pinned map is the same (planners keep what they derive).
        EXPECT_EQ(f.planning.objective->planarCostGrid(), f.planning.objective->planarCostGrid());
        EXPECT_EQ(f.planning.objective->planarCostField(), f.planning.objective->planarCostField());
        EXPECT_EQ(f.planning.objective->planarCostField()->state_cost.size(), grid.min_state_cost.size());
    }

    TEST(Objective, LongDubinsMotionsAreIntegratedAlongTheWholeCurve)
    {
        // A long U-turn: its curve sweeps over cells far from the chord. Put an expensive region where
        // only the curve passes, and check its cost is counted (OMPL's validSegmentCount would not).
        auto map = test::uniformMap(0.2, 200, 1.0F);
        Fixture cheap(map, SpaceType::Dubins);
        const auto a = se2State(cheap.space(), 20, 10, 0.0);
        const auto b = se2State(cheap.space(), 20, 16, M_PI);  // turning around: an arc to the left
        const double base = cheap.planning.objective->motionCost(a.get(), b.get()).value();
        auto expensive = std::make_shared<TraversabilityMap>(*map);
        for (int y = 0; y < 200; ++y)
            for (int x = 0; x < 200; ++x)
                if (expensive->geometry().cellCenter({x, y}).x() > 22.0)
                    expensive->setObserved({x, y}, 0.0F);
        Fixture dear(expensive, SpaceType::Dubins);
        EXPECT_GT(dear.planning.objective->motionCost(a.get(), b.get()).value(), base + 4.0);
    }
}  // namespace trav::plugin
