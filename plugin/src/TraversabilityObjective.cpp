#include "trav/plugin/TraversabilityObjective.h"

#include <ompl/base/goals/GoalState.h>
#include <ompl/base/goals/GoalStates.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

namespace trav::plugin
{
    namespace ob = ompl::base;

    TraversabilityObjective::TraversabilityObjective(const ob::SpaceInformationPtr &si,
                                                     std::shared_ptr<const PlanningContext> context)
      : ob::OptimizationObjective(si), context_(std::move(context)), curve_model_(si->getStateSpace())
    {
        description_ = "trav traversability cost integral";
        setCostToGoHeuristic([this](const ob::State *state, const ob::Goal *goal) {
            return costToGoLowerBound(state, goal);
        });
    }

    ob::Cost TraversabilityObjective::stateCost(const ob::State *s) const
    {
        const curves::Pose2D pose = curves::PlanarCurveModel::pose(s);
        return ob::Cost(context_->map().stateCostAt({pose.x, pose.y}));
    }

    ob::Cost TraversabilityObjective::motionCost(const ob::State *s1, const ob::State *s2) const
    {
        const PlanningMap &map = context_->map();
        std::vector<curves::Pose2D> poses;
        double length = 0.0;
        if (curve_model_.kind() == curves::CurveKind::Straight)
        {
            poses = {curves::PlanarCurveModel::pose(s1), curves::PlanarCurveModel::pose(s2)};  // exact in one piece
            length = std::hypot(poses[1].x - poses[0].x, poses[1].y - poses[0].y);
        }
        else
            length = curve_model_.sample(s1, s2, map.integrationStep(), 0.0, poses);
        if (!(length > 0.0))
            return identityCost();
        return ob::Cost(map.polylineCost(poses, length));
    }

    ob::Cost TraversabilityObjective::motionCostHeuristic(const ob::State *s1, const ob::State *s2) const
    {
        return ob::Cost(context_->map().minStateCost() * curve_model_.length(s1, s2));
    }

    std::shared_ptr<const curves::PlanarCostGrid> TraversabilityObjective::planarCostGrid() const
    {
        return context_->map().planarCostGrid();
    }

    std::shared_ptr<const curves::PlanarCostField> TraversabilityObjective::planarCostField() const
    {
        return context_->map().planarCostField();
    }

    ob::Cost TraversabilityObjective::costToGoLowerBound(const ob::State *state, const ob::Goal *goal) const
    {
        const curves::Pose2D from = curves::PlanarCurveModel::pose(state);
        const auto euclidean = [&](const ob::State *to) {
            const curves::Pose2D p = curves::PlanarCurveModel::pose(to);
            return std::hypot(p.x - from.x, p.y - from.y);
        };
        double distance = 0.0;
        double threshold = 0.0;
        if (const auto *region = dynamic_cast<const ob::GoalRegion *>(goal))
            threshold = region->getThreshold();
        if (const auto *single = dynamic_cast<const ob::GoalState *>(goal))
            distance = euclidean(single->getState());
        else if (const auto *many = dynamic_cast<const ob::GoalStates *>(goal); many != nullptr && many->hasStates())
        {
            distance = std::numeric_limits<double>::infinity();
            for (std::size_t i = 0; i < many->getStateCount(); ++i)
                distance = std::min(distance, euclidean(many->getState(i)));
        }
        // SE(2)-type distances are never below the Euclidean one, so the goal region's threshold bounds
        // how much nearer than the goal state a satisfying state can be.
        return ob::Cost(context_->map().minStateCost() * std::max(0.0, distance - threshold));
    }
}  // namespace trav::plugin
