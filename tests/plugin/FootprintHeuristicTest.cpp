// The footprint-aware 2D obstacle heuristic: PlanningMap::planarCostGrid() erodes the free space by the
// disc every valid footprint contains about its reference point (VehicleFootprint::referenceDepth()), and
// Hybrid-A*'s 2D heuristic (planners/src/ObstacleHeuristic, a private helper) runs on that grid. It must
// stay sound (no valid pose's reference point in a blocked cell; the bound never above the cost of an
// admissible search's path from any of its states) and prune more than the former, weaker erosion.
#include "PluginTestMaps.h"

#include "ObstacleHeuristic.h"

#include "trav/curves/PlanarCostField.h"
#include "trav/planners/HybridAStar.h"
#include "trav/plugin/TraversabilitySetup.h"

#include <ompl/base/ScopedState.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/util/Console.h>

#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <random>
#include <vector>

namespace trav::plugin
{
    namespace ob = ompl::base;
    namespace og = ompl::geometric;
    namespace pd = trav::planners::detail;

    namespace
    {
        /// A random-cost map of `cells` x `cells` at 0.2 m with `obstacles` random square blobs of 1..4 cells.
        std::shared_ptr<TraversabilityMap> blobMap(unsigned seed, int cells, int obstacles)
        {
            auto map = test::randomMap(0.2, cells, seed);
            std::mt19937 rng(seed + 7);
            std::uniform_int_distribution<int> cell(0, cells - 1);
            std::uniform_int_distribution<int> size(1, 4);
            for (int i = 0; i < obstacles; ++i)
            {
                const int x0 = cell(rng), y0 = cell(rng), s = size(rng);
                for (int y = y0; y < std::min(cells, y0 + s); ++y)
                    for (int x = x0; x < std::min(cells, x0 + s); ++x)
                        map->setObserved({x, y}, 0.0F, true);
            }
            return map;
        }

        /// The erosion used before: blocked within referenceDepth() - a cell diagonal (centre distances).
        curves::PlanarCostGrid formerGrid(const PlanningMap &m)
        {
            curves::PlanarCostGrid grid = *m.planarCostGrid();
            const double within = m.options().footprint.referenceDepth() - std::sqrt(2.0) * m.geometry().resolution();
            for (int y = 0; y < grid.size_y; ++y)
                for (int x = 0; x < grid.size_x; ++x)
                {
                    const bool blocked = m.blockedLayer()(x, y) != 0 || m.obstacleDistance()(x, y) < within;
                    grid.min_state_cost[static_cast<std::size_t>(y * grid.size_x + x)] =
                        blocked ? curves::PlanarCostGrid::blocked() : m.stateCostLayer()(x, y);
                }
            return grid;
        }

        /// The plugin's objective with another planar cost grid (everything else delegated), so that two
        /// searches differ in their 2D heuristic only.
        class GridOverrideObjective : public ob::OptimizationObjective,
                                      public curves::PlanarCostGridSource,
                                      public curves::PlanarCostFieldSource
        {
        public:
            GridOverrideObjective(const ob::SpaceInformationPtr &si, std::shared_ptr<TraversabilityObjective> inner,
                                  curves::PlanarCostGrid grid)
              : ob::OptimizationObjective(si), inner_(std::move(inner)),
                grid_(std::make_shared<const curves::PlanarCostGrid>(std::move(grid)))
            {
            }
            ob::Cost stateCost(const ob::State *s) const override
            {
                return inner_->stateCost(s);
            }
            ob::Cost motionCost(const ob::State *a, const ob::State *b) const override
            {
                return inner_->motionCost(a, b);
            }
            ob::Cost motionCostHeuristic(const ob::State *a, const ob::State *b) const override
            {
                return inner_->motionCostHeuristic(a, b);
            }
            std::shared_ptr<const curves::PlanarCostGrid> planarCostGrid() const override
            {
                return grid_;
            }
            std::shared_ptr<const curves::PlanarCostField> planarCostField() const override
            {
                return inner_->planarCostField();
            }

        private:
            std::shared_ptr<TraversabilityObjective> inner_;
            std::shared_ptr<const curves::PlanarCostGrid> grid_;
        };

        void admissible(planners::HybridAStar &planner)
        {
            planner.setHeuristicWeight(1.0);
            planner.setAcceptanceFactor(1.0);
            planner.setNonStraightPenalty(1.0);
            planner.setReversePenalty(1.0);
            planner.setDirectionChangePenalty(0.0);
        }
    }  // namespace

