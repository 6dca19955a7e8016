#include "trav/online/TraversabilityCostLayer.h"

#include "trav/bev/BevImage.h"
#include "trav/core/Error.h"
#include "trav/drive/PoseTrack.h"
#include "trav/labels/LabelGenerator.h"
#include "trav/labels/LabelGrid.h"

#include <ATen/ATen.h>
#include <c10/core/InferenceMode.h>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <future>
#include <numeric>

namespace trav::online
{
    namespace
    {
        using Clock = std::chrono::steady_clock;

        double millisecondsSince(Clock::time_point start)
        {
            return std::chrono::duration<double, std::milli>(Clock::now() - start).count();
        }

        labels::WheelTrackOptions pastOnly(labels::WheelTrackOptions wheels)
        {
            wheels.future_seconds = 0.0;
            wheels.future_distance = 0.0;
            return wheels;
        }

        const CostLayerOptions &validated(const CostLayerOptions &options)
        {
            throwIfInvalid(options, "cost layer");
            return options;
        }

        bev::BevChannels bevChannelsOf(learning::InputChannels channels)
        {
            return channels == learning::InputChannels::Rgb ? bev::BevChannels::Rgb : bev::BevChannels::RgbAndGeometry;
        }

        /// The BEV as the network's [C, H, W] input, exactly as training read it (bev::toNetworkInput).
        at::Tensor networkInput(const bev::BevImage &image, learning::InputChannels channels)
        {
            bev::BevTensor tensor = bev::toNetworkInput(image, bevChannelsOf(channels));
            return at::from_blob(tensor.values.data(), {tensor.channels, tensor.rows, tensor.cols}, at::kFloat).clone();
        }
    }  // namespace

    std::string CostLayerOptions::validate() const
    {
        if (std::string problem = bev.validate(); !problem.empty())
            return "bev." + problem;
        if (bev.rows != bev.cols)
            return "bev: the wheel tracks and obstacles need a square BEV";
        if (std::string problem = mapping.validate(); !problem.empty())
            return problem;
        if (std::string problem = wheels.validate(); !problem.empty())
            return "wheels." + problem;
        if (!(wheel_sample_margin >= 0.0 && wheel_sample_margin <= bev.rows * bev.resolution))
            return "wheel_sample_margin: must be in [0, the BEV's extent " + std::to_string(bev.rows * bev.resolution) +
                   "] [m] (got " + std::to_string(wheel_sample_margin) + ")";
        if (max_wheel_samples == 0)
            return "max_wheel_samples: must be > 0";
        if (std::string problem = obstacles.validate(); !problem.empty())
            return "obstacles." + problem;
        if (std::string problem = map.validate(); !problem.empty())
            return "map." + problem;
        if (!(pose_history_margin >= 0.0))
            return "pose_history_margin: must be >= 0 [s]";
        return {};
    }

    LiveFrame liveFrameFromDrive(const drive::Drive &drive, const drive::Frame &frame)
    {
        LiveFrame live;
        live.stamp = frame.stamp;
        live.sweep = drive.loadSweep(frame);
        for (const auto &[camera, path] : frame.camera_files)
            live.images.emplace(camera, drive.loadImage(frame, camera));
        live.T_odom_vehicle = drive.poses().poseAt(frame.stamp);
        return live;
    }

    TraversabilityCostLayer::TraversabilityCostLayer(const drive::DriveSpec &rig, learning::TraversabilityModel model,
                                                     const CostLayerOptions &options, PrototypeBank bank,
                                                     MapPublisher publish)
        : options_(validated(options)), vehicle_(rig.vehicle), T_vehicle_lidar_(rig.lidar.T_vehicle_lidar),
          pipeline_(rig, options.bev), model_(std::move(model)), bank_(std::move(bank)),
          wheels_(rig.vehicle, pastOnly(options.wheels), labels::LabelGrid(options.bev.rows, options.bev.resolution)),
          obstacles_(options.obstacles, labels::LabelGrid(options.bev.rows, options.bev.resolution)),
          publish_(std::move(publish)), random_(options.seed)
    {
        model_.requireBev(options.bev.rows, options.bev.cols, options.bev.resolution, model_.config().channels);
        if (bank_.dimension() != model_.config().feature_dim)
            throw InputError("cost layer: the prototype bank has " + std::to_string(bank_.dimension()) +
                             "-dimensional prototypes, the model " + std::to_string(model_.config().feature_dim) +
                             "-dimensional features");
        // One pass on an empty BEV: the backends pick and build their kernels on the first call (hundreds of
        // ms), which belongs to start-up, not to the first frame.
        const c10::InferenceMode inference;
        const learning::NetworkConfig &config = model_.config();
        model_.features(at::zeros({config.inputChannels(), config.bev_rows, config.bev_cols}));
    }

