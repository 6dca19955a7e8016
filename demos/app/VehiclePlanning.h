#pragma once
/// \file
/// \brief How a vehicle's geometry becomes the planner's footprint and turning radius: one rule for `trav
/// drive` (the simulated vehicle) and `trav run --plan` (the recorded drive's `vehicle:` block).

#include "trav/drive/VehicleGeometry.h"
#include "trav/plugin/PlanningOptions.h"

#include <optional>
#include <string>

namespace trav::app
{
    /// \brief The margins between a vehicle and the plans made for it.
    struct VehiclePlanning
    {
        /// \brief The planning footprint is the vehicle's body grown by this on every side [m], in [0, 5]: pure
        /// pursuit cuts the inside of curves by a few decimetres, so a plan that only just clears an obstacle is
        /// not driven clear of it.
        double safety_margin = 0.3;
        /// \brief Planning turning radius = this x the vehicle's smallest [-], >= 1: the margin lets a follower
        /// with rate-limited steering track the plan.
        double turning_radius_margin = 1.25;

        /// \brief Empty when valid, else what is wrong (names the field).
        std::string validate() const;

        /// \brief `planning` with the footprint of `vehicle` grown by safety_margin and, when
        /// `min_turning_radius` [m] is known, the turning radius turning_radius_margin x it (else planning's).
        plugin::PlanningOptions applyTo(plugin::PlanningOptions planning, const drive::VehicleGeometry &vehicle,
                                        std::optional<double> min_turning_radius) const;
    };
}  // namespace trav::app
