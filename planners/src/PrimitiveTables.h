#pragma once
/// \file
/// \brief Private: HybridAStar's precomputed primitive geometry (Dolgov et al. 2008; nav2's Smac Hybrid-A*
/// precomputes its primitives the same way): per heading bin of a root, the world-frame offsets of the
/// poses at which the objective samples a primitive (curves::PlanarCostFieldSource) and at which the motion
/// validator checks it (curves::PlanarMotionSampling), so that expanding a node costs and checks its
/// primitives without solving a curve or evaluating trigonometry. Also the cost of a polyline on a
/// curves::PlanarCostField, computed exactly as the objective computes it, and a cheap upper bound of the
/// Dubins / Reeds-Shepp curve length.

#include "MotionPrimitives.h"

#include "trav/curves/PlanarCostField.h"
#include "trav/curves/PlanarCurve.h"

#include <cstddef>
#include <cstdint>
#include <vector>

namespace trav::planners::detail
{
    /// \brief An offset [m] from a node's position, with a heading change [rad] from its heading.
    struct PoseOffset
    {
        double dx = 0.0;
        double dy = 0.0;
        double dyaw = 0.0;
    };

    /// \brief Precomputed sample offsets of every primitive from every heading bin of one root.
    class PrimitiveTables
    {
    public:
        /// \brief Which primitives the fast paths may serve, and how they are sampled.
        struct Config
        {
            curves::CurveKind kind = curves::CurveKind::Straight;  ///< the space's curve
            double space_radius = 0.0;  ///< [m] the space's turning radius (Dubins / Reeds-Shepp)
            double cost_step = 0.0;     ///< [m] the objective's integration step; 0 = no cost tables
            double check_step = 0.0;    ///< [m] the motion validator's step; 0 = no check tables
            double check_yaw_step = 0.0;  ///< [rad] the motion validator's heading step
        };

        /// \brief Tabulates the headings heading_offset + k bin [rad], k = 0..bins-1. A primitive is served
        /// only where its real motion is known in closed form: any primitive in SE2 (the chord to its end),
        /// else straight steps and arcs of exactly the space's radius turning by at most pi / 2 (the
        /// Dubins / Reeds-Shepp curve between their ends is the arc itself).
        void build(const MotionPrimitiveSet &prims, double heading_offset, const Config &config);

        /// \brief Whether primitive p has cost (check) tables.
        bool hasCost(std::size_t p) const
        {
            return p < cost_ok_.size() && cost_ok_[p] != 0;
        }
        bool hasCheck(std::size_t p) const
        {
            return p < check_ok_.size() && check_ok_[p] != 0;
        }

        /// \brief The objective's motionCost of primitive p from (x, y) at heading bin k, on `field`.
        double cost(const curves::PlanarCostField &field, double x, double y, int k, std::size_t p) const;

        /// \brief The poses after the start that the motion validator checks for primitive p from heading
        /// bin k, the primitive's end included (last): [first, first + count).
        const PoseOffset *checkPoses(int k, std::size_t p, std::size_t &count) const
        {
            const std::size_t slot = static_cast<std::size_t>(k) * primitive_count_ + p;
            count = check_begin_[slot + 1] - check_begin_[slot];
            return check_.data() + check_begin_[slot];
        }

    private:
        std::size_t primitive_count_ = 0;
        std::vector<std::uint8_t> cost_ok_;
        std::vector<std::uint8_t> check_ok_;
        std::vector<double> cost_scale_;          ///< per primitive: curve length / chord length
        std::vector<PoseOffset> cost_;            ///< polyline points, start (0, 0) included
        std::vector<std::size_t> cost_begin_;     ///< per (k, p) slot, and one past the end
        std::vector<PoseOffset> check_;
        std::vector<std::size_t> check_begin_;
    };

    /// \brief A pose [m, rad] with the cosine and sine of its heading.
    struct TrigPose
    {
        double x = 0.0;
        double y = 0.0;
        double yaw = 0.0;
        double c = 1.0;
        double s = 0.0;
    };

    /// \brief An upper bound [m] of the shortest Dubins path (and so of the Reeds-Shepp path when
    /// `reverse`) from `a` to `b` for turning radius `r` [m]: the shortest of the LSL and RSR paths (forward;
    /// with `reverse` also driven backwards), which always exist.
    double curveLengthUpperBound(const TrigPose &a, const TrigPose &b, double r, bool reverse);
}  // namespace trav::planners::detail
