#include "VehiclePlanning.h"

#include <cmath>

namespace trav::app
{
    std::string VehiclePlanning::validate() const
    {
        if (!std::isfinite(safety_margin) || safety_margin < 0.0 || safety_margin > 5.0)
            return "safety_margin: must lie in [0, 5] m, got " + std::to_string(safety_margin);
        if (!std::isfinite(turning_radius_margin) || turning_radius_margin < 1.0)
            return "turning_radius_margin: must be >= 1, got " + std::to_string(turning_radius_margin);
        return {};
    }

    plugin::PlanningOptions VehiclePlanning::applyTo(plugin::PlanningOptions planning,
                                                     const drive::VehicleGeometry &vehicle,
                                                     std::optional<double> min_turning_radius) const
    {
        planning.footprint = {vehicle.length + 2.0 * safety_margin, vehicle.width + 2.0 * safety_margin,
                              vehicle.rearOverhang() + safety_margin};
        if (min_turning_radius)
            planning.turning_radius = turning_radius_margin * *min_turning_radius;
        return planning;
    }
}  // namespace trav::app
