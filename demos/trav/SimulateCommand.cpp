// trav simulate: a synthetic off-road drive (world, route, LiDAR, camera, ground truth) in trav-drive/1.
#include "../app/CliSupport.h"
#include "Commands.h"

#include "trav/core/Error.h"
#include "trav/sim/Simulation.h"

#include <iostream>
#include <memory>

namespace trav::app
{
    namespace
    {
        struct SimulateCli
        {
            std::string scenario = sim::toString(sim::SimulationOptions{}.scenario);
            unsigned seed = sim::SimulationOptions{}.seed;
            int frames = sim::SimulationOptions{}.frames;
            double lidar_rate_hz = sim::SimulationOptions{}.lidar_rate_hz;
            std::string out;
            bool odometry_drift = false;
        };

        std::string scenarioNames()
        {
            std::string names;
            for (const sim::Scenario scenario : sim::kAllScenarios)
                names += (names.empty() ? "" : ", ") + std::string(sim::toString(scenario));
            return names;
        }

        int runSimulate(const SimulateCli &cli)
        {
            sim::SimulationOptions options;
            options.scenario = sim::parseScenario(cli.scenario);
            options.seed = cli.seed;
            options.frames = cli.frames;
            options.lidar_rate_hz = cli.lidar_rate_hz;
            options.odometry_drift = cli.odometry_drift;
            throwIfInvalid(options, "trav simulate");
            ProgressBar progress("simulate " + cli.scenario, static_cast<std::size_t>(cli.frames));
            sim::simulateDrive(options, cli.out, [&](int, int) { progress.advance(); });
            progress.finish();
            std::cerr << "trav simulate: wrote the drive " << cli.out << " (" << cli.frames << " frames of "
                      << cli.scenario << ", seed " << cli.seed << "; next: trav bev --drive " << cli.out
                      << " --out DIR)\n";
            return kExitSuccess;
        }
    }  // namespace

    void addSimulateCommand(CLI::App &app, CommandRunner &run)
    {
        auto cli = std::make_shared<SimulateCli>();
        CLI::App *command = app.add_subcommand(
            "simulate", "simulate an off-road drive (LiDAR, camera, poses, ground truth) in the trav-drive/1 format");
        command->add_option("--scenario", cli->scenario, "one of: " + scenarioNames())->capture_default_str();
        command->add_option("--seed", cli->seed, "world, route and sensor noise seed")->capture_default_str();
        command->add_option("--frames", cli->frames, "LiDAR sweeps (one camera image each)")->capture_default_str();
        command->add_option("--lidar-rate", cli->lidar_rate_hz, "LiDAR sweeps per second [Hz]")->capture_default_str();
        command->add_option("--out", cli->out, "drive folder to create (must not exist or be empty)")->required();
        command->add_flag("--odometry-drift", cli->odometry_drift,
                          "poses.csv drifts from the true poses (rendering and ground truth use the truth)");
        command->callback([cli, &run] { run = [cli] { return runSimulate(*cli); }; });
    }
}  // namespace trav::app
