#pragma once
/// \file
/// \brief OMPL-only fixtures for the planner tests: a small occupancy + cost grid, a point-robot validity
/// checker on it, and an objective that integrates the grid's cost along the real planar curve
/// (trav::curves::PlanarCurveModel::sample) and gives the grid to planners (PlanarCostGridSource).

#include "trav/curves/PlanarCostGrid.h"
#include "trav/curves/PlanarCurve.h"

#include <ompl/base/OptimizationObjective.h>
#include <ompl/base/ProblemDefinition.h>
#include <ompl/base/ScopedState.h>
#include <ompl/base/SpaceInformation.h>
#include <ompl/base/StateValidityChecker.h>
#include <ompl/base/spaces/DubinsStateSpace.h>
#include <ompl/base/spaces/ReedsSheppStateSpace.h>
#include <ompl/base/spaces/SE2StateSpace.h>
#include <ompl/geometric/PathGeometric.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <memory>
#include <vector>

namespace trav::planners::test
{
    namespace ob = ompl::base;
    namespace og = ompl::geometric;

    /// \brief Occupancy and cost [cost/m] per cell; cell (x, y) covers [x r, (x+1) r) x [y r, (y+1) r).
    struct GridMap
    {
        double resolution = 0.2;
        int size_x = 0;
        int size_y = 0;
        std::vector<std::uint8_t> occupied;
        std::vector<float> cost;

        GridMap(double width, double height, double res)
          : resolution(res)
          , size_x(static_cast<int>(std::lround(width / res)))
          , size_y(static_cast<int>(std::lround(height / res)))
          , occupied(static_cast<std::size_t>(size_x * size_y), 0)
          , cost(static_cast<std::size_t>(size_x * size_y), 1.0F)
        {
        }
        double width() const
        {
            return size_x * resolution;
        }
        double height() const
        {
            return size_y * resolution;
        }
        int index(double x, double y) const
        {
            const int ix = static_cast<int>(std::floor(x / resolution));
            const int iy = static_cast<int>(std::floor(y / resolution));
            if (ix < 0 || iy < 0 || ix >= size_x || iy >= size_y)
                return -1;
            return iy * size_x + ix;
        }
        bool free(double x, double y) const
        {
            const int i = index(x, y);
            return i >= 0 && occupied[static_cast<std::size_t>(i)] == 0;
        }
        double costAt(double x, double y) const
        {
            const int i = index(x, y);
            return i < 0 ? 1.0 : cost[static_cast<std::size_t>(i)];
        }
        /// Marks the cells whose centres lie in [x0, x1] x [y0, y1] [m].
        void block(double x0, double y0, double x1, double y1)
        {
            forCells(x0, y0, x1, y1, [this](std::size_t i) { occupied[i] = 1; });
        }
        void setCost(double x0, double y0, double x1, double y1, float value)
        {
            forCells(x0, y0, x1, y1, [this, value](std::size_t i) { cost[i] = value; });
        }
        template <typename Fn>
        void forCells(double x0, double y0, double x1, double y1, Fn fn)
        {
            for (int iy = 0; iy < size_y; ++iy)
                for (int ix = 0; ix < size_x; ++ix)
                {
                    const double cx = (ix + 0.5) * resolution;
                    const double cy = (iy + 0.5) * resolution;
                    if (cx >= x0 && cx <= x1 && cy >= y0 && cy <= y1)
                        fn(static_cast<std::size_t>(iy * size_x + ix));
                }
        }
    };

