#pragma once
/// \file
/// \brief The simulated sensors: a spinning LiDAR and a pinhole camera, both casting rays into a World.

#include "trav/drive/CameraModel.h"
#include "trav/drive/PointCloud.h"
#include "trav/sim/World.h"

#include <Eigen/Geometry>
#include <opencv2/core.hpp>

#include <cstdint>
#include <string>
#include <vector>

namespace trav::sim
{
    /// \brief A spinning multi-beam LiDAR. Its frame: x forward, y left, z up; beams evenly spaced in
    /// elevation, columns evenly spaced in azimuth (column 0 looks along +x, columns turn counter-clockwise).
    struct LidarOptions
    {
        int beams = 64;                     ///< rings, 1..128 (the method paper's vehicle has 128)
        int columns = 1024;                 ///< azimuth steps per turn, 16..4096
        double min_elevation_deg = -25.0;   ///< lowest beam [deg]
        double max_elevation_deg = 15.0;    ///< highest beam [deg], > min_elevation_deg
        double min_range = 0.5;             ///< closer returns are dropped [m], >= 0
        double max_range = 60.0;            ///< farther surfaces give no return [m], > min_range
        double range_noise_sigma = 0.02;    ///< Gaussian range noise [m], >= 0
        double dropout_probability = 0.02;  ///< chance that a return is lost, [0, 1) (water loses more)
        /// \brief LiDAR frame -> vehicle frame (translation [m]): 1.8 m above the rear axle's ground
        /// point, 1.3 m ahead of it, level.
        Eigen::Isometry3d T_vehicle_lidar = Eigen::Isometry3d(Eigen::Translation3d(1.3, 0.0, 1.8));

        /// \brief Empty when valid, else what is wrong (names the field).
        std::string validate() const;
    };

    /// \brief One simulated sweep, organised: point `beam * columns + column`; a ray without a return
    /// (dropout, sky, out of range) has NaN coordinates.
    struct SimulatedSweep
    {
        int beams = 0;
        int columns = 0;
        std::vector<Eigen::Vector3f> xyz;   ///< LiDAR frame [m]; NaN for no return
        std::vector<float> intensity;       ///< reflectivity x incidence, [0, 1]; 0 for no return
        std::vector<SurfaceClass> surface;  ///< what was hit (meaningless for no return)

        /// \brief The finite points, with intensity and `source_index` (their index in this sweep).
        drive::PointCloud finitePoints() const;
        /// \brief Every point, NaN ones included (what a KITTI .bin of this sweep holds), with intensity.
        drive::PointCloud allPoints() const;
    };

    /// \brief Casts the sweep of a LiDAR at `T_world_lidar` (all rays from that pose: the sweep is
    /// de-skewed). `seed` draws the noise, dropouts and vegetation penetration.
    /// \throws InputError for invalid options.
    SimulatedSweep simulateSweep(const World &world, const Eigen::Isometry3d &T_world_lidar,
                                 const LidarOptions &options, std::uint64_t seed);

    /// \brief A forward-looking pinhole camera (no distortion).
    struct CameraOptions
    {
        std::string name = "front";  ///< the camera's name in drive.yaml
        int width = 640;             ///< [px], 16..4096
        int height = 400;            ///< [px], 16..4096
        double fx = 400.0;           ///< focal length [px], > 0
        double fy = 400.0;           ///< focal length [px], > 0
        /// \brief Rays are cast at this fraction of the resolution and the image is upscaled (bilinear),
        /// in (0, 1]; 1 = one ray per pixel.
        double render_scale = 0.5;
        double exposure = 1.0;     ///< multiplies the scenario's exposure, > 0
        /// \brief Gains of the R, G, B channels on the linear radiance, before gamma (a camera's white balance;
        /// (1, 1, 1) is neutral), each finite and > 0.
        Eigen::Vector3d white_balance = Eigen::Vector3d::Ones();
        double noise_sigma = 1.5;  ///< Gaussian sensor noise [8-bit grey levels], >= 0

        /// \brief fx = fy for a horizontal field of view `degrees` over `width` [deg], in (0, 180).
        /// \throws InputError outside that range.
        void setHorizontalFieldOfView(double degrees);
        /// \brief Camera frame (OpenCV: z forward, x right, y down) -> vehicle frame: 1.9 m ahead of the rear
        /// axle, 1.6 m up, pitched 6 deg down. T_camera_lidar in drive.yaml follows from it and
        /// LidarOptions::T_vehicle_lidar.
        Eigen::Isometry3d T_vehicle_camera = defaultMount();

        /// \brief The default mount (see T_vehicle_camera).
        static Eigen::Isometry3d defaultMount();
        /// \brief Empty when valid, else what is wrong (names the field).
        std::string validate() const;
    };

    /// \brief The camera as trav-drive/1 describes it: principal point at the image centre, no distortion,
    /// T_camera_lidar = T_vehicle_camera^-1 T_vehicle_lidar, folder "camera_<name>".
    drive::CameraModel cameraModel(const CameraOptions &camera, const LidarOptions &lidar);

    /// \brief Renders the camera at `T_world_camera` (camera frame as OpenCV's): one ray per (downsampled)
    /// pixel, Lambert shading under the world's sun plus ambient, sky for misses, haze, exposure, white
    /// balance, sensor noise drawn from `seed`, gamma 2.2. \return a CV_8UC3 BGR image of width x height.
    /// \throws InputError for invalid options.
    cv::Mat renderCamera(const World &world, const Eigen::Isometry3d &T_world_camera, const CameraOptions &options,
                         std::uint64_t seed);
}  // namespace trav::sim
