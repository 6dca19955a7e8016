#pragma once
/// \file
/// \brief The command-line options of app::VehiclePlanning, shared by `trav drive` and `trav run`.

#include "../app/FlagNames.h"
#include "../app/VehiclePlanning.h"

#include <CLI/CLI.hpp>

namespace trav::app
{
    /// \brief Adds --safety-margin and --turning-radius-margin, bound to `options`.
    inline void addVehiclePlanningOptions(CLI::App &command, FlagNames &flags, VehiclePlanning &options)
    {
        addFieldOption(command, flags, "--safety-margin", "safety_margin", options.safety_margin,
                       "planning footprint = the vehicle's body grown by this per side [m]")
            ->capture_default_str();
        addFieldOption(command, flags, "--turning-radius-margin", "turning_radius_margin", options.turning_radius_margin,
                       "planning turning radius = this x the vehicle's smallest (where known)")
            ->capture_default_str();
    }
}  // namespace trav::app
