#pragma once
/// \file
/// \brief Simulating a whole recorded drive in the trav-drive/1 format (docs/DRIVE_FORMAT.md):
/// the world, the vehicle's route, LiDAR sweeps, camera images and ground truth.

#include "trav/drive/DriveSpec.h"
#include "trav/sim/Scenario.h"
#include "trav/sim/Sensors.h"
#include "trav/sim/Vehicle.h"
#include "trav/sim/World.h"

#include <Eigen/Geometry>
#include <opencv2/core.hpp>

#include <functional>
#include <string>

namespace trav::sim
{
    /// \brief What simulateDrive() simulates.
    struct SimulationOptions
    {
        Scenario scenario = Scenario::OffroadSummer;
        unsigned seed = 1;
        int frames = 200;             ///< LiDAR sweeps (one camera image each), 1..100000
        double lidar_rate_hz = 10.0;  ///< sweeps per second, in (0, 100]
        double pose_rate_hz = 50.0;   ///< poses.csv rate, in [lidar_rate_hz, 1000]
        LidarOptions lidar;
        CameraOptions camera;
        VehicleOptions vehicle;
        TimeOfDay time_of_day = TimeOfDay::Day;  ///< the light the camera sees (sim::lightingAt())
        bool odometry_drift = false;  ///< poses.csv drifts from the truth (rendering and gt use the truth)
        OdometryDriftOptions drift;
        std::string name;  ///< drive.yaml's name; empty: "sim-<scenario>-<seed>"

        /// \brief Empty when valid, else what is wrong, naming the option (e.g. "frames: must be > 0").
        std::string validate() const;
    };

    /// \brief The simulated rig as drive.yaml describes it (what simulateDrive() writes there): name (options.name
    /// or "sim-<scenario>-<seed>"), vehicle geometry (VehicleOptions::driveGeometry()), the LiDAR mount, the
    /// camera (cameraModel()), gt and world_gt. A live consumer of simulated sensors (`trav drive`) builds its
    /// online::TraversabilityCostLayer on it.
    drive::DriveSpec simulatedRig(const SimulationOptions &options);

    /// \brief The world the options simulate: makeWorld(scenario, seed) at time_of_day.
    World simulatedWorld(const SimulationOptions &options);

    /// \brief Called after each frame with the frames done and the total.
    using SimulationProgress = std::function<void(int done, int total)>;

    /// \brief Simulates a drive and writes it into `out_folder` (created; it must not exist or be empty):
    /// drive.yaml (vehicle, lidar, camera, gt, world_gt), frames.csv, poses.csv (pose_rate_hz, from stamp
    /// 0), lidar/<stem>.bin (KITTI, organised: beams x columns points, NaN where no return),
    /// camera_<name>/<stem>.png, gt/<stem>.png (standard BEV from the true pose), world_gt.yaml + .png.
    /// Stems are the frame index with six digits. Every file is written atomically.
    /// \throws InputError naming the option for invalid options, or naming the folder when it is not empty.
    void simulateDrive(const SimulationOptions &options, const std::string &out_folder,
                       const SimulationProgress &progress = {});

    /// \brief The standard BEV of the ground truth around the vehicle at `T_world_vehicle` (300 x 300 cells
    /// of 0.2 m, row r backwards, column c to the right, see the spec): the truth at the ground point whose
    /// vehicle-frame (x, y) is the cell centre. CV_8UC1 of 255 / 0 / 128.
    cv::Mat groundTruthBev(const World &world, const Eigen::Isometry3d &T_world_vehicle);

    /// \brief The world's ground truth as a nav2 map_server map: `<yaml stem>.png` (8-bit grey, 0.2 m
    /// cells over World::bounds(), 255 / 0 / 128 at the cell centres) and the YAML (`mode: raw`, origin the
    /// lower-left corner), each written atomically, the image first.
    /// \throws InputError naming the path when it cannot be written.
    void writeWorldGroundTruth(const World &world, const std::string &yaml_path);
}  // namespace trav::sim
