#include "trav/bev/BevPipeline.h"

#include "trav/core/Error.h"

#include <algorithm>
#include <chrono>

namespace trav::bev
{
    namespace
    {
        using Clock = std::chrono::steady_clock;

        double millisecondsSince(Clock::time_point start)
        {
            return std::chrono::duration<double, std::milli>(Clock::now() - start).count();
        }
    }  // namespace

    BevPipeline::BevPipeline(const drive::DriveSpec &spec, const BevOptions &options)
        : BevPipeline(spec.lidar.T_vehicle_lidar, spec.cameras, options)
    {
    }

    BevPipeline::BevPipeline(const Eigen::Isometry3d &T_vehicle_lidar, std::vector<drive::CameraModel> cameras,
                             const BevOptions &options)
        : options_(options),
          T_vehicle_lidar_(T_vehicle_lidar),
          colouriser_(std::move(cameras), options),
          fuser_(options),
          rasteriser_(options)
    {
    }

    BevImage BevPipeline::process(const drive::Drive &drive, const drive::Frame &frame)
    {
        const Clock::time_point start = Clock::now();
        const drive::PointCloud sweep = drive.loadSweep(frame);
        std::map<std::string, cv::Mat> images;
        for (const auto &[camera, file] : frame.camera_files)
            images[camera] = drive.loadImage(frame, camera);
        const double load_ms = millisecondsSince(start);
        BevImage bev = process(sweep, images, drive.poses().poseAt(frame.stamp), frame.stamp);
        bev.info.timings.load_ms = load_ms;
        return bev;
    }

    BevImage BevPipeline::process(const drive::PointCloud &sweep_lidar, const std::map<std::string, cv::Mat> &images,
                                  const std::optional<Eigen::Isometry3d> &T_odom_vehicle, double stamp)
    {
        const std::vector<cv::Mat> ordered = imagesInCameraOrder(images);
        Clock::time_point start = Clock::now();
        keepPointsInRange(sweep_lidar);
        const ColourStats colour = colouriser_.colourise(points_, ordered, colours_);
        const double colourise_ms = millisecondsSince(start);

        start = Clock::now();
        if (T_odom_vehicle)
        {
            fuser_.add(points_, colours_, *T_odom_vehicle, T_vehicle_lidar_, stamp);
            fuser_.inVehicleFrame(*T_odom_vehicle, bev_points_, &rasteriser_.geometry());
        }
        else
            sweepAloneInVehicleFrame();
        const double fuse_ms = millisecondsSince(start);

        start = Clock::now();
        BevImage bev = rasteriser_.rasterise(bev_points_);
        bev.info.timings.rasterise_ms = millisecondsSince(start);
        bev.info.timings.colourise_ms = colourise_ms;
        bev.info.timings.fuse_ms = fuse_ms;
        bev.info.has_pose = T_odom_vehicle.has_value();
        bev.info.cameras_used = colour.cameras_used;
        bev.info.has_colour = colour.coloured > 0;
        bev.info.sweep_points = sweep_lidar.size();
        bev.info.in_range_points = points_.size();
        bev.info.coloured_points = colour.coloured;
        bev.info.hidden_points = colour.hidden;
        return bev;
    }

    std::vector<cv::Mat> BevPipeline::imagesInCameraOrder(const std::map<std::string, cv::Mat> &images) const
    {
        const std::vector<drive::CameraModel> &cameras = colouriser_.cameras();
        std::vector<cv::Mat> ordered(cameras.size());
        std::size_t matched = 0;
        for (std::size_t k = 0; k < cameras.size(); ++k)
        {
            const auto it = images.find(cameras[k].name);
            if (it == images.end())
                continue;
            ordered[k] = it->second;
            ++matched;
        }
        if (matched == images.size())
            return ordered;
        for (const auto &entry : images)
        {
            const bool known = std::any_of(cameras.begin(), cameras.end(),
                                           [&](const drive::CameraModel &c) { return c.name == entry.first; });
            if (!known)
                throw InputError("BEV pipeline: image of unknown camera '" + entry.first + "'");
        }
        return ordered;
    }

    void BevPipeline::keepPointsInRange(const drive::PointCloud &sweep_lidar)
    {
        const auto min_range2 = static_cast<float>(options_.min_range * options_.min_range);
        points_.clear();
        for (const Eigen::Vector3f &p : sweep_lidar.xyz)
            if (p.squaredNorm() >= min_range2)
                points_.push_back(p);
    }

    void BevPipeline::sweepAloneInVehicleFrame()
    {
        if (!unfused_)
        {
            BevOptions single = options_;
            single.max_age_sweeps = 1;
            single.max_age_s = 0.0;
            unfused_.emplace(single);
        }
        const Eigen::Isometry3d vehicle_at_origin = Eigen::Isometry3d::Identity();
        unfused_->add(points_, colours_, vehicle_at_origin, T_vehicle_lidar_);
        unfused_->inVehicleFrame(vehicle_at_origin, bev_points_, &rasteriser_.geometry());
    }
}  // namespace trav::bev
