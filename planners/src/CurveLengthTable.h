#pragma once
/// \file
/// \brief Private: HybridAStar's table of Dubins / Reeds-Shepp lengths to the goal, by the pose relative to
/// the goal quantised to the search's lattice (nav2's Smac Hybrid-A* precomputes the same "distance
/// heuristic" table around the origin; Dolgov et al. 2008 precompute their non-holonomic heuristic too).
/// Solving a Reeds-Shepp curve takes microseconds (48 path families, each with trigonometry) and the
/// heuristic solves one per child: 30-70 % of a query's time before this table (docs/BENCHMARKS.md).

#include "PrimitiveTables.h"
#include "ZeroedArray.h"

#include "trav/curves/PlanarCurve.h"

#include <cstddef>
#include <cstdint>
#include <memory>

namespace ompl::base
{
    class State;
}

namespace trav::planners::detail
{
    /// \brief Frees a state of the curve's space.
    struct CurveStateDeleter
    {
        const curves::PlanarCurveModel *curve = nullptr;
        void operator()(ompl::base::State *s) const;
    };

    /// \brief Lengths [m] of the shortest curves from poses to a goal, filled lazily and kept between solves.
    ///
    /// A pose is expressed in the goal's frame, (u, v) [m] and heading theta [rad], and rounded to the nearest
    /// lattice point (u, v on multiples of the cell, theta on multiples of the heading bin); the value is the
    /// exact curve length from that lattice point to the origin, solved the first time the point is asked
    /// for. The curves' lengths depend only on the relative pose (they are invariant under rigid motions), so
    /// the entries serve every goal and every later solve. They are mirror-symmetric too (v, theta) -> (-v,
    /// -theta), so only v >= 0 is stored. Poses beyond `half_width` cells of the goal along u or v get their
    /// exact length, unrounded.
    ///
    /// Error: the value is that of a pose at most cell / sqrt(2) [m] and half a heading bin away, the same
    /// rounding the closed set applies to the search itself (one node per cell and bin).
    class CurveLengthTable
    {
    public:
        /// \brief Most bytes a table may take (its pages are mapped only where entries are solved).
        static constexpr std::size_t kMaxBytes = std::size_t{64} << 20;

        /// \brief Sizes the table for `curve` (Dubins or Reeds-Shepp), lattice cells of `cell` [m] and `bins`
        /// heading bins, covering poses up to `reach` [m] from the goal along each goal axis (clipped to
        /// kMaxBytes). Keeps the solved entries when the curve, cell and bins are unchanged and the reach is
        /// not larger. False (and disabled) for straight-line curves or non-positive sizes.
        bool configure(const curves::PlanarCurveModel &curve, double cell, int bins, double reach);
        /// \brief Forgets the configuration and every entry.
        void reset();
        bool enabled() const
        {
            return half_width_ > 0;
        }

        /// \brief The curve length [m] from `pose` to the goal `goal`, rounded as the class says.
        double length(const curves::Pose2D &pose, const TrigPose &goal);

        /// \brief Cells [-] the table covers on each side of the goal along u and v.
        std::int64_t halfWidth() const
        {
            return half_width_;
        }
        /// \brief Entries solved since configure() built the table.
        std::size_t solvedCount() const
        {
            return solved_;
        }
        /// \brief Lengths asked for since configure() built the table (solved or read, within the table or not).
        std::size_t askedCount() const
        {
            return asked_;
        }

    private:
        double exactLength(double u, double v, double theta);

        std::unique_ptr<curves::PlanarCurveModel> curve_;
        double cell_ = 0.0;
        int bins_ = 0;
        double bin_size_ = 0.0;
        std::int64_t half_width_ = 0;
        // Pages mapped only where written; 0 marks an entry not solved yet (the goal's own lattice point, of
        // length 0, stores the smallest positive float instead).
        ZeroedArray<float> entries_;
        std::size_t solved_ = 0;
        std::size_t asked_ = 0;
        std::unique_ptr<ompl::base::State, CurveStateDeleter> from_;
        std::unique_ptr<ompl::base::State, CurveStateDeleter> origin_;
    };
}  // namespace trav::planners::detail
