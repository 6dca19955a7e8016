// trav export-costmap: a map as a nav2 cost layer image + map_server YAML, to drop into a ROS stack.
#include "../app/CliSupport.h"
#include "Commands.h"

#include "trav/core/Error.h"

#include "trav/io/CostmapExport.h"
#include "trav/io/RecordedMapIO.h"

#include <iostream>
#include <memory>

namespace trav::app
{
    namespace
    {
        struct ExportOptions
        {
            std::string map;
            std::string out;
            double inscribed_radius = io::CostmapExportOptions{}.inscribed_radius;
        };

        int runExport(const ExportOptions &cli)
        {
            io::CostmapExportOptions options;
            options.inscribed_radius = cli.inscribed_radius;
            throwIfInvalid(options, "--inscribed-radius");
            const TraversabilityMap map = io::loadMap(cli.map);
            io::exportNav2Costmap(map, cli.out, options);
            std::cerr << "trav export-costmap: wrote " << cli.out << " and its image (nav2 costs: 0 free .. 252, "
                      << "253 inscribed, 254 lethal, 255 unknown)\n";
            return kExitSuccess;
        }
    }  // namespace

    void addExportCostmapCommand(CLI::App &app, CommandRunner &run)
    {
        auto options = std::make_shared<ExportOptions>();
        CLI::App *command = app.add_subcommand("export-costmap", "write a map as a nav2 cost map (image + map_server YAML)");
        command->add_option("--map", options->map, "map file (.yaml or .map)")->required();
        command->add_option("--out", options->out, "YAML file to write; the image goes beside it")->required();
        command->add_option("--inscribed-radius", options->inscribed_radius,
                            "cells this close to a lethal cell get cost 253 [m] (0 = none)")
            ->capture_default_str();
        command->callback([options, &run] { run = [options] { return runExport(*options); }; });
    }
}  // namespace trav::app