    TEST(FootprintHeuristic, NoValidPoseHasItsReferencePointInABlockedCell)
    {
        // Random poses, many close to obstacles and to the map edge, for footprints whose reference depth
        // is set by the overhang, the width or the front; under Forbid the map edge erodes too.
        const VehicleFootprint footprints[] = {{4.5, 2.0, 1.0}, {2.0, 1.0, 0.5}, {3.0, 2.4, 0.0}, {3.0, 1.6, 2.4}};
        std::mt19937 rng(11);
        for (const VehicleFootprint &fp : footprints)
            for (const UnknownPolicy policy : {UnknownPolicy::Forbid, UnknownPolicy::AllowAtCost})
            {
                CostLayer layer(blobMap(3, 80, 35));
                PlanningOptions options;
                options.footprint = fp;
                options.unknown_policy = policy;
                auto planning = makeTraversabilityPlanning(layer, options);
                const PlanningMap &m = planning.context->map();
                const curves::PlanarCostGrid &grid = *m.planarCostGrid();
                std::uniform_real_distribution<double> pos(-0.5, 16.5);
                std::uniform_real_distribution<double> yaw(-M_PI, M_PI);
                std::size_t valid = 0, blocked_cells = 0, former_blocked = 0;
                const curves::PlanarCostGrid former = formerGrid(m);
                for (std::size_t i = 0; i < grid.min_state_cost.size(); ++i)
                {
                    blocked_cells += std::isinf(grid.min_state_cost[i]) ? 1 : 0;
                    former_blocked += std::isinf(former.min_state_cost[i]) ? 1 : 0;
                }
                for (int i = 0; i < 100000; ++i)
                {
                    const curves::Pose2D pose{pos(rng), pos(rng), yaw(rng)};
                    if (!m.isPoseValid(pose))
                        continue;
                    ++valid;
                    const int cx = static_cast<int>(std::floor(pose.x / 0.2));
                    const int cy = static_cast<int>(std::floor(pose.y / 0.2));
                    if (cx < 0 || cy < 0 || cx >= grid.size_x || cy >= grid.size_y)
                        continue;
                    ASSERT_FALSE(std::isinf(grid.min_state_cost[static_cast<std::size_t>(cy * grid.size_x + cx)]))
                        << "valid pose " << pose.x << ", " << pose.y << ", " << pose.yaw << " (footprint " << fp.length
                        << " x " << fp.width << ", overhang " << fp.rear_overhang << ") lies in a blocked cell";
                }
                EXPECT_GT(valid, 1000U);
                if (fp.referenceDepth() > 0.3)
                {
                    EXPECT_GT(blocked_cells, former_blocked) << "the erosion should be tighter than before";
                }
            }
    }

    TEST(FootprintHeuristic, BoundNeverExceedsTheCostToGoOfAdmissiblePaths)
    {
        // Admissible Hybrid-A* (weight 1, acceptance 1, neutral penalties) between random valid poses: at
        // every state of its path, the 2D bound (downsampled 1 and 2) must not exceed the cost of the rest of
        // the path (which is at least the optimum from that state).
        ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
        std::mt19937 rng(21);
        std::size_t checked = 0;
        for (const SpaceType space : {SpaceType::ReedsShepp, SpaceType::Dubins})
            for (unsigned seed = 1; seed <= 3; ++seed)
            {
                CostLayer layer(blobMap(seed, 100, 70));
                PlanningOptions options;
                options.space = space;
                options.turning_radius = 3.0;
                auto planning = makeTraversabilityPlanning(layer, options);
                const PlanningMap &m = planning.context->map();
                og::SimpleSetup &ss = *planning.setup;
                std::uniform_real_distribution<double> pos(2.0, 18.0);
                std::uniform_real_distribution<double> yaw(-M_PI, M_PI);
                const auto randomValid = [&] {
                    while (true)
                    {
                        const curves::Pose2D p{pos(rng), pos(rng), yaw(rng)};
                        if (m.isPoseValid(p))
                            return p;
                    }
                };
                const curves::PlanarCostGrid &grid = *planning.objective->planarCostGrid();
                for (int q = 0; q < 4; ++q)
                {
                    const curves::Pose2D a = randomValid(), b = randomValid();
                    ss.clear();
                    ss.setStartAndGoalStates(test::se2State(ss.getStateSpace(), a.x, a.y, a.yaw),
                                             test::se2State(ss.getStateSpace(), b.x, b.y, b.yaw));
                    auto planner = std::make_shared<planners::HybridAStar>(ss.getSpaceInformation());
                    admissible(*planner);
                    ss.setPlanner(planner);
                    if (ss.solve(20.0) != ob::PlannerStatus::EXACT_SOLUTION)
                        continue;
                    const og::PathGeometric &path = ss.getSolutionPath();
                    const std::size_t n = path.getStateCount();
                    std::vector<double> to_go(n, 0.0);
                    for (std::size_t i = n - 1; i-- > 0;)
                        to_go[i] = to_go[i + 1] +
                                   planning.objective->motionCost(path.getState(i), path.getState(i + 1)).value();
                    for (const unsigned downsample : {1U, 2U})
                    {
                        pd::ObstacleHeuristic h;
                        h.setGrid(grid, downsample);
                        ASSERT_TRUE(h.reset(b.x, b.y, a.x, a.y)) << "the goal's cell must be free";
                        for (std::size_t i = 0; i < n; ++i)
                        {
                            const curves::Pose2D p = curves::PlanarCurveModel::pose(path.getState(i));
                            const double bound = h.lowerBound(p.x, p.y, nullptr);
                            EXPECT_LE(bound, to_go[i] * (1.0 + 1e-6) + 1e-9)
                                << "state " << i << " of " << n << " downsample " << downsample;
                            ++checked;
                        }
                    }
                }
            }
        EXPECT_GT(checked, 150U);
    }

