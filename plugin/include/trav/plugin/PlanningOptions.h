#pragma once
/// \file
/// \brief The one options struct from which trav configures planning on a traversability map.

#include "trav/plugin/CostFunction.h"
#include "trav/plugin/VehicleFootprint.h"

#include <string>

namespace trav::plugin
{
    /// \brief Which OMPL state space, and so which curve, connects two states.
    enum class SpaceType
    {
        SE2,        ///< ompl::base::SE2StateSpace: straight motions (forward or rotation in place)
        Dubins,     ///< ompl::base::DubinsStateSpace: forward only, bounded curvature
        ReedsShepp  ///< ompl::base::ReedsSheppStateSpace: forward and reverse, bounded curvature
    };

    /// \brief What cells never observed mean for the vehicle.
    enum class UnknownPolicy
    {
        Forbid,      ///< the footprint may not touch an unobserved cell (nor leave the map)
        AllowAtCost  ///< unobserved cells (and the world off the map) cost c(unknown_probability)
    };

    /// \brief Everything planning on a traversability map needs: the space, the vehicle, the cost model
    /// and the policies. Defaults: a car (trav-drive/1's example vehicle) on a Dubins space.
    struct PlanningOptions
    {
        SpaceType space = SpaceType::Dubins;
        /// \brief Minimum turning radius [m] of Dubins / Reeds-Shepp spaces (and of Hybrid-A* on SE2), > 0.
        double turning_radius = 5.0;
        VehicleFootprint footprint;
        CostFunctionOptions cost;
        UnknownPolicy unknown_policy = UnknownPolicy::Forbid;
        /// \brief With AllowAtCost, an unobserved cell costs like an observed one of this probability.
        double unknown_probability = 0.5;
        /// \brief Observed cells with traversability probability below this are obstacles for the
        /// validity checker, beside the map's lethal mask. In [0, 1]; 0 = only the lethal mask.
        double lethal_probability = 0.1;
        /// \brief Arc-length step [m] at which motion costs sample curves; 0 = a quarter cell.
        double integration_step = 0.0;
        /// \brief Arc-length step [m] at which the motion validator checks the footprint; 0 = half a cell.
        double check_step = 0.0;

        /// \brief Empty when valid, else what is wrong (naming the field).
        std::string validate() const;
    };

    /// \brief Parses "se2" / "dubins" / "reeds_shepp". \throws trav::InputError otherwise.
    SpaceType parseSpaceType(const std::string &name);
    std::string toString(SpaceType space);
    /// \brief Parses "forbid" / "allow". \throws trav::InputError otherwise.
    UnknownPolicy parseUnknownPolicy(const std::string &name);
    std::string toString(UnknownPolicy policy);
}  // namespace trav::plugin