    /// \brief A square robot of half-size `margin` [m] on the grid: valid where every cell the square
    /// touches is free. With motions checked every <= 2 margin, every point of a checked motion is free.
    class GridValidityChecker : public ob::StateValidityChecker
    {
    public:
        GridValidityChecker(const ob::SpaceInformationPtr &si, std::shared_ptr<const GridMap> map, double margin)
          : ob::StateValidityChecker(si), map_(std::move(map)), margin_(margin)
        {
        }
        bool isValid(const ob::State *state) const override
        {
            const auto *s = state->as<ob::SE2StateSpace::StateType>();
            const double r = map_->resolution;
            const int x0 = static_cast<int>(std::floor((s->getX() - margin_) / r));
            const int x1 = static_cast<int>(std::floor((s->getX() + margin_) / r));
            const int y0 = static_cast<int>(std::floor((s->getY() - margin_) / r));
            const int y1 = static_cast<int>(std::floor((s->getY() + margin_) / r));
            if (x0 < 0 || y0 < 0 || x1 >= map_->size_x || y1 >= map_->size_y)
                return false;
            for (int iy = y0; iy <= y1; ++iy)
                for (int ix = x0; ix <= x1; ++ix)
                    if (map_->occupied[static_cast<std::size_t>(iy * map_->size_x + ix)] != 0)
                        return false;
            return true;
        }

    private:
        std::shared_ptr<const GridMap> map_;
        double margin_;
    };

    /// \brief Integral of the grid's cost along the real curve (midpoint rule, pieces of a quarter cell).
    class GridCostObjective : public ob::OptimizationObjective, public curves::PlanarCostGridSource
    {
    public:
        GridCostObjective(const ob::SpaceInformationPtr &si, std::shared_ptr<const GridMap> map)
          : ob::OptimizationObjective(si), map_(std::move(map)), curve_(si->getStateSpace())
        {
            description_ = "grid cost integral";
            min_cost_ = std::numeric_limits<double>::infinity();
            for (std::size_t i = 0; i < map_->cost.size(); ++i)
                if (map_->occupied[i] == 0)
                    min_cost_ = std::min(min_cost_, static_cast<double>(map_->cost[i]));
            if (!std::isfinite(min_cost_))
                min_cost_ = 0.0;
        }
        ob::Cost stateCost(const ob::State *state) const override
        {
            const auto *s = state->as<ob::SE2StateSpace::StateType>();
            return ob::Cost(map_->costAt(s->getX(), s->getY()));
        }
        ob::Cost motionCost(const ob::State *s1, const ob::State *s2) const override
        {
            thread_local std::vector<curves::Pose2D> poses;
            poses.clear();
            curve_.sample(s1, s2, 0.25 * map_->resolution, 0.1, poses);
            double total = 0.0;
            for (std::size_t i = 1; i < poses.size(); ++i)
            {
                const double len = std::hypot(poses[i].x - poses[i - 1].x, poses[i].y - poses[i - 1].y);
                total += len * map_->costAt(0.5 * (poses[i].x + poses[i - 1].x), 0.5 * (poses[i].y + poses[i - 1].y));
            }
            return ob::Cost(total);
        }
        ob::Cost motionCostHeuristic(const ob::State *s1, const ob::State *s2) const override
        {
            return ob::Cost(min_cost_ * curve_.length(s1, s2));
        }
        std::shared_ptr<const curves::PlanarCostGrid> planarCostGrid() const override
        {
            auto grid = std::make_shared<curves::PlanarCostGrid>();
            fillGrid(*grid);
            return grid;  // a new object each call (allowed: a planner then rebuilds what it derived from it)
        }

    private:
        void fillGrid(curves::PlanarCostGrid &grid) const
        {
            grid.resolution = map_->resolution;
            grid.size_x = map_->size_x;
            grid.size_y = map_->size_y;
            grid.min_state_cost.resize(map_->cost.size());
            for (std::size_t i = 0; i < map_->cost.size(); ++i)
                grid.min_state_cost[i] = map_->occupied[i] != 0 ? curves::PlanarCostGrid::blocked() : map_->cost[i];
        }

        std::shared_ptr<const GridMap> map_;
        curves::PlanarCurveModel curve_;
        double min_cost_ = 1.0;
    };

    enum class Space
    {
        SE2,
        Dubins,
        ReedsShepp
    };

    /// \brief A space over the map's extent, a validity checker and motion checks at half a cell.
    struct World
    {
        std::shared_ptr<GridMap> map;
        ob::StateSpacePtr space;
        ob::SpaceInformationPtr si;
        std::shared_ptr<GridCostObjective> objective;
        double radius = 0.0;  ///< turning radius [m] the world was made for
        bool se2 = false;     ///< a plain SE2StateSpace (planners then need the radius set)
    };