    TEST(FootprintHeuristic, PrunesMoreThanTheFormerErosionInACorridor)
    {
        // A wall across the map with a 1.6 m gap straight between start and goal: too narrow for the 2 m
        // car, wide enough for the former erosion (reference depth - a cell diagonal). The real route goes
        // round the wall's end. Same objective, validity and settings; only the 2D grid differs.
        ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
        const int cells = 200;  // 40 m
        auto map = test::uniformMap(0.2, cells, 1.0F);
        for (int y = 0; y < 150; ++y)
            for (int x = 98; x < 102; ++x)
                if (y < 96 || y >= 104)  // the gap: rows 96..103 (1.6 m)
                    map->setObserved({x, y}, 0.0F, true);
        CostLayer layer(map);
        for (const SpaceType space : {SpaceType::ReedsShepp, SpaceType::Dubins})
        {
            PlanningOptions options;
            options.space = space;
            options.turning_radius = 5.0;
            std::size_t expanded[2] = {0, 0};
            double costs[2] = {0.0, 0.0};
            for (const int variant : {0, 1})
            {
                auto planning = makeTraversabilityPlanning(layer, options);
                og::SimpleSetup &ss = *planning.setup;
                const PlanningMap &m = planning.context->map();
                auto objective = std::make_shared<GridOverrideObjective>(
                    ss.getSpaceInformation(), planning.objective, variant == 0 ? formerGrid(m) : *m.planarCostGrid());
                ss.setOptimizationObjective(objective);
                ss.setStartAndGoalStates(test::se2State(ss.getStateSpace(), 12.0, 20.0, 0.0),
                                         test::se2State(ss.getStateSpace(), 28.0, 20.0, 0.0));
                auto planner = std::make_shared<planners::HybridAStar>(ss.getSpaceInformation());
                admissible(*planner);
                ss.setPlanner(planner);
                ASSERT_EQ(ss.solve(60.0), ob::PlannerStatus::EXACT_SOLUTION);
                expanded[variant] = planner->expandedNodeCount();
                costs[variant] = ss.getSolutionPath().cost(objective).value();
            }
            // Both admissible searches are optimal on the lattice (up to which pose first claims a cell).
            EXPECT_NEAR(costs[1], costs[0], 0.02 * costs[0]);
            // Reeds-Shepp: the former bound lets the search flood the reachable poses in front of the gap
            // (measured 283 504 expansions vs 85 784). Dubins: its curve term already rules out most of
            // them (549 vs 571): the new bound must not cost more than a little there.
            if (space == SpaceType::ReedsShepp)
            {
                EXPECT_LT(2 * expanded[1], expanded[0]) << "former " << expanded[0] << ", footprint-aware " << expanded[1];
            }
            else
            {
                EXPECT_LT(expanded[1], expanded[0] + expanded[0] / 10 + 10) << "former " << expanded[0] << ", now " << expanded[1];
            }
        }
    }
}  // namespace trav::plugin
