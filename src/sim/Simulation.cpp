#include "trav/sim/Simulation.h"

#include "Noise.h"
#include "RigidCheck.h"

#include "trav/core/Error.h"
#include "trav/drive/DriveWriter.h"
#include "trav/io/AtomicFile.h"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <stdexcept>

namespace trav::sim
{
    namespace
    {
        namespace fs = std::filesystem;

        constexpr const char *kWorldGroundTruth = "world_gt.yaml";

        void requireEmptyOrAbsent(const std::string &folder)
        {
            std::error_code error;
            if (!fs::exists(folder, error))
                return;
            if (!fs::is_directory(folder, error))
                throw InputError("out folder '" + folder + "': exists and is not a folder");
            if (!fs::is_empty(folder, error))
                throw InputError("out folder '" + folder + "': exists and is not empty (simulate into a new folder)");
        }

        double seconds(std::int64_t stamp_ns)
        {
            return static_cast<double>(stamp_ns) / 1e9;
        }

        std::vector<std::int64_t> frameStamps(const SimulationOptions &options)
        {
            std::vector<std::int64_t> stamps;
            for (int i = 0; i < options.frames; ++i)
                stamps.push_back(static_cast<std::int64_t>(std::llround(i * 1e9 / options.lidar_rate_hz)));
            return stamps;
        }

        drive::PoseTrack trueTrack(const std::vector<VehicleState> &truth)
        {
            std::vector<double> stamps;
            std::vector<Eigen::Isometry3d> poses;
            for (const VehicleState &state : truth)
            {
                stamps.push_back(seconds(state.stamp_ns));
                poses.push_back(state.T_world_vehicle);
            }
            return drive::PoseTrack(stamps, poses, 1.0);
        }

        /// Replaces the sweep DriveWriter wrote (finite points only) by the organised sweep with its NaN
        /// points (beams x columns, KITTI layout), atomically.
        void writeOrganisedSweep(const std::string &path, const SimulatedSweep &sweep)
        {
            std::vector<float> values;
            values.reserve(sweep.xyz.size() * 4);
            for (std::size_t i = 0; i < sweep.xyz.size(); ++i)
                values.insert(values.end(), {sweep.xyz[i].x(), sweep.xyz[i].y(), sweep.xyz[i].z(), sweep.intensity[i]});
            io::writeFileAtomically(path, [&values, &path](const std::string &temp) {
                std::ofstream out(temp, std::ios::binary | std::ios::trunc);
                out.write(reinterpret_cast<const char *>(values.data()),
                          static_cast<std::streamsize>(values.size() * sizeof(float)));
                out.close();
                if (!out)
                    throw InputError(path + ": cannot write the sweep file");
            });
        }

        std::string frameStem(int index)
        {
            char buffer[32];
            std::snprintf(buffer, sizeof(buffer), "%06d", index);
            return buffer;
        }

        /// Everything one frame needs from the truth, rendered and written.
        void writeFrame(drive::DriveWriter &writer, const World &world, const SimulationOptions &options, int index,
                        std::int64_t stamp_ns, const Eigen::Isometry3d &T_world_vehicle)
        {
            const std::uint64_t seed = detail::hash3(options.seed, index, 5);
            const SimulatedSweep sweep = simulateSweep(world, T_world_vehicle * options.lidar.T_vehicle_lidar,
                                                       options.lidar, detail::mix64(seed + 1));
            drive::FrameExtras extras;
            extras.images[options.camera.name] = renderCamera(world, T_world_vehicle * options.camera.T_vehicle_camera,
                                                              options.camera, detail::mix64(seed + 2));
            extras.ground_truth = groundTruthBev(world, T_world_vehicle);
            const drive::Frame frame =
                writer.addFrame(seconds(stamp_ns), frameStem(index), sweep.finitePoints(), extras);
            writeOrganisedSweep((fs::path(writer.folder()) / frame.lidar_file).string(), sweep);
        }
    }  // namespace