    inline World makeWorld(Space kind, std::shared_ptr<GridMap> map, double radius = 2.0)
    {
        World w;
        w.map = std::move(map);
        w.radius = radius;
        w.se2 = kind == Space::SE2;
        switch (kind)
        {
            case Space::Dubins:
                w.space = std::make_shared<ob::DubinsStateSpace>(radius);
                break;
            case Space::ReedsShepp:
                w.space = std::make_shared<ob::ReedsSheppStateSpace>(radius);
                break;
            case Space::SE2:
            default:
                w.space = std::make_shared<ob::SE2StateSpace>();
                break;
        }
        ob::RealVectorBounds bounds(2);
        bounds.setLow(0, 0.0);
        bounds.setLow(1, 0.0);
        bounds.setHigh(0, w.map->width());
        bounds.setHigh(1, w.map->height());
        w.space->as<ob::SE2StateSpace>()->setBounds(bounds);
        w.si = std::make_shared<ob::SpaceInformation>(w.space);
        w.si->setStateValidityChecker(std::make_shared<GridValidityChecker>(w.si, w.map, 0.5 * w.map->resolution));
        w.si->setStateValidityCheckingResolution(0.5 * w.map->resolution / w.space->getMaximumExtent());
        w.si->setup();
        w.objective = std::make_shared<GridCostObjective>(w.si, w.map);
        return w;
    }

    inline ob::ProblemDefinitionPtr makeProblem(const World &w, double x0, double y0, double yaw0, double x1,
                                                double y1, double yaw1, bool with_objective = true)
    {
        // OMPL's SO(2) range is [-pi, pi).
        const auto so2 = [](double yaw) {
            const double a = std::remainder(yaw, 2.0 * M_PI);
            return a >= M_PI ? a - 2.0 * M_PI : a;
        };
        yaw0 = so2(yaw0);
        yaw1 = so2(yaw1);
        ob::ScopedState<> start(w.space);
        ob::ScopedState<> goal(w.space);
        start->as<ob::SE2StateSpace::StateType>()->setXY(x0, y0);
        start->as<ob::SE2StateSpace::StateType>()->setYaw(yaw0);
        goal->as<ob::SE2StateSpace::StateType>()->setXY(x1, y1);
        goal->as<ob::SE2StateSpace::StateType>()->setYaw(yaw1);
        auto pdef = std::make_shared<ob::ProblemDefinition>(w.si);
        pdef->setStartAndGoalStates(start, goal, 1e-3);
        if (with_objective)
            pdef->setOptimizationObjective(w.objective);
        return pdef;
    }

    /// \brief True when every pose along the path, sampled by arc length every `step` [m] on the space's
    /// own curves, is valid.
    inline bool densifiedPathValid(const World &w, const og::PathGeometric &path, double step)
    {
        const curves::PlanarCurveModel curve(w.space);
        std::vector<curves::Pose2D> poses;
        for (std::size_t i = 1; i < path.getStateCount(); ++i)
            curve.sample(path.getState(i - 1), path.getState(i), step, 0.05, poses);
        if (path.getStateCount() == 1)
            poses.push_back(curves::PlanarCurveModel::pose(path.getState(0)));
        for (const curves::Pose2D &p : poses)
            if (!w.map->free(p.x, p.y))
                return false;
        return true;
    }

    /// \brief Whether any motion of the path drives backwards (displacement against the heading).
    inline bool usesReverse(const og::PathGeometric &path)
    {
        for (std::size_t i = 1; i < path.getStateCount(); ++i)
        {
            const curves::Pose2D a = curves::PlanarCurveModel::pose(path.getState(i - 1));
            const curves::Pose2D b = curves::PlanarCurveModel::pose(path.getState(i));
            if ((b.x - a.x) * std::cos(a.yaw) + (b.y - a.y) * std::sin(a.yaw) < -1e-6)
                return true;
        }
        return false;
    }
}  // namespace trav::planners::test
