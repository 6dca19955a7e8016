#pragma once
/// \file
/// \brief A Dubins state space that cannot abort.
///
/// Debian's OMPL 1.5.2 is built with assertions on, and `DubinsStateSpace::dubins()` asserts a 1e-6
/// consistency check of each candidate word (LSL, RSR, RSL, LSR, RLR, LRL) that ordinary states can fail
/// by round-off (e.g. R = 5 m, (36.2467, 28.5644, 0.5345) -> (55.3234, 51.2060, -2.3008)): the process
/// dies. This space computes the same shortest Dubins path with the same formulas but without the
/// asserts, and overrides every virtual that would call the asserting code, so OMPL's planners
/// (distance, interpolate) and trav's curves use it safely. trav::plugin creates it for Dubins planning.

#include "trav/curves/OmplCompat.h"

namespace trav::curves
{
    /// \brief ompl::base::DubinsStateSpace with a robust shortest-path computation (forward only,
    /// asymmetric distance like OMPL's default).
    class RobustDubinsStateSpace : public ompl_compat::DubinsStateSpaceBase
    {
    public:
        using DubinsPath = ompl_compat::DubinsPath;

        /// \param turning_radius minimum turning radius [m], > 0
        explicit RobustDubinsStateSpace(double turning_radius);

        /// \brief Minimum turning radius [m].
        double turningRadius() const
        {
            return rho_;
        }

        /// \brief The shortest Dubins path from `from` to `to` (segment lengths in units of the radius).
        DubinsPath shortestPath(const ompl::base::State *from, const ompl::base::State *to) const;

        /// \brief Length [m] of the shortest Dubins path from state1 to state2.
        double distance(const ompl::base::State *state1, const ompl::base::State *state2) const override;
        void interpolate(const ompl::base::State *from, const ompl::base::State *to, double t,
                         ompl::base::State *state) const override;
        void interpolate(const ompl::base::State *from, const ompl::base::State *to, double t, bool &first_time,
                         DubinsPath &path, ompl::base::State *state) const override;
    };
}  // namespace trav::curves