    drive::DriveSpec simulatedRig(const SimulationOptions &options)
    {
        drive::DriveSpec spec;
        spec.name = options.name.empty()
                        ? std::string("sim-") + toString(options.scenario) + "-" + std::to_string(options.seed)
                        : options.name;
        spec.vehicle = options.vehicle.driveGeometry();
        spec.lidar.T_vehicle_lidar = options.lidar.T_vehicle_lidar;
        spec.cameras.push_back(cameraModel(options.camera, options.lidar));
        spec.gt = drive::GroundTruthSpec{};
        spec.world_gt = kWorldGroundTruth;
        return spec;
    }

    std::string SimulationOptions::validate() const
    {
        const int scenario_index = static_cast<int>(scenario);
        if (scenario_index < 0 || scenario_index >= static_cast<int>(kAllScenarios.size()))
            return "scenario: unknown value " + std::to_string(scenario_index);
        if (frames <= 0 || frames > 100000)
            return "frames: must lie in [1, 100000], got " + std::to_string(frames);
        if (!std::isfinite(lidar_rate_hz) || lidar_rate_hz <= 0.0 || lidar_rate_hz > 100.0)
            return "lidar_rate_hz: must lie in (0, 100], got " + std::to_string(lidar_rate_hz);
        if (!std::isfinite(pose_rate_hz) || pose_rate_hz < lidar_rate_hz || pose_rate_hz > 1000.0)
            return "pose_rate_hz: must lie in [lidar_rate_hz, 1000], got " + std::to_string(pose_rate_hz);
        if (std::string problem = lidar.validate(); !problem.empty())
            return "lidar." + problem;
        if (std::string problem = camera.validate(); !problem.empty())
            return "camera." + problem;
        if (std::string problem = vehicle.validate(); !problem.empty())
            return "vehicle." + problem;
        if (std::string problem = drift.validate(); odometry_drift && !problem.empty())
            return "drift." + problem;
        if (time_of_day != TimeOfDay::Day && time_of_day != TimeOfDay::Dusk && time_of_day != TimeOfDay::Night)
            return "time_of_day: unknown value " + std::to_string(static_cast<int>(time_of_day));
        if (!name.empty())
            return detail::nameProblem("name", name);
        return "";
    }

    World simulatedWorld(const SimulationOptions &options)
    {
        const World world = makeWorld(options.scenario, options.seed);
        return world.withLighting(lightingAt(world.lighting(), options.time_of_day));
    }

    void simulateDrive(const SimulationOptions &options, const std::string &out_folder,
                       const SimulationProgress &progress)
    {
        throwIfInvalid(options, "SimulationOptions");
        requireEmptyOrAbsent(out_folder);
        const World world = simulatedWorld(options);
        const std::vector<std::int64_t> stamps = frameStamps(options);
        const std::vector<VehicleState> truth =
            driveRoute(world, options.vehicle, seconds(stamps.back()), options.seed, options.pose_rate_hz);
        const drive::PoseTrack track = trueTrack(truth);
        drive::DriveWriter writer(out_folder, simulatedRig(options));
        writeWorldGroundTruth(world, (fs::path(out_folder) / kWorldGroundTruth).string());
        for (int i = 0; i < options.frames; ++i)
        {
            const auto pose = track.poseAt(seconds(stamps[static_cast<std::size_t>(i)]));
            if (!pose)
                throw std::logic_error("simulateDrive: no true pose at frame " + std::to_string(i));
            writeFrame(writer, world, options, i, stamps[static_cast<std::size_t>(i)], *pose);
            if (progress)
                progress(i + 1, options.frames);
        }
        const std::vector<Eigen::Isometry3d> written =
            options.odometry_drift ? driftedPoses(truth, options.drift, options.seed) : track.poses();
        for (std::size_t k = 0; k < truth.size(); ++k)
            writer.addPose(seconds(truth[k].stamp_ns), written[k]);
        writer.finish();
    }
}  // namespace trav::sim
