#pragma once
/// \file
/// \brief The contents of a trav-drive/1 drive.yaml and one row of frames.csv
/// (see docs/DRIVE_FORMAT.md).

#include "trav/drive/CameraModel.h"
#include "trav/drive/PoseTrack.h"
#include "trav/drive/VehicleGeometry.h"

#include <Eigen/Geometry>

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace trav::drive
{
    /// \brief The only format drive.yaml's `format:` may name.
    constexpr const char *kDriveFormat = "trav-drive/1";

    /// \brief Cells per side of the standard BEV (ground truth and predictions).
    constexpr int kBevCells = 300;
    /// \brief Edge length of a standard BEV cell [m].
    constexpr double kBevResolution = 0.2;
    /// \brief Ground-truth value of a traversable cell.
    constexpr std::uint8_t kGtTraversable = 255;
    /// \brief Ground-truth value of a non-traversable cell.
    constexpr std::uint8_t kGtNonTraversable = 0;
    /// \brief Ground-truth value of an unknown cell (not scored).
    constexpr std::uint8_t kGtUnknown = 128;

    /// \brief The `lidar:` block.
    struct LidarSpec
    {
        std::string folder = "lidar";  ///< the sweeps' folder, relative to the drive
        /// \brief LiDAR frame -> vehicle frame (translation [m]).
        Eigen::Isometry3d T_vehicle_lidar = Eigen::Isometry3d::Identity();
    };

    /// \brief The optional `gt:` block: per-frame ground truth `<folder>/<stem>.png` in the standard BEV.
    struct GroundTruthSpec
    {
        std::string folder = "gt";  ///< relative to the drive
    };

    /// \brief The optional `point_labels:` block: per-point class ids `<folder>/<stem>.label`.
    struct PointLabelSpec
    {
        std::string folder = "gt_points";               ///< relative to the drive
        std::vector<std::uint16_t> traversable;         ///< class ids that are traversable
        std::vector<std::uint16_t> non_traversable;     ///< class ids that are not
        std::map<std::uint16_t, std::string> names;     ///< class id -> name
    };

    /// \brief A validated drive.yaml.
    struct DriveSpec
    {
        std::string name;         ///< required, non-empty
        VehicleGeometry vehicle;  ///< required
        LidarSpec lidar;          ///< required
        std::vector<CameraModel> cameras;       ///< zero or more, unique names
        std::string frames_file = "frames.csv";  ///< relative to the drive
        std::string poses_file = "poses.csv";    ///< relative to the drive
        double pose_max_gap = kDefaultPoseMaxGap;  ///< [s], >= 0
        std::optional<GroundTruthSpec> gt;
        std::optional<std::string> world_gt;  ///< a nav2 map_server YAML, relative to the drive
        std::optional<PointLabelSpec> point_labels;

        /// \brief The camera called `name`, or nullptr.
        const CameraModel *camera(const std::string &name) const;

        /// \brief Empty when valid, else what is wrong, naming the field as drive.yaml spells it
        /// (e.g. "vehicle.track_width: must be > 0"). Paths must be relative, without "..".
        std::string validate() const;
    };

    /// \brief One row of frames.csv: one LiDAR sweep and the images taken with it.
    struct Frame
    {
        std::string stamp_text;  ///< the stamp exactly as written (all digits) [s]
        double stamp = 0.0;      ///< the stamp as a number [s] (nearest double)
        std::string stem;        ///< the LiDAR file's name without its extension; names per-frame outputs
        std::string lidar_file;  ///< relative to the drive, e.g. "lidar/000104.bin"
        /// \brief Camera name -> image file (relative to the drive); cameras without an image are absent.
        std::map<std::string, std::string> camera_files;
    };
}  // namespace trav::drive
