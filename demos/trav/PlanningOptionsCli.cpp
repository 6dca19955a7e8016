#include "PlanningOptionsCli.h"

#include "../app/CliSupport.h"
#include "trav/core/Error.h"

namespace trav::app
{
    void PlanningOptionsCli::addTo(CLI::App &command)
    {
        command.add_option("--space", space, "state space: se2 (straight), dubins (forward), reeds_shepp (reverse too)")
            ->capture_default_str();
        addFieldOption(command, flags, "--footprint", "footprint.length", footprint,
                           "vehicle footprint L,W,R: length, width, rear overhang behind the rear axle [m] "
                           "(default 4.5,2.0,1.0)");
        addFieldOption(command, flags, "--turning-radius", "turning_radius", turning_radius, "minimum turning radius [m]")->capture_default_str();
        command.add_option("--cost", cost_model, "cost of a cell of traversability p: linear = 1 + w (1 - p), "
                                                 "neglog = 1 - w ln p")
            ->capture_default_str();
        addFieldOption(command, flags, "--cost-weight", "cost.weight", cost_weight, "w in the cost function")->capture_default_str();
        command.add_option("--unknown", unknown, "unobserved cells: forbid, or allow (at the cost of p = 0.5)")
            ->capture_default_str();
        addFieldOption(command, flags, "--lethal-probability", "lethal_probability", lethal_probability,
                           "cells with traversability below this are obstacles")
            ->capture_default_str();
        flags.add("--footprint", "footprint.width");
        flags.add("--footprint", "footprint.rear_overhang");
    }

    plugin::PlanningOptions PlanningOptionsCli::resolve() const
    {
        plugin::PlanningOptions options;
        options.space = plugin::parseSpaceType(space);
        options.turning_radius = turning_radius;
        if (!footprint.empty())
        {
            const auto v = parseNumberList(footprint, 3, "--footprint L,W,R");
            options.footprint = {v[0], v[1], v[2]};
        }
        options.cost.model = plugin::parseCostModel(cost_model);
        options.cost.weight = cost_weight;
        options.unknown_policy = plugin::parseUnknownPolicy(unknown);
        options.lethal_probability = lethal_probability;
        flags.explainErrorsOf([&] { throwIfInvalid(options, "planning options"); });
        return options;
    }
}  // namespace trav::app