    void TraversabilityCostLayer::rememberPose(double stamp, const Eigen::Isometry3d &T_odom_vehicle)
    {
        if (!history_stamps_.empty() && stamp <= history_stamps_.back())
            return;  // a repeated or older stamp adds nothing to the past track
        history_stamps_.push_back(stamp);
        history_poses_.push_back(T_odom_vehicle);
        const double oldest = stamp - options_.wheels.past_seconds - options_.pose_history_margin;
        const auto keep = std::lower_bound(history_stamps_.begin(), history_stamps_.end(), oldest);
        const auto dropped = keep - history_stamps_.begin();
        history_stamps_.erase(history_stamps_.begin(), keep);
        history_poses_.erase(history_poses_.begin(), history_poses_.begin() + dropped);
    }

    cv::Mat TraversabilityCostLayer::sampleableGround(const cv::Mat &observed) const
    {
        const int margin = static_cast<int>(std::floor(options_.wheel_sample_margin / options_.bev.resolution + 1e-9));
        if (margin == 0)
            return observed;
        // A cell within `margin` of an unobserved one (or of the BEV's edge) is left out.
        cv::Mat inner;
        const int size = 2 * margin + 1;
        cv::erode(observed, inner, cv::Mat::ones(size, size, CV_8UC1), cv::Point(-1, -1), 1, cv::BORDER_CONSTANT,
                  cv::Scalar(0));
        return inner;
    }

    at::Tensor TraversabilityCostLayer::sampleWheelFeatures(const at::Tensor &pixels, const cv::Mat &wheel_cells)
    {
        std::vector<std::int64_t> indices;
        for (int row = 0; row < wheel_cells.rows; ++row)
        {
            const auto *cell = wheel_cells.ptr<std::uint8_t>(row);
            for (int col = 0; col < wheel_cells.cols; ++col)
                if (cell[col] != 0)
                    indices.push_back(static_cast<std::int64_t>(row) * wheel_cells.cols + col);
        }
        if (indices.size() > options_.max_wheel_samples)
        {
            std::shuffle(indices.begin(), indices.end(), random_);
            indices.resize(options_.max_wheel_samples);
            std::sort(indices.begin(), indices.end());  // feed the CRP in image order, as drawn
        }
        const at::Tensor index = at::tensor(indices, at::kLong).to(pixels.device());
        return pixels.index_select(0, index);
    }

