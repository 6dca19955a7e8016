#pragma once
/// \file
/// \brief Self-supervised BEV labels (the method paper, section III-B): traversable under the wheels,
/// non-traversable where the LiDAR obstacle detector is sure, the rest unlabelled.

#include "trav/drive/Drive.h"
#include "trav/drive/PoseTrack.h"
#include "trav/drive/VehicleGeometry.h"
#include "trav/labels/LabelGrid.h"
#include "trav/labels/ObstacleDetector.h"
#include "trav/labels/WheelTrackLabeller.h"

#include <Eigen/Geometry>
#include <opencv2/core.hpp>

#include <cstddef>
#include <functional>
#include <string>
#include <vector>

namespace trav::labels
{
    /// \brief Options of LabelGenerator.
    struct LabelGeneratorOptions
    {
        WheelTrackOptions wheels;
        ObstacleOptions obstacles;
        /// \brief Label obstacles only in observed cells, like wheel tracks (the labels train a network on
        /// the BEV, which has nothing elsewhere). false: obstacles wherever the LiDAR is sure.
        bool obstacles_only_where_observed = true;
        /// \brief No obstacle labels inside the vehicle's own body footprint at the frame's pose: the
        /// vehicle stands there, so returns from it are its own body (RELLIS-3D's LiDAR sees the vehicle's
        /// roof rack and bumper), never terrain it cannot drive.
        bool clear_own_footprint = true;

        /// \brief Empty when valid, else what is wrong, naming the option (e.g. "wheels.sample_step: ...").
        std::string validate() const;
    };

    /// \brief The labels of one frame and how they came about.
    struct FrameLabels
    {
        /// \brief grid-sized CV_8UC1: 255 traversable, 0 non-traversable, 128 unlabelled.
        cv::Mat labels;
        /// \brief false: the pose track has no pose at the frame's stamp: no traversable labels, and the
        /// obstacles come from this scan alone (it cannot be placed in the accumulated map).
        bool has_pose = false;
        std::size_t traversable_cells = 0;
        std::size_t non_traversable_cells = 0;
        /// \brief Cells both a wheel track and the obstacle detector claimed: left unlabelled.
        std::size_t conflicting_cells = 0;
        std::size_t skipped_non_finite = 0;  ///< NaN / inf points of the scan, skipped
    };

    /// \brief Combines the two sources: 255 where only `traversable` is set, 0 where only
    /// `non_traversable` is set, 128 elsewhere. A cell claimed by both is a contradiction (a wheel drove
    /// where an obstacle was seen: a moving object, odometry drift, or a bush the vehicle pushed through);
    /// neither claim is sure, so it stays unlabelled (128), the conservative choice.
    /// \param traversable, non_traversable same-sized CV_8UC1 masks (non-zero = claimed)
    /// \param conflicts when not null, receives the number of cells claimed by both
    /// \throws InputError when the masks differ in size or type.
    cv::Mat combineLabels(const cv::Mat &traversable, const cv::Mat &non_traversable,
                          std::size_t *conflicts = nullptr);

    /// \brief Labels the frames of a drive one after another.
    ///
    /// Feed the frames in time order: each labelFrame() adds its scan to the obstacle map (so obstacles
    /// are confirmed by the frames up to and including the current one), and draws the wheel tracks of
    /// past and future poses (the whole pose track is known offline).
    class LabelGenerator
    {
    public:
        /// \param poses T_odom_vehicle over time \param T_vehicle_lidar the LiDAR's mounting (its translation
        /// is the ray origin)
        /// \throws InputError when the vehicle or the options are invalid.
        LabelGenerator(const drive::VehicleGeometry &vehicle, drive::PoseTrack poses,
                       const Eigen::Isometry3d &T_vehicle_lidar, const LabelGeneratorOptions &options = {},
                       const LabelGrid &grid = LabelGrid());

        /// \brief The generator of a drive's vehicle, poses and LiDAR mounting.
        static LabelGenerator forDrive(const drive::Drive &drive, const LabelGeneratorOptions &options = {});

        /// \brief The labels of the frame at `stamp` [s].
        /// \param points_vehicle its scan in the vehicle frame [m] (NaN / inf points skipped and counted)
        /// \param observed grid-sized CV_8UC1, non-zero where the BEV observed the cell
        /// \throws InputError when `observed` is not a grid-sized CV_8UC1 image.
        FrameLabels labelFrame(double stamp, const std::vector<Eigen::Vector3f> &points_vehicle,
                               const cv::Mat &observed);

        /// \brief labelFrame()'s label image.
        cv::Mat labels(double stamp, const std::vector<Eigen::Vector3f> &points_vehicle, const cv::Mat &observed)
        {
            return labelFrame(stamp, points_vehicle, observed).labels;
        }

        const LabelGrid &grid() const
        {
            return grid_;
        }

    private:
        ObstacleLabels detectObstacles(bool has_pose, const Eigen::Isometry3d &T_odom_vehicle,
                                       const std::vector<Eigen::Vector3f> &points_vehicle, std::size_t &non_finite);

        LabelGeneratorOptions options_;
        LabelGrid grid_;
        drive::PoseTrack poses_;
        cv::Mat own_footprint_;  ///< grid-sized CV_8UC1, 255 inside the vehicle's body footprint
        Eigen::Vector3d sensor_origin_vehicle_;
        WheelTrackLabeller wheels_;
        ObstacleDetector obstacles_;
    };

    /// \brief A sweep in the vehicle frame: T_vehicle_lidar * p for every point [m].
    std::vector<Eigen::Vector3f> pointsInVehicleFrame(const std::vector<Eigen::Vector3f> &points_lidar,
                                                      const Eigen::Isometry3d &T_vehicle_lidar);

    /// \brief The observed mask of a frame (grid-sized CV_8UC1, non-zero = observed), e.g. from the BEV.
    using ObservedMaskOf = std::function<cv::Mat(const drive::Frame &frame)>;
    /// \brief Receives each frame's labels.
    using FrameLabelsSink = std::function<void(const drive::Frame &frame, const FrameLabels &labels)>;

    /// \brief Labels every frame of a drive in order: loads its sweep, asks `observed_of` for its mask and
    /// hands the labels to `sink`. \throws InputError from loading or from a wrong mask (naming the frame).
    void labelDrive(const drive::Drive &drive, const ObservedMaskOf &observed_of, const FrameLabelsSink &sink,
                    const LabelGeneratorOptions &options = {});

    /// \brief Writes a label image as an 8-bit PNG, atomically (trav::io::writeFileAtomically).
    /// \throws InputError when `labels` is not a grid-sized CV_8UC1 image of 0 / 128 / 255 only, or the file
    /// cannot be written (naming the path).
    void writeLabelImage(const std::string &path, const cv::Mat &labels, const LabelGrid &grid = LabelGrid());
}  // namespace trav::labels
