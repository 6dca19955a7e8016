// trav: the command line. `trav --help` lists the commands, `trav COMMAND --help` their options.
#include "../app/CliSupport.h"
#include "Commands.h"

#include "trav/core/Error.h"

#ifdef TRAV_HAVE_LEARNING
#include "trav/online/AllocatorTuning.h"
#endif

#include <ompl/util/Console.h>

#include <iostream>
#include <string>

int main(int argc, char **argv)
{
    CLI::App app{"trav: self-supervised traversability and OMPL planning on it"};
    app.require_subcommand(1);
    std::string ompl_log = "warn";
    app.add_option("--ompl-log", ompl_log, "OMPL's messages shown (planners' statistics at info): none, error, warn, info, debug")
        ->check(CLI::IsMember({"none", "error", "warn", "info", "debug"}))
        ->capture_default_str();
    trav::app::CommandRunner run;
    trav::app::addPlanCommand(app, run);
    trav::app::addBenchCommand(app, run);
    trav::app::addExportCostmapCommand(app, run);
    trav::app::addEvalCommand(app, run);
    trav::app::addCalibrateCommand(app, run);
#ifdef TRAV_HAVE_PERCEPTION
    trav::app::addSimulateCommand(app, run);
    trav::app::addBevCommand(app, run);
#endif
#ifdef TRAV_HAVE_LEARNING
    trav::app::addTrainCommand(app, run);
    trav::app::addRunCommand(app, run);
    trav::app::addPredictCommand(app, run);
    trav::app::addReproduceCommand(app, run);
    trav::app::addDriveCommand(app, run);
#endif
    try
    {
        app.parse(argc, argv);
    }
    catch (const CLI::ParseError &e)
    {
        const int code = app.exit(e);
        return code == 0 ? 0 : trav::app::kExitBadInput;
    }
    ompl::msg::setLogLevel(ompl_log == "none"    ? ompl::msg::LOG_NONE
                           : ompl_log == "error" ? ompl::msg::LOG_ERROR
                           : ompl_log == "info"  ? ompl::msg::LOG_INFO
                           : ompl_log == "debug" ? ompl::msg::LOG_DEBUG
                                                 : ompl::msg::LOG_WARN);
#ifdef TRAV_HAVE_LEARNING
    trav::online::keepFreedMemoryForReuse();  // the network's buffers, every frame: no page faults
#endif
    trav::app::installInterruptHandlers();
    try
    {
        return run();
    }
    catch (const trav::app::Interrupted &e)
    {
        std::cerr << "trav: " << e.what() << "\n";
        return trav::app::kExitInterrupted;
    }
    catch (const trav::InputError &e)
    {
        std::cerr << "trav: error: " << e.what() << "\n";
        return trav::app::kExitBadInput;
    }
    catch (const std::exception &e)
    {
        std::cerr << "trav: internal error: " << e.what() << "\n";
        return 3;
    }
}
