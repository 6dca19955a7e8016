// trav drive: the closed-loop experiment. The vehicle drives a generated world on its own: rendered sensors ->
// live cost layer -> Hybrid-A* replanning -> pure pursuit, with collisions counted against the ground truth.
#include "../app/CliSupport.h"
#include "../app/FlagNames.h"
#include "../app/ClosedLoopDrive.h"
#include "Commands.h"
#include "VehiclePlanningCli.h"

#include "trav/io/StagedFolder.h"

#include "trav/core/Error.h"

#include <cstdio>
#include <memory>

namespace trav::app
{
    namespace
    {
        struct DriveCli
        {
            ClosedLoopOptions options;
            std::string scenario = sim::toString(ClosedLoopOptions{}.scenario);
            std::string time_of_day = sim::toString(sim::SimulationOptions{}.time_of_day);
            std::string goal;
            std::string prototypes = "adaptive";
            bool start_at_route_origin = false;
            FlagNames flags;  ///< which flag sets which field of `options`, for validate()'s messages
        };

        std::string scenarioNames()
        {
            std::string names;
            for (const sim::Scenario scenario : sim::kAllScenarios)
                names += (names.empty() ? "" : ", ") + std::string(sim::toString(scenario));
            return names;
        }

        int runDrive(DriveCli cli)
        {
            cli.options.scenario = sim::parseScenario(cli.scenario);
            cli.options.simulation.time_of_day = sim::parseTimeOfDay(cli.time_of_day);
            io::requireCompleteFolder(cli.options.model, "--model");
            cli.options.prototypes.mode = online::parsePrototypeMode(cli.prototypes);
            cli.options.start_at_seeded_point = !cli.start_at_route_origin;
            if (!cli.goal.empty())
            {
                const std::vector<double> goal = parseNumberList(cli.goal, 2, "--goal");
                cli.options.goal = Eigen::Vector2d(goal[0], goal[1]);
            }
            io::StagedFolder out(cli.options.out);
            const std::string target = cli.options.out;
            cli.options.out = out.path();
            std::unique_ptr<ProgressBar> bar;
            const ClosedLoopSummary summary = runClosedLoopDrive(cli.options, [&](const ClosedLoopProgress &p) {
                if (!bar)
                    bar = std::make_unique<ProgressBar>("drive", p.max_frames);
                char note[128];
                std::snprintf(note, sizeof note, "t %.1f s, %.1f m driven, %.1f m to go, %.1f m/s%s", p.t, p.distance_m,
                              p.to_goal_m, p.speed, p.planned ? "" : ", no plan");
                bar->advance(1, note);
            });
            if (bar)
                bar->finish();
            out.commit();
            std::printf("trav drive: %s (%s) after %.1f s: %.1f m driven at %.2f m/s (%.1f km/h), %.1f m from the goal\n",
                        summary.reached_goal ? "reached the goal" : "did not reach the goal", summary.stop_reason.c_str(),
                        summary.duration_s, summary.distance_driven_m, summary.average_speed_mps,
                        3.6 * summary.average_speed_mps, summary.final_distance_to_goal_m);
            std::printf("  collisions: %zu", summary.collisions);
            if (!summary.collision_events.empty())
                std::printf(" (first at t %.1f s, x %.1f, y %.1f)", summary.collision_events.front().t,
                            summary.collision_events.front().pose.x, summary.collision_events.front().pose.y);
            std::printf("; interventions: %zu\n", summary.intervention_events.size());
            std::printf("  frames: %zu (%.2f per wall-clock second); replans solved: %zu of %zu\n", summary.frames,
                        summary.frames_per_wall_second, summary.plans_solved, summary.plans_tried);
            for (const StageTiming &timing : summary.timings)
                std::printf("  %-15s p50 %7.1f ms   p95 %7.1f ms\n", timing.stage.c_str(), timing.p50_ms, timing.p95_ms);
            std::printf("  outputs in %s (drive.json, route.csv, route.png)\n", target.c_str());
            return summary.reached_goal ? kExitSuccess : kExitNoSolution;
        }
    }  // namespace

