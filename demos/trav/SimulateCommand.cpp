// trav simulate: a synthetic off-road drive (world, route, LiDAR, camera, ground truth) in trav-drive/1.
#include "../app/CliSupport.h"
#include "../app/FlagNames.h"
#include "Commands.h"

#include "trav/core/Error.h"
#include "trav/io/StagedFolder.h"
#include "trav/sim/Simulation.h"

#include <Eigen/Core>

#include <cmath>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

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
            // The sensors: what changes between real vehicles (defaults: sim::LidarOptions, sim::CameraOptions).
            int lidar_beams = sim::LidarOptions{}.beams;
            std::string lidar_elevation;  ///< "MIN,MAX" [deg]; empty: the default
            double lidar_height = sim::LidarOptions{}.T_vehicle_lidar.translation().z();
            double camera_fov = 0.0;  ///< horizontal [deg]; 0: the default focal length
            double exposure = sim::CameraOptions{}.exposure;
            std::string white_balance;  ///< "R,G,B" gains; empty: neutral
            std::string time_of_day = sim::toString(sim::SimulationOptions{}.time_of_day);
            FlagNames flags;  ///< which flag sets which field of sim::SimulationOptions, for validate()'s messages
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
            options.time_of_day = sim::parseTimeOfDay(cli.time_of_day);
            options.lidar.beams = cli.lidar_beams;
            if (!cli.lidar_elevation.empty())
            {
                const std::vector<double> range = parseNumberList(cli.lidar_elevation, 2, "--lidar-elevation MIN,MAX");
                options.lidar.min_elevation_deg = range[0];
                options.lidar.max_elevation_deg = range[1];
            }
            if (!(std::isfinite(cli.lidar_height) && cli.lidar_height > 0.0 && cli.lidar_height <= 10.0))
                throw InputError("--lidar-height: must lie in (0, 10] m, got " + std::to_string(cli.lidar_height));
            options.lidar.T_vehicle_lidar.translation().z() = cli.lidar_height;
            if (cli.camera_fov != 0.0)
                options.camera.setHorizontalFieldOfView(cli.camera_fov);
            options.camera.exposure = cli.exposure;
            if (!cli.white_balance.empty())
            {
                const std::vector<double> gains = parseNumberList(cli.white_balance, 3, "--white-balance R,G,B");
                options.camera.white_balance = Eigen::Vector3d(gains[0], gains[1], gains[2]);
            }
            throwIfInvalid(options, "trav simulate");
            io::StagedFolder out(cli.out);
            ProgressBar progress("simulate " + cli.scenario, static_cast<std::size_t>(cli.frames));
            sim::simulateDrive(options, out.path(), [&](int, int) { progress.advance(); });
            progress.finish();
            out.commit();
            std::cerr << "trav simulate: wrote the drive " << cli.out << " (" << cli.frames << " frames of "
                      << cli.scenario << " at " << cli.time_of_day << ", seed " << cli.seed << "; next: trav bev --drive " << cli.out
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
        addFieldOption(*command, cli->flags, "--frames", "frames", cli->frames, "LiDAR sweeps (one camera image each)")->capture_default_str();
        addFieldOption(*command, cli->flags, "--lidar-rate", "lidar_rate_hz", cli->lidar_rate_hz, "LiDAR sweeps per second [Hz]")->capture_default_str();
        command->add_option("--out", cli->out, "drive folder to create (must not exist or be empty)")->required();
        command->add_flag("--odometry-drift", cli->odometry_drift,
                          "poses.csv drifts from the true poses (rendering and ground truth use the truth)");
        addFieldOption(*command, cli->flags, "--lidar-beams", "lidar.beams", cli->lidar_beams, "LiDAR rings (1..128)")->capture_default_str();
        addFieldOption(*command, cli->flags, "--lidar-elevation", "lidar.min_elevation_deg / max_elevation_deg", cli->lidar_elevation,
                            "lowest and highest beam MIN,MAX [deg] (default " +
                                std::to_string(sim::LidarOptions{}.min_elevation_deg) + "," +
                                std::to_string(sim::LidarOptions{}.max_elevation_deg) + ")");
        command->add_option("--lidar-height", cli->lidar_height, "LiDAR mounting height above the ground [m]")
            ->capture_default_str();
        addFieldOption(*command, cli->flags, "--camera-fov", "camera field of view", cli->camera_fov,
                            "camera's horizontal field of view [deg] (default: focal length " +
                                std::to_string(sim::CameraOptions{}.fx) + " px)");
        addFieldOption(*command, cli->flags, "--exposure", "camera.exposure", cli->exposure,
                            "camera exposure, a factor on the scenario's (0.1: dusk, 2: overexposed)")
            ->capture_default_str();
        addFieldOption(*command, cli->flags, "--white-balance", "camera.white_balance", cli->white_balance,
                            "camera gains of the R,G,B channels (default 1,1,1; 1.3,1,0.7: warm)");
        command->add_option("--time-of-day", cli->time_of_day,
                            "day (the scenario's light), dusk (low orange sun) or night (moonlight and headlights)")
            ->capture_default_str();
        command->callback([cli, &run] { run = [cli] { return cli->flags.explainErrorsOf([&] { return runSimulate(*cli); }); }; });
    }
}  // namespace trav::app
