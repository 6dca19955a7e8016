#pragma once
/// \file
/// \brief The command-line options that fill trav::plugin::PlanningOptions, shared by plan and bench.

#include "../app/FlagNames.h"
#include "trav/plugin/PlanningOptions.h"

#include <CLI/CLI.hpp>

#include <string>

namespace trav::app
{
    /// \brief Text values as typed; resolve() turns them into PlanningOptions (validated).
    struct PlanningOptionsCli
    {
        std::string space = "dubins";
        std::string footprint;  // "L,W,R"; empty = the PlanningOptions default
        double turning_radius = plugin::PlanningOptions{}.turning_radius;
        std::string cost_model = "linear";
        double cost_weight = plugin::CostFunctionOptions{}.weight;
        std::string unknown = "forbid";
        double lethal_probability = plugin::PlanningOptions{}.lethal_probability;

        FlagNames flags;  ///< which flag sets which field, so that resolve()'s errors name the flag

        /// \brief Adds --space, --footprint, --turning-radius, --cost, --cost-weight, --unknown,
        /// --lethal-probability to a (sub)command.
        void addTo(CLI::App &command);
        /// \throws InputError naming the option when a value is bad.
        plugin::PlanningOptions resolve() const;
    };
}  // namespace trav::app
