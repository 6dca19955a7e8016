#pragma once
/// \file
/// \brief The trav subcommands. Each adds itself to the CLI11 app and sets `run` to what it does when
/// chosen; `run` returns the exit code (app/CliSupport.h).

#include <CLI/CLI.hpp>

#include <functional>

namespace trav::app
{
    using CommandRunner = std::function<int()>;

    void addPlanCommand(CLI::App &app, CommandRunner &run);
    void addBenchCommand(CLI::App &app, CommandRunner &run);
    void addExportCostmapCommand(CLI::App &app, CommandRunner &run);
    void addEvalCommand(CLI::App &app, CommandRunner &run);
    void addCalibrateCommand(CLI::App &app, CommandRunner &run);
#ifdef TRAV_HAVE_PERCEPTION
    void addSimulateCommand(CLI::App &app, CommandRunner &run);
    void addBevCommand(CLI::App &app, CommandRunner &run);
#endif
#ifdef TRAV_HAVE_LEARNING
    void addTrainCommand(CLI::App &app, CommandRunner &run);
    void addRunCommand(CLI::App &app, CommandRunner &run);
    void addPredictCommand(CLI::App &app, CommandRunner &run);
    void addReproduceCommand(CLI::App &app, CommandRunner &run);
    void addDriveCommand(CLI::App &app, CommandRunner &run);
#endif
}  // namespace trav::app
