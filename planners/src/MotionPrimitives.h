#pragma once
/// \file
/// \brief Private: HybridAStar's motion primitives (Dolgov et al. 2008): arcs of fixed heading change and
/// a straight step, forward and optionally in reverse, tabulated per heading bin.

#include <vector>

namespace trav::planners::detail
{
    /// \brief One primitive in the vehicle frame: end offset (dx, dy) [m], heading change `bins` x bin
    /// size [rad], driven in reverse or not.
    struct MotionPrimitive
    {
        double dx = 0.0;      ///< [m], along the start heading
        double dy = 0.0;      ///< [m], to the left
        int bins = 0;         ///< heading change in bins (+ = counter-clockwise)
        bool reverse = false;
        bool turn = false;
        double radius = 0.0;  ///< [m] of the arc, 0 for straight
        double length = 0.0;  ///< arc length [m] of the reference point
    };

    /// \brief World-frame end offset [m] of a primitive from one heading.
    struct PrimitiveDelta
    {
        double dx = 0.0;
        double dy = 0.0;
    };

    /// \brief The primitive set and its per-heading tables.
    class MotionPrimitiveSet
    {
    public:
        /// \brief Builds straight + `curvature_count` arcs per side (curvatures kappa_max * j / count,
        /// kappa_max = 1 / min_radius), each turning by the fewest whole heading bins whose chord is at least
        /// `step` [m] (so that every child leaves its parent's cell); reverse copies when `reverse`.
        /// \returns false when even a half turn at min_radius [m] has a chord shorter than `step` (the
        /// radius is small for the cell size); the arcs are then half turns.
        bool build(double step, double min_radius, unsigned curvature_count, unsigned heading_bins, bool reverse);

        const std::vector<MotionPrimitive> &primitives() const
        {
            return primitives_;
        }
        std::size_t size() const
        {
            return primitives_.size();
        }
        unsigned headingBins() const
        {
            return heading_bins_;
        }
        double binSize() const
        {
            return bin_size_;
        }

        /// \brief World-frame deltas for the headings heading_offset + k * bin size [rad], k = 0..bins-1:
        /// `out[k * size() + p]` for primitive p.
        void tabulate(double heading_offset, std::vector<PrimitiveDelta> &out) const;

    private:
        std::vector<MotionPrimitive> primitives_;
        unsigned heading_bins_ = 0;
        double bin_size_ = 0.0;
    };
}  // namespace trav::planners::detail