    void addDriveCommand(CLI::App &app, CommandRunner &run)
    {
        auto cli = std::make_shared<DriveCli>();
        ClosedLoopOptions &o = cli->options;
        CLI::App *command = app.add_subcommand(
            "drive", "closed loop: drive a simulated world autonomously (sensors -> live cost layer -> Hybrid-A* -> "
                     "pure pursuit) and count collisions against its ground truth");
        command->add_option("--scenario", cli->scenario, "world to generate, one of: " + scenarioNames())
            ->capture_default_str();
        command->add_option("--seed", o.seed, "world, start point and sensor noise seed")->capture_default_str();
        command->add_option("--time-of-day", cli->time_of_day,
                            "day (the scenario's light), dusk (low orange sun) or night (moonlight and headlights)")
            ->capture_default_str();
        command->add_option("--model", o.model, "model folder (trav train --out)")->required();
        command->add_option("--out", o.out, "output folder (must not exist or be empty)")->required();
        command->add_option("--goal", cli->goal,
                            "world-frame goal x,y [m] (global path: the straight line to it); default: the route point "
                            "--distance ahead");
        addFieldOption(*command, cli->flags, "--distance", "distance", o.distance, "without --goal: the goal lies this far ahead along the route [m]")
            ->capture_default_str();
        command->add_flag("--start-at-route-origin", cli->start_at_route_origin,
                          "start at the route's s = 0 (default: where trav simulate --seed starts)");
        addFieldOption(*command, cli->flags, "--max-time", "max_time", o.max_time, "simulated time limit [s]")->capture_default_str();
        addFieldOption(*command, cli->flags, "--plan-time", "plan_time", o.plan_time, "Hybrid-A* time limit per frame [s]")->capture_default_str();
        addFieldOption(*command, cli->flags, "--frames-per-second", "frames_per_second", o.frames_per_second,
                            "sensor frames and replans per simulated second")
            ->capture_default_str();
        addFieldOption(*command, cli->flags, "--goal-tolerance", "goal_tolerance", o.goal_tolerance, "reached within this distance of the goal [m]")
            ->capture_default_str();
        addFieldOption(*command, cli->flags, "--horizon", "horizon", o.horizon, "sub-goals at most this far ahead along the global path [m]")
            ->capture_default_str();
        addFieldOption(*command, cli->flags, "--speed", "cruise_speed", o.cruise_speed, "cruise speed limit [m/s]")->capture_default_str();
        addVehiclePlanningOptions(*command, cli->flags, o.vehicle_planning);
        addFieldOption(*command, cli->flags, "--lethal-probability", "lethal_probability", o.planning.lethal_probability,
                            "observed cells with traversability below this are obstacles for the planner")
            ->capture_default_str();
        addFieldOption(*command, cli->flags, "--cost-weight", "cost.weight", o.planning.cost.weight, "state cost 1 + w (1 - T) per metre")
            ->capture_default_str();
        addFieldOption(*command, cli->flags, "--max-failed-frames", "max_failed_frames", o.max_failed_frames,
                            "frames in a row without a plan before an intervention")
            ->capture_default_str();
        addFieldOption(*command, cli->flags, "--max-interventions", "max_interventions", o.max_interventions, "stop after this many interventions")
            ->capture_default_str();
        command->add_option("--prototypes", cli->prototypes,
                            "adaptive (learn while driving) or fixed (the training set's, never updated)")
            ->capture_default_str();
        command->add_option("--bank", o.bank,
                            "start from this prototype bank (default, adaptive: the model's prototypes.json)");
        command->add_flag("!--cold-start", o.warm_start,
                          "adaptive: start from an empty prototype queue instead of the model's prototypes.json");
        command->add_option("--calibration", o.calibration, "apply this calibration of T (calibration.json)");
        command->add_option("--similarity-mapping", o.similarity_mapping,
                            "similarity -> T: linear (default, (cosine + 1) / 2), model (the logistic mapping trav train fitted on the training labels) or a similarity_mapping.json");
        command->add_option("--device", o.device, "cpu, cuda or cuda:N")->capture_default_str();
        addFieldOption(*command, cli->flags, "--threads", "threads", o.threads, "LibTorch CPU threads (0: its default)")->capture_default_str();
        command->callback([cli, &run] { run = [cli] { return cli->flags.explainErrorsOf([&] { return runDrive(*cli); }); }; });
    }
}  // namespace trav::app
