#pragma once
/// \file
/// \brief Reading a recorded drive in the trav-drive/1 format (docs/DRIVE_FORMAT.md): drive.yaml,
/// frames.csv, poses.csv, and each frame's sweep, images, ground truth and point labels.

#include "trav/drive/DriveSpec.h"
#include "trav/drive/PointCloud.h"
#include "trav/drive/PoseTrack.h"

#include <opencv2/core.hpp>

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace trav::drive
{
    /// \brief An opened, validated drive. Per-frame files are read on demand (load*()).
    ///
    /// Every error is an InputError whose message names the file and the field or line, e.g.
    /// "<folder>/drive.yaml: vehicle.track_width: missing (required: a number)" or
    /// "<folder>/frames.csv: line 4: duplicate stamp 12.5: the same as the previous row (line 3)".
    /// Per-frame files are checked when they are loaded, not by open(). Const methods keep no state, so
    /// several threads may load frames of one Drive at once.
    class Drive
    {
    public:
        /// \brief Opens the drive in `folder`: reads and validates drive.yaml, frames.csv and poses.csv,
        /// and checks that the folders drive.yaml names (lidar, cameras, gt, point labels) and world_gt
        /// exist.
        ///
        /// drive.yaml: `format` must be exactly trav-drive/1; required and optional fields as in the spec;
        /// unknown fields are errors (they are usually typos); T_* are 16 numbers, last row 0 0 0 1,
        /// rotations re-orthonormalised (RigidTransform.h); K is 9 numbers [fx s cx 0 fy cy 0 0 1].
        /// frames.csv: header `stamp,lidar,camera_<name>...` with exactly the cameras of drive.yaml (any
        /// order); stamps decimal text, strictly increasing (compared digit by digit, not as doubles);
        /// the lidar cell is required and ends in .bin or .pcd; stems unique; camera cells may be empty;
        /// cells are not quoted (no commas in names). Blank lines are skipped.
        /// poses.csv: header exactly `stamp,T00,...,T23`; 13 numbers a row; stamps strictly increasing
        /// (as text and as doubles); rotations re-orthonormalised or rejected naming the line.
        /// \throws InputError as described.
        static Drive open(const std::string &folder);

        const std::string &folder() const
        {
            return folder_;
        }
        const DriveSpec &spec() const
        {
            return spec_;
        }
        const std::vector<Frame> &frames() const
        {
            return frames_;
        }
        /// \brief poses.csv with drive.yaml's pose_max_gap. A frame without a pose is not an error:
        /// `poses().poseAt(frame.stamp)` is std::nullopt.
        const PoseTrack &poses() const
        {
            return poses_;
        }
        /// \brief The path of a file given relative to the drive.
        std::string pathOf(const std::string &relative) const;
        /// \brief The world ground truth's map_server YAML (absolute or relative to the working folder),
        /// when drive.yaml names one.
        std::optional<std::string> worldGroundTruthPath() const;

        /// \brief The frame's sweep (.pcd: ascii, binary or binary_compressed, fields x y z required,
        /// intensity / ring / t when present, any numeric type; .bin: KITTI float32 x y z intensity),
        /// non-finite points skipped and counted, `source_index` filled. A PCD's VIEWPOINT is ignored.
        /// \throws InputError naming the file when it is missing, truncated or corrupt (a .bin whose size
        /// is not a multiple of 16 bytes, a PCD whose data is shorter than its header says).
        PointCloud loadSweep(const Frame &frame) const;

        /// \brief Checks every frame's files without decoding them, so that a command fails before it starts
        /// work, not at the frame that is broken: each sweep as sweepPointCount() does (present, size or
        /// header, declared points against the data), each camera image's header (a PNG / JPEG / TIFF / BMP /
        /// netpbm of the camera's width x height, within limits::kMaxImagePixels), each ground-truth image
        /// present in gt/ (kBevCells x kBevCells) and each point-label file present (4 bytes per point of its
        /// sweep).
        /// \throws InputError naming the first bad file.
        void requireFrameFiles() const;

        /// \brief The number of points in the frame's sweep file, finite or not, from its size (.bin) or
        /// header (.pcd). \throws InputError like loadSweep().
        std::size_t sweepPointCount(const Frame &frame) const;

        /// \brief The frame's image from `camera`, as 8-bit BGR (CV_8UC3) of the camera's size.
        /// \throws InputError when the drive has no such camera, the frame has no image from it (check
        /// `frame.camera_files.count(camera)` first), the file is missing or not an image, or its size is
        /// not the camera's width x height.
        cv::Mat loadImage(const Frame &frame, const std::string &camera) const;

        /// \brief `<gt folder>/<stem>.png`: kBevCells x kBevCells, CV_8UC1, values only 0, 128, 255.
        /// \throws InputError when drive.yaml has no `gt:`, the file is missing or unreadable, or its
        /// size, type or values are wrong.
        cv::Mat loadGroundTruth(const Frame &frame) const;

        /// \brief `<point_labels folder>/<stem>.label`: one uint32 per point of the sweep file in file
        /// order (lower 16 bits = class id), NaN points included: use selectBySourceIndex() with the
        /// loaded sweep to get the labels of its (finite) points.
        /// \throws InputError when drive.yaml has no `point_labels:`, the file is missing, its size is not a
        /// multiple of 4 bytes, or its count differs from sweepPointCount().
        std::vector<std::uint32_t> loadPointLabels(const Frame &frame) const;

    private:
        Drive(std::string folder, DriveSpec spec, std::vector<Frame> frames, PoseTrack poses);

        std::string folder_;
        DriveSpec spec_;
        std::vector<Frame> frames_;
        PoseTrack poses_;
    };

    /// \brief The class id of a SemanticKITTI label: its lower 16 bits.
    inline std::uint16_t classIdOf(std::uint32_t label)
    {
        return static_cast<std::uint16_t>(label & 0xFFFFu);
    }
}  // namespace trav::drive