    CostLayerFrame TraversabilityCostLayer::update(const LiveFrame &frame)
    {
        const Clock::time_point start = Clock::now();
        CostLayerFrame result;
        result.has_pose = frame.T_odom_vehicle.has_value();
        result.has_points = !frame.sweep.xyz.empty();

        // The LiDAR obstacle detector needs only the sweep and the pose: it runs on its own thread beside the
        // BEV and the network (its detector is touched by that thread alone until get()).
        std::future<cv::Mat> sure_obstacles;
        if (options_.obstacle_override && result.has_points && frame.T_odom_vehicle)
        {
            // `result` outlives the future (declared before it: the future's destructor waits for the task).
            sure_obstacles = std::async(
                options_.concurrent_obstacles ? std::launch::async : std::launch::deferred,
                [this, &result, sweep = &frame.sweep, pose = *frame.T_odom_vehicle] {
                    const Clock::time_point begin = Clock::now();
                    const std::vector<Eigen::Vector3f> points = labels::pointsInVehicleFrame(sweep->xyz, T_vehicle_lidar_);
                    cv::Mat mask = obstacles_.addScan(points, pose, T_vehicle_lidar_.translation()).non_traversable;
                    result.timings.obstacles_ms = millisecondsSince(begin);
                    return mask;
                });
        }

        // Section III-A: the BEV of the fused sweeps.
        Clock::time_point stage = Clock::now();
        const bev::BevImage image = pipeline_.process(frame.sweep, frame.images, frame.T_odom_vehicle, frame.stamp);
        result.observed = image.observed.clone();
        result.bev_rgb = image.rgb.clone();
        result.has_colour = image.info.has_colour;
        if (!result.has_points)
            result.notes.push_back("no points: nothing observed this frame");
        if (frame.images.empty())
            result.notes.push_back("no camera image: the BEV has the colour of earlier frames only");
        result.timings.bev_ms = millisecondsSince(stage);

        // Section III-C: per-pixel features [H W, D].
        stage = Clock::now();
        const c10::InferenceMode inference;
        const at::Tensor features = model_.features(networkInput(image, model_.config().channels));
        const std::int64_t dimension = features.size(0);
        // [H W, D] as a view of the [D, H, W] output: the similarity kernel reads that layout in place.
        const at::Tensor pixels = features.reshape({dimension, -1}).t();
        result.timings.inference_ms = millisecondsSince(stage);

        // Section III-D: the queue learns from what the wheels touch now and touched before.
        stage = Clock::now();
        result.wheel_cells = cv::Mat::zeros(image.observed.size(), CV_8UC1);
        if (frame.T_odom_vehicle)
        {
            rememberPose(frame.stamp, *frame.T_odom_vehicle);
            const drive::PoseTrack past(history_stamps_, history_poses_);
            result.wheel_cells = wheels_.label(past, frame.stamp, sampleableGround(image.observed)).traversable;
            if (cv::countNonZero(result.wheel_cells) > 0)
                result.update = bank_.observe(sampleWheelFeatures(pixels, result.wheel_cells));
        }
        else
            result.notes.push_back("no pose: the prototype queue is not updated and no map is published");
        result.prototypes = bank_.size();
        result.timings.prototypes_ms = millisecondsSince(stage);

        // T: similarity to the queue, mapped to [0, 1]; unobserved cells 0 (and unknown in the map). Until a
        // prototype has its support nothing is known to be traversable: the cells stay unknown, not 0 (lethal).
        stage = Clock::now();
        result.traversability = cv::Mat::zeros(image.observed.size(), CV_32F);
        const bool knows_terrain = bank_.hasSupportedPrototype();
        if (knows_terrain)
        {
            const at::Tensor similarity = bank_.similarity(pixels).to(at::kCPU, at::kFloat).contiguous();
            const float *s = similarity.data_ptr<float>();
            for (int row = 0; row < image.observed.rows; ++row)
            {
                const auto *seen = image.observed.ptr<std::uint8_t>(row);
                auto *t = result.traversability.ptr<float>(row);
                for (int col = 0; col < image.observed.cols; ++col)
                    if (seen[col] != 0)
                    {
                        t[col] = options_.mapping(s[static_cast<std::size_t>(row) * image.observed.cols + col]);
                        if (options_.calibration)
                            t[col] = (*options_.calibration)(t[col]);
                    }
            }
        }
        else
            result.notes.push_back("no supported prototype yet: observed cells are unknown (sure obstacles excepted) "
                                   "until the wheels have touched enough observed ground");
        result.timings.traversability_ms = millisecondsSince(stage);

        // Sure obstacles of this frame win over similarity (only with a pose: the detector accumulates its
        // occupancy map in the odom frame).
        result.lethal = cv::Mat::zeros(image.observed.size(), CV_8UC1);
        if (sure_obstacles.valid())
        {
            stage = Clock::now();
            const cv::Mat obstacles = sure_obstacles.get();  // rethrows what the detector threw
            result.timings.obstacles_wait_ms = millisecondsSince(stage);
            // Every sure obstacle, also where the fused BEV has no return (the detector keeps its own occupancy
            // map): masked by the BEV, such a cell would be unknown, which a planner may cross at a cost.
            obstacles.copyTo(result.lethal);
            result.traversability.setTo(0.0F, result.lethal);
        }
        result.known = !knows_terrain ? result.lethal.clone() : (result.observed | result.lethal);

        stage = Clock::now();
        if (frame.T_odom_vehicle && publish_)
        {
            auto map = std::make_shared<const TraversabilityMap>(projectToOdom(
                result.traversability, result.known, result.lethal, image.geometry, *frame.T_odom_vehicle,
                options_.map));
            publish_(std::move(map), frame.stamp);
            result.published = true;
        }
        result.timings.publish_ms = millisecondsSince(stage);
        result.timings.total_ms = millisecondsSince(start);
        return result;
    }
}  // namespace trav::online
