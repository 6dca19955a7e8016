// trav run: a drive through the live traversability cost layer (section III-D), writing predictions in the
// trav-drive/1 format, per-stage timings, and optionally replanning with Hybrid-A* every frame.
#include "../app/CliSupport.h"
#include "../app/FlagNames.h"
#include "../app/LiveRun.h"
#include "Commands.h"
#include "VehiclePlanningCli.h"

#include "trav/core/Error.h"
#include "trav/io/StagedFolder.h"

#include <cstdio>
#include <iostream>
#include <memory>

namespace trav::app
{
    namespace
    {
        struct RunCli
        {
            LiveRunOptions options;
            std::string prototypes = "adaptive";
            std::string plan;
            FlagNames flags;  ///< which flag sets which field of `options`, for validate()'s messages
        };

        int runLive(RunCli cli)
        {
            io::requireCompleteFolder(cli.options.model, "--model");
            cli.options.prototypes.mode = online::parsePrototypeMode(cli.prototypes);
            if (!cli.plan.empty())
            {
                const std::vector<double> goal = parseNumberList(cli.plan, 2, "--plan");
                cli.options.goal = Eigen::Vector2d(goal[0], goal[1]);
            }
            io::StagedFolder out(cli.options.out);
            const std::string target = cli.options.out;
            cli.options.out = out.path();
            std::unique_ptr<ProgressBar> bar;
            const LiveRunSummary summary =
                runLiveDrive(cli.options, [&](std::size_t done, std::size_t total, const online::CostLayerFrame &frame) {
                    if (!bar)
                        bar = std::make_unique<ProgressBar>("live run", total);
                    char note[96];
                    std::snprintf(note, sizeof note, "%.0f ms, %zu prototypes", frame.timings.total_ms, frame.prototypes);
                    bar->advance(1, note);
                });
            if (bar)
                bar->finish();
            out.commit();
            std::printf("trav run: %zu frames, %zu maps published, %.1f frames/s\n", summary.frames, summary.published,
                        summary.frames_per_second);
            for (const StageTiming &timing : summary.timings)
                std::printf("  %-15s p50 %7.1f ms   p95 %7.1f ms\n", timing.stage.c_str(), timing.p50_ms, timing.p95_ms);
            if (cli.options.goal)
                std::printf("  plans: %zu of %zu frames solved\n", summary.plans_solved, summary.plans_tried);
            std::printf("  resident memory: %.0f MiB after the first frame, %.0f MiB at the end (peak %.0f MiB)\n",
                        summary.rss_mib_after_first_frame, summary.rss_mib_at_end, summary.rss_mib_peak);
            double coverage = 0.0;
            for (const double c : summary.coverage)
                coverage += c / static_cast<double>(summary.coverage.size());
            std::printf("  BEV coverage: %.3f of the cells observed (mean over the frames)\n", coverage);
            std::printf("  prototypes at the end: %zu; outputs in %s\n",
                        summary.prototypes.empty() ? 0 : summary.prototypes.back(), target.c_str());
            return kExitSuccess;
        }
    }  // namespace

    void addRunCommand(CLI::App &app, CommandRunner &run)
    {
        auto cli = std::make_shared<RunCli>();
        CLI::App *command = app.add_subcommand(
            "run", "run a drive through the live cost layer (BEV, network, prototypes) and write its predictions");
        command->add_option("--drive", cli->options.drive, "trav-drive/1 drive folder")->required();
        command->add_option("--model", cli->options.model, "model folder (trav train --out)")->required();
        command->add_option("--out", cli->options.out, "output folder (must not exist or be empty)")->required();
        command->add_option("--prototypes", cli->prototypes,
                            "adaptive (learn while driving) or fixed (the training set's, never updated)")
            ->capture_default_str();
        command->add_option("--bank", cli->options.bank, "start from this prototype bank (prototypes.json)");
        addFieldOption(*command, cli->flags, "--capacity", "prototypes.capacity", cli->options.prototypes.capacity,
                            "most prototypes the queue holds (then the closest two merge)")
            ->capture_default_str();
        addFieldOption(*command, cli->flags, "--alpha", "prototypes.new_prototype_similarity", cli->options.prototypes.new_prototype_similarity,
                            "a wheel sample less similar than this to every prototype opens a new one")
            ->capture_default_str();
        addFieldOption(*command, cli->flags, "--momentum", "prototypes.momentum", cli->options.prototypes.momentum, "momentum of a prototype's update")
            ->capture_default_str();
        addFieldOption(*command, cli->flags, "--min-support", "prototypes.min_support", cli->options.prototypes.min_support,
                            "wheel samples a new prototype needs before it counts in T (adaptive; 1 = the paper)")
            ->capture_default_str();
        addFieldOption(*command, cli->flags, "--wheel-margin", "layer.wheel_sample_margin", cli->options.layer.wheel_sample_margin,
                            "wheel cells feed the queue only where the BEV is observed this far all around [m]")
            ->capture_default_str();
        command->add_option("--calibration", cli->options.calibration,
                            "apply this calibration of T (trav calibrate's calibration.json)");
        command->add_option("--similarity-mapping", cli->options.similarity_mapping,
                            "similarity -> T: linear (default, (cosine + 1) / 2), model (the logistic mapping trav train fitted on the training labels) or a similarity_mapping.json");
        command->add_option("--device", cli->options.device, "cpu, cuda or cuda:N")->capture_default_str();
        addFieldOption(*command, cli->flags, "--threads", "threads", cli->options.threads, "LibTorch CPU threads (0: its default)")
            ->capture_default_str();
        command->add_flag("!--no-obstacle-override", cli->options.layer.obstacle_override,
                          "do not let the frame's sure LiDAR obstacles override T (the network and prototypes alone)");
        command->add_flag("!--sequential-obstacles", cli->options.layer.concurrent_obstacles,
                          "run the obstacle detector after the network on one thread (default: beside it)");
        command->add_option("--plan", cli->plan, "replan with Hybrid-A* to this odom goal x,y [m] every frame");
        addVehiclePlanningOptions(*command, cli->flags, cli->options.vehicle_planning);
        addFieldOption(*command, cli->flags, "--plan-time", "plan_time", cli->options.plan_time, "Hybrid-A* time limit per frame [s]")
            ->capture_default_str();
        command->add_option("--method", cli->options.method, "method name in run.json (default trav-<prototypes>)");
        addFieldOption(*command, cli->flags, "--preview-frames", "preview_frames", cli->options.preview_frames, "rows of preview.png")
            ->capture_default_str();
        command->callback([cli, &run] { run = [cli] { return cli->flags.explainErrorsOf([&] { return runLive(*cli); }); }; });
    }
}  // namespace trav::app
