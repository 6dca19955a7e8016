#pragma once
/// \file
/// \brief Private: HybridAStar's table of Dubins / Reeds-Shepp lengths to the goal, by the pose relative to
/// the goal quantised to the search's lattice (nav2's Smac Hybrid-A* precomputes the same "distance
/// heuristic" table around the origin; Dolgov et al. 2008 precompute their non-holonomic heuristic too).
/// Solving a Reeds-Shepp curve takes microseconds (48 path families, each with trigonometry) and the
/// heuristic solves one per child that the 2D bound does not already dominate.

#include "PrimitiveTables.h"

#include "trav/curves/PlanarCurve.h"

#include <cstddef>
#include <cstdint>
#include <memory>
#include <vector>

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

    /// \brief Lengths [m] of the shortest curves from poses to a goal, solved once per lattice pose and kept
    /// between solves.
    ///
    /// A pose is expressed in the goal's frame, (u, v) [m] and heading theta [rad], and rounded to the nearest
    /// lattice point (u, v on multiples of the cell, theta on multiples of the heading bin); the value is the
    /// exact curve length from that lattice point to the origin, solved the first time the point is asked
    /// for. The curves' lengths depend only on the relative pose (they are invariant under rigid motions), so
    /// the entries serve every goal and every later solve; they are mirror-symmetric too, (v, theta) -> (-v,
    /// -theta), so one entry serves both. The entries live in an open-addressing hash table of at most
    /// kMaxEntries (a search asks for a few thousand; nav2's dense table would be 10^7 entries, and its pages
    /// would be faulted in one by one); once it is full, new poses are solved exactly, unrounded.
    ///
    /// Error: the value is that of a pose at most cell / sqrt(2) [m] and half a heading bin away, the same
    /// rounding the closed set applies to the search itself (one node per cell and bin).
    class CurveLengthTable
    {
    public:
        /// \brief The most entries kept (16 bytes each).
        static constexpr std::size_t kMaxEntries = std::size_t{1} << 21;

        /// \brief Prepares the table for `curve` (Dubins or Reeds-Shepp), lattice cells of `cell` [m] and
        /// `bins` heading bins. Keeps the solved entries when the curve, cell and bins are unchanged. False
        /// (and disabled) for straight-line curves or non-positive sizes.
        bool configure(const curves::PlanarCurveModel &curve, double cell, int bins);
        /// \brief Forgets the configuration and every entry.
        void reset();
        bool enabled() const
        {
            return curve_ != nullptr;
        }

        /// \brief The curve length [m] from `pose` to the goal `goal`, rounded as the class says.
        double length(const curves::Pose2D &pose, const TrigPose &goal);

        /// \brief Entries solved since configure() built the table.
        std::size_t solvedCount() const
        {
            return solved_;
        }
        /// \brief Lengths asked for since configure() built the table (solved, read, or past the table).
        std::size_t askedCount() const
        {
            return asked_;
        }

    private:
        struct Slot
        {
            std::uint64_t key = 0;  ///< 0: empty; else the packed lattice pose + 1
            float length = 0.0F;
        };

        double exactLength(double u, double v, double theta);
        void grow();

        std::unique_ptr<curves::PlanarCurveModel> curve_;
        double cell_ = 0.0;
        int bins_ = 0;
        double bin_size_ = 0.0;
        std::vector<Slot> slots_;  ///< a power of two, at most half full
        std::size_t solved_ = 0;
        std::size_t asked_ = 0;
        std::unique_ptr<ompl::base::State, CurveStateDeleter> from_;
        std::unique_ptr<ompl::base::State, CurveStateDeleter> origin_;
    };
}  // namespace trav::planners::detail
