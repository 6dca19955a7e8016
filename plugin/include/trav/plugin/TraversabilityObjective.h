#pragma once
/// \file
/// \brief The OMPL optimization objective over a traversability map.

#include "trav/curves/PlanarCostField.h"
#include "trav/curves/PlanarCostGrid.h"
#include "trav/curves/PlanarCurve.h"
#include "trav/plugin/PlanningContext.h"

#include <ompl/base/OptimizationObjective.h>

#include <memory>

namespace trav::plugin
{
    /// \brief Minimises the integral of the traversability state cost along the path (PlanningMap.h has
    /// the cost model), for SE2, Dubins and Reeds-Shepp spaces.
    ///
    /// - stateCost(s): c(p) [1/m] of the cell under the state's reference point (the rear axle).
    /// - motionCost(a, b): the integral of the state cost along the motion's real curve (straight for
    ///   SE2, the Dubins / Reeds-Shepp curve otherwise), sampled at the map's integration step, however
    ///   long the motion; independent of OMPL's validSegmentCount().
    /// - motionCostHeuristic(a, b) and costToGo(s, goal): min state cost times a lower bound of the path
    ///   length (the obstacle-free curve length; the Euclidean distance to a goal region minus its
    ///   threshold), so both are admissible. SE2 distance() (metres plus radians) is never used.
    /// - planarCostGrid(): per-cell cost lower bounds for Hybrid-A*'s 2D heuristic.
    /// - planarCostField(): the state-cost field itself, with which motionCost() and motionCostHeuristic()
    ///   are computed (curves::PlanarCostFieldSource), so Hybrid-A* can cost its precomputed primitives.
    ///
    /// Costs are combined additively (identity 0), as path costs should be.
    class TraversabilityObjective : public ompl::base::OptimizationObjective,
                                    public curves::PlanarCostGridSource,
                                    public curves::PlanarCostFieldSource
    {
    public:
        /// \param si space information of an SE(2)-type space
        /// \param context the pinned map, shared with the validity checker
        TraversabilityObjective(const ompl::base::SpaceInformationPtr &si, std::shared_ptr<const PlanningContext> context);

        ompl::base::Cost stateCost(const ompl::base::State *s) const override;
        ompl::base::Cost motionCost(const ompl::base::State *s1, const ompl::base::State *s2) const override;
        ompl::base::Cost motionCostHeuristic(const ompl::base::State *s1, const ompl::base::State *s2) const override;
        std::shared_ptr<const curves::PlanarCostGrid> planarCostGrid() const override;
        std::shared_ptr<const curves::PlanarCostField> planarCostField() const override;

        /// \brief Lower bound of the cost from `state` to `goal`: see the class comment.
        ompl::base::Cost costToGoLowerBound(const ompl::base::State *state, const ompl::base::Goal *goal) const;

        const curves::PlanarCurveModel &curveModel() const
        {
            return curve_model_;
        }

    private:
        std::shared_ptr<const PlanningContext> context_;
        curves::PlanarCurveModel curve_model_;
    };
}  // namespace trav::plugin
