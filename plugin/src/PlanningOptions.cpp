#include "trav/plugin/PlanningOptions.h"

#include "trav/core/Error.h"

#include <cmath>
#include <sstream>

namespace trav::plugin
{
    std::string PlanningOptions::validate() const
    {
        if (std::string why = footprint.validate(); !why.empty())
            return "footprint." + why;
        if (std::string why = cost.validate(); !why.empty())
            return "cost." + why;
        std::ostringstream why;
        if (!std::isfinite(turning_radius) || turning_radius <= 0.0)
            why << "turning_radius: must be finite and > 0 [m], got " << turning_radius;
        else if (!(unknown_probability >= 0.0 && unknown_probability <= 1.0))
            why << "unknown_probability: must lie in [0, 1], got " << unknown_probability;
        else if (!(lethal_probability >= 0.0 && lethal_probability <= 1.0))
            why << "lethal_probability: must lie in [0, 1], got " << lethal_probability;
        else if (!std::isfinite(integration_step) || integration_step < 0.0)
            why << "integration_step: must be finite and >= 0 [m] (0 = a quarter cell), got " << integration_step;
        else if (!std::isfinite(check_step) || check_step < 0.0)
            why << "check_step: must be finite and >= 0 [m] (0 = half a cell), got " << check_step;
        return why.str();
    }

    SpaceType parseSpaceType(const std::string &name)
    {
        if (name == "se2")
            return SpaceType::SE2;
        if (name == "dubins")
            return SpaceType::Dubins;
        if (name == "reeds_shepp" || name == "reedsshepp")
            return SpaceType::ReedsShepp;
        throw InputError("unknown state space '" + name + "' (expected se2, dubins or reeds_shepp)");
    }

    std::string toString(SpaceType space)
    {
        switch (space)
        {
            case SpaceType::SE2:
                return "se2";
            case SpaceType::Dubins:
                return "dubins";
            case SpaceType::ReedsShepp:
            default:
                return "reeds_shepp";
        }
    }

    UnknownPolicy parseUnknownPolicy(const std::string &name)
    {
        if (name == "forbid")
            return UnknownPolicy::Forbid;
        if (name == "allow")
            return UnknownPolicy::AllowAtCost;
        throw InputError("unknown unknown-cell policy '" + name + "' (expected forbid or allow)");
    }

    std::string toString(UnknownPolicy policy)
    {
        return policy == UnknownPolicy::Forbid ? "forbid" : "allow";
    }
}  // namespace trav::plugin
