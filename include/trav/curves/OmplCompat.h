#pragma once
/// \file
/// \brief The one place where trav bridges OMPL versions (1.5.2 in Debian 12, 1.6-1.7 in ROS 2 distributions,
/// 2.0): the Dubins and Reeds-Shepp curve types and calls whose names or forms changed between releases.
///
/// What changed, and where it is absorbed:
/// - OMPL 1.7 (the Dubins set-classification rewrite): `DubinsStateSpace::dubinsPathType` became a vector of
///   vectors, `DubinsPath`'s constructor takes a pointer to one row, and `interpolate(from, path, t, state)`
///   gained the turning radius as a last argument.
/// - OMPL 2.0: `DubinsPath` / `ReedsSheppPath` became `PathType`, `dubins()` / `reedsShepp()` became
///   `getPath()`, and `dubinsPathType` became a function.
/// The objective, validity checker, motion validator, `Planner::solve` and `Benchmark` interfaces that trav
/// uses are the same in all of them. Selected by `OMPL_VERSION_VALUE`; no other file tests OMPL's version.

#include <ompl/base/spaces/DubinsStateSpace.h>
#include <ompl/base/spaces/ReedsSheppStateSpace.h>
#include <ompl/config.h>

#include <cstddef>

#if !defined(OMPL_VERSION_VALUE)
#error "trav needs OMPL >= 1.5: <ompl/config.h> defines no OMPL_VERSION_VALUE"
#endif

namespace trav::curves::ompl_compat
{
    // OMPL_VERSION_VALUE is major * 10^6 + minor * 10^3 + patch: 1007000 is 1.7.0, 2000000 is 2.0.0.
#if OMPL_VERSION_VALUE >= 2000000
    using DubinsPath = ompl::base::DubinsStateSpace::PathType;
    using ReedsSheppPath = ompl::base::ReedsSheppStateSpace::PathType;
#else
    using DubinsPath = ompl::base::DubinsStateSpace::DubinsPath;
    using ReedsSheppPath = ompl::base::ReedsSheppStateSpace::ReedsSheppPath;
#endif

    /// \brief A Dubins path of word `word` (OMPL's order: LSL, RSR, RSL, LSR, RLR, LRL) with segment lengths
    /// t, p, q in units of the turning radius (each >= 0).
    inline DubinsPath makeDubinsPath(std::size_t word, double t, double p, double q)
    {
        using ompl::base::DubinsStateSpace;
#if OMPL_VERSION_VALUE >= 2000000
        return DubinsPath(DubinsStateSpace::dubinsPathType()[word], t, p, q);
#elif OMPL_VERSION_VALUE >= 1007000
        return DubinsPath(&DubinsStateSpace::dubinsPathType[word], t, p, q);
#else
        return DubinsPath(DubinsStateSpace::dubinsPathType[word], t, p, q);
#endif
    }

    /// \brief OMPL's own shortest Dubins path from `from` to `to` (segment lengths in radii).
    inline DubinsPath dubinsPath(const ompl::base::DubinsStateSpace &space, const ompl::base::State *from,
                                 const ompl::base::State *to)
    {
#if OMPL_VERSION_VALUE >= 2000000
        return space.getPath(from, to);
#else
        return space.dubins(from, to);
#endif
    }

    /// \brief OMPL's shortest Reeds-Shepp path from `from` to `to` (segment lengths in radii).
    inline ReedsSheppPath reedsSheppPath(const ompl::base::ReedsSheppStateSpace &space, const ompl::base::State *from,
                                         const ompl::base::State *to)
    {
#if OMPL_VERSION_VALUE >= 2000000
        return space.getPath(from, to);
#else
        return space.reedsShepp(from, to);
#endif
    }

    /// \brief ompl::base::DubinsStateSpace with its path interpolation (protected in OMPL 1.5, a radius argument
    /// since 1.7) under one name, for spaces that compute their own Dubins paths.
    class DubinsStateSpaceBase : public ompl::base::DubinsStateSpace
    {
    public:
        using ompl::base::DubinsStateSpace::DubinsStateSpace;

    protected:
        /// \brief The state at fraction t in [0, 1] along `path` (segment lengths in radii) from `from`.
        void interpolateAlong(const ompl::base::State *from, const DubinsPath &path, double t,
                              ompl::base::State *state) const
        {
#if OMPL_VERSION_VALUE >= 1007000
            ompl::base::DubinsStateSpace::interpolate(from, path, t, state, rho_);
#else
            ompl::base::DubinsStateSpace::interpolate(from, path, t, state);
#endif
        }
    };
}  // namespace trav::curves::ompl_compat
