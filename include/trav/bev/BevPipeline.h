#pragma once
/// \file
/// \brief One drive run's BEV generation (the method paper's section III-A): colour each sweep from the
/// frame's cameras, fuse it with the interpolated pose, rasterise the vehicle-centred BEV.

#include "trav/bev/BevImage.h"
#include "trav/bev/BevOptions.h"
#include "trav/bev/Colouriser.h"
#include "trav/bev/SweepFuser.h"
#include "trav/bev/BevRasteriser.h"
#include "trav/drive/Drive.h"

#include <Eigen/Geometry>
#include <opencv2/core.hpp>

#include <map>
#include <optional>
#include <string>
#include <vector>

namespace trav::bev
{
    /// \brief Colouriser + SweepFuser + BevRasteriser for one drive; feed it the frames in stamp order.
    class BevPipeline
    {
    public:
        /// \brief For a drive's calibration (spec.lidar.T_vehicle_lidar, spec.cameras).
        /// \throws InputError when the options or a camera are invalid.
        explicit BevPipeline(const drive::DriveSpec &spec, const BevOptions &options = {});
        /// \brief For a sensor rig given directly (e.g. the simulator or a live vehicle).
        BevPipeline(const Eigen::Isometry3d &T_vehicle_lidar, std::vector<drive::CameraModel> cameras,
                    const BevOptions &options = {});

        /// \brief Loads the frame's sweep and images from `drive` and processes them with the pose
        /// drive.poses().poseAt(frame.stamp) (see the other process()). Fills info.timings.load_ms.
        /// \throws InputError when a file is missing or corrupt or an image has the wrong size (Drive's
        /// load*() checks), or when the frame names a camera this pipeline does not have.
        BevImage process(const drive::Drive &drive, const drive::Frame &frame);

        /// \brief Processes one frame given in memory: drops the points within options().min_range of the
        /// LiDAR, colours the rest, fuses them, rasterises the fused cloud over the grid.
        /// \param sweep_lidar the sweep in the LiDAR frame (may be empty)
        /// \param images camera name -> CV_8UC3 BGR image of that camera's size; missing cameras have no
        /// image this frame (none at all: geometry only, info.has_colour = false)
        /// \param T_odom_vehicle the vehicle's pose at the sweep, or std::nullopt: then nothing is fused
        /// and the BEV shows this sweep alone, voxelised like the fused cloud (info.has_pose = false)
        /// \param stamp [s] of the frame, or kNoStamp
        /// \throws InputError when an image names an unknown camera or has the wrong size or type.
        BevImage process(const drive::PointCloud &sweep_lidar, const std::map<std::string, cv::Mat> &images,
                         const std::optional<Eigen::Isometry3d> &T_odom_vehicle, double stamp = kNoStamp);

        const BevOptions &options() const
        {
            return options_;
        }
        const SweepFuser &fuser() const
        {
            return fuser_;
        }
        /// \brief Forgets the fused cloud (e.g. before a new drive).
        void reset()
        {
            fuser_.clear();
        }

    private:
        std::vector<cv::Mat> imagesInCameraOrder(const std::map<std::string, cv::Mat> &images) const;
        void keepPointsInRange(const drive::PointCloud &sweep_lidar);
        void sweepAloneInVehicleFrame();

        BevOptions options_;
        Eigen::Isometry3d T_vehicle_lidar_;
        Colouriser colouriser_;
        SweepFuser fuser_;
        std::optional<SweepFuser> unfused_;  ///< voxelises the sweeps of frames without a pose
        BevRasteriser rasteriser_;
        std::vector<Eigen::Vector3f> points_;  ///< scratch: the sweep's points beyond min_range
        std::vector<PointColour> colours_;     ///< scratch: their colours
        ColouredCloud bev_points_;          ///< scratch: what is rasterised
    };
}  // namespace trav::bev
