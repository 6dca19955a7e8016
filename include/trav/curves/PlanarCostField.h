#pragma once
/// \file
/// \brief Optional interfaces through which an objective and a motion validator tell grid planners how they
/// compute, so that a planner with precomputed motion primitives can reproduce their results without
/// solving curves per motion. Knows only OMPL (through PlanarCurve.h).
///
/// Hybrid-A* (Dolgov et al. 2008; nav2's Smac Hybrid-A* precomputes its primitives the same way) expands
/// each node by the same few arcs, whose geometry relative to the node is known in advance per heading
/// bin. When the objective is a PlanarCostFieldSource, the planner charges a primitive the line integral
/// of the field along precomputed chord offsets, which is exactly what motionCost() would compute; when the
/// motion validator is a PlanarMotionSampling, it checks the validator's own sample poses, precomputed,
/// with si->isValid. Anything else still works through motionCost() / checkMotion().

#include "trav/curves/PlanarCurve.h"
#include "trav/curves/SegmentIntegral.h"

#include <cstddef>
#include <memory>
#include <vector>

namespace trav::curves
{
    /// \brief A piecewise-constant state-cost field [cost per metre] on a planar grid. Cell (x, y) covers
    /// [origin_x + x r, origin_x + (x + 1) r) x [origin_y + y r, origin_y + (y + 1) r), r = resolution.
    struct PlanarCostField
    {
        double resolution = 0.0;  ///< cell edge [m]
        double origin_x = 0.0;    ///< lower-left corner of cell (0, 0) [m]
        double origin_y = 0.0;    ///< [m]
        int size_x = 0;           ///< cells along x
        int size_y = 0;           ///< cells along y
        /// \brief Row-major (index y * size_x + x): the state cost of every point of the cell.
        std::vector<float> state_cost;
        double outside_cost = 1.0;      ///< state cost of every point off the grid
        double integration_step = 0.0;  ///< [m], see PlanarCostFieldSource
        double min_state_cost = 0.0;    ///< the smallest state cost anywhere, on the grid or off it

        bool empty() const noexcept
        {
            return size_x <= 0 || size_y <= 0 || !(resolution > 0.0) || !(integration_step > 0.0);
        }
    };

    /// \brief The exact line integral of `field` along (ax, ay) -> (bx, by) [m] (outside_cost off the grid): the
    /// walk of SegmentIntegral.h, the one PlanarCostFieldSource's motionCost() contract is stated in.
    inline double segmentIntegral(const PlanarCostField &field, double ax, double ay, double bx, double by)
    {
        const CellGridPlacement grid{field.resolution, field.origin_x, field.origin_y, field.size_x, field.size_y};
        const auto value_of = [&field](long x, long y) -> double {
            return field.state_cost[static_cast<std::size_t>(y) * static_cast<std::size_t>(field.size_x) +
                                    static_cast<std::size_t>(x)];
        };
        return segmentIntegral(grid, value_of, field.outside_cost, ax, ay, bx, by);
    }

    /// \brief Implemented by objectives (next to ompl::base::OptimizationObjective) whose costs are fully
    /// described by a PlanarCostField `f`:
    /// - motionCost(a, b) = (sum over the chords between consecutive poses of PlanarCurveModel::sample(a, b,
    ///   f.integration_step, 0) of the exact line integral of f) x (curve length / total chord length); for
    ///   an SE2 space (straight curves) the single chord from a to b, unscaled;
    /// - motionCostHeuristic(a, b) = f.min_state_cost x PlanarCurveModel::length(a, b);
    /// - costs combine additively (identity 0).
    class PlanarCostFieldSource
    {
    public:
        virtual ~PlanarCostFieldSource() = default;
        /// \brief The field, never null; an empty one means "not available" (planners then use motionCost()). The
        /// same object for as long as the costs do not change (PlanarCostGridSource::planarCostGrid() says why).
        virtual std::shared_ptr<const PlanarCostField> planarCostField() const = 0;
    };

    /// \brief Implemented by motion validators (next to ompl::base::MotionValidator) whose checkMotion(a, b)
    /// is true exactly when the space information's state validity checker accepts every pose after `a` of
    /// PlanarCurveModel::sample(a, b, checkStep(), checkYawStep()) (states set to those poses, yaw in
    /// [-pi, pi)).
    class PlanarMotionSampling
    {
    public:
        virtual ~PlanarMotionSampling() = default;
        /// \brief Arc-length step [m] (> 0) of the checked poses.
        virtual double checkStep() const = 0;
        /// \brief Heading step [rad] (> 0) of the checked poses (used for SE2 straight-line motions).
        virtual double checkYawStep() const = 0;
    };
}  // namespace trav::curves
