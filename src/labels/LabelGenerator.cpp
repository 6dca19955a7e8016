#include "trav/labels/LabelGenerator.h"

#include "LabelValues.h"

#include "trav/core/Error.h"
#include "trav/io/AtomicFile.h"

#include <opencv2/imgcodecs.hpp>

#include <cmath>
#include <optional>
#include <utility>

namespace trav::labels
{
    namespace
    {
        cv::Mat maskedBy(const cv::Mat &mask, const cv::Mat &observed)
        {
            cv::Mat masked = cv::Mat::zeros(mask.size(), CV_8UC1);
            mask.copyTo(masked, observed);
            return masked;
        }

        std::size_t countValue(const cv::Mat &image, std::uint8_t value)
        {
            cv::Mat equal;
            cv::compare(image, cv::Scalar(value), equal, cv::CMP_EQ);
            return static_cast<std::size_t>(cv::countNonZero(equal));
        }

        /// The cells whose centre lies inside the body footprint (vehicle frame: x forward from the rear axle).
        cv::Mat bodyFootprintMask(const drive::VehicleGeometry &vehicle, const LabelGrid &grid)
        {
            cv::Mat mask = grid.makeImage(0);
            const double rear = -vehicle.rearOverhang(), front = vehicle.length - vehicle.rearOverhang();
            for (int row = 0; row < grid.cells(); ++row)
                for (int col = 0; col < grid.cells(); ++col)
                {
                    const Eigen::Vector2d centre = grid.cellCentre(BevCell{row, col});
                    if (centre.x() >= rear && centre.x() <= front && std::abs(centre.y()) <= 0.5 * vehicle.width)
                        mask.at<std::uint8_t>(row, col) = 255;
                }
            return mask;
        }

        const LabelGeneratorOptions &validated(const LabelGeneratorOptions &options)
        {
            throwIfInvalid(options, "label generator");
            return options;
        }
    }  // namespace

    std::string LabelGeneratorOptions::validate() const
    {
        if (std::string problem = wheels.validate(); !problem.empty())
            return "wheels." + problem;
        if (std::string problem = obstacles.validate(); !problem.empty())
            return "obstacles." + problem;
        return "";
    }

    cv::Mat combineLabels(const cv::Mat &traversable, const cv::Mat &non_traversable, std::size_t *conflicts)
    {
        if (traversable.size() != non_traversable.size() || traversable.type() != CV_8UC1 ||
            non_traversable.type() != CV_8UC1)
            throw InputError("combine labels: the traversable and non-traversable masks must be CV_8UC1 of one size");
        cv::Mat labels(traversable.size(), CV_8UC1, cv::Scalar(kLabelUnlabelled));
        std::size_t both = 0;
        for (int row = 0; row < labels.rows; ++row)
        {
            const auto *free = traversable.ptr<std::uint8_t>(row);
            const auto *blocked = non_traversable.ptr<std::uint8_t>(row);
            auto *out = labels.ptr<std::uint8_t>(row);
            for (int col = 0; col < labels.cols; ++col)
            {
                if (free[col] != 0 && blocked[col] != 0)
                    ++both;
                else if (free[col] != 0)
                    out[col] = kLabelTraversable;
                else if (blocked[col] != 0)
                    out[col] = kLabelNonTraversable;
            }
        }
        if (conflicts)
            *conflicts = both;
        return labels;
    }

    LabelGenerator::LabelGenerator(const drive::VehicleGeometry &vehicle, drive::PoseTrack poses,
                                   const Eigen::Isometry3d &T_vehicle_lidar, const LabelGeneratorOptions &options,
                                   const LabelGrid &grid)
        : options_(validated(options)), grid_(grid), poses_(std::move(poses)),
          own_footprint_(bodyFootprintMask(vehicle, grid)), sensor_origin_vehicle_(T_vehicle_lidar.translation()), wheels_(vehicle, options.wheels, grid),
          obstacles_(options.obstacles, grid)
    {
        if (!sensor_origin_vehicle_.allFinite())
            throw InputError("label generator: T_vehicle_lidar is not finite");
    }

    LabelGenerator LabelGenerator::forDrive(const drive::Drive &drive, const LabelGeneratorOptions &options)
    {
        return LabelGenerator(drive.spec().vehicle, drive.poses(), drive.spec().lidar.T_vehicle_lidar, options);
    }

    ObstacleLabels LabelGenerator::detectObstacles(bool has_pose, const Eigen::Isometry3d &T_odom_vehicle,
                                                   const std::vector<Eigen::Vector3f> &points_vehicle,
                                                   std::size_t &non_finite)
    {
        std::optional<ObstacleDetector> this_scan_only;
        if (!has_pose)
            this_scan_only.emplace(options_.obstacles, grid_);
        ObstacleDetector &detector = has_pose ? obstacles_ : *this_scan_only;
        const Eigen::Vector3d up_vehicle = T_odom_vehicle.linear().transpose() * Eigen::Vector3d::UnitZ();
        const ScanEvidence evidence = detector.analyse(points_vehicle, sensor_origin_vehicle_, up_vehicle);
        non_finite = evidence.skipped_non_finite;
        detector.integrate(evidence, points_vehicle, T_odom_vehicle, sensor_origin_vehicle_);
        return detector.confirm(evidence, T_odom_vehicle);
    }

    FrameLabels LabelGenerator::labelFrame(double stamp, const std::vector<Eigen::Vector3f> &points_vehicle,
                                           const cv::Mat &observed)
    {
        grid_.requireImage(observed, "label generator: observed mask");
        FrameLabels result;
        const WheelTrackLabels wheels = wheels_.label(poses_, stamp, observed);
        result.has_pose = wheels.has_pose;
        const Eigen::Isometry3d T_odom_vehicle = poses_.poseAt(stamp).value_or(Eigen::Isometry3d::Identity());
        const ObstacleLabels obstacles =
            detectObstacles(result.has_pose, T_odom_vehicle, points_vehicle, result.skipped_non_finite);
        cv::Mat blocked = options_.obstacles_only_where_observed ? maskedBy(obstacles.non_traversable, observed)
                                                                 : obstacles.non_traversable.clone();
        if (options_.clear_own_footprint)
            blocked.setTo(0, own_footprint_);
        result.labels = combineLabels(wheels.traversable, blocked, &result.conflicting_cells);
        result.traversable_cells = countValue(result.labels, kLabelTraversable);
        result.non_traversable_cells = countValue(result.labels, kLabelNonTraversable);
        return result;
    }

    std::vector<Eigen::Vector3f> pointsInVehicleFrame(const std::vector<Eigen::Vector3f> &points_lidar,
                                                      const Eigen::Isometry3d &T_vehicle_lidar)
    {
        const Eigen::Isometry3f T = T_vehicle_lidar.cast<float>();
        std::vector<Eigen::Vector3f> points;
        points.reserve(points_lidar.size());
        for (const Eigen::Vector3f &p : points_lidar)
            points.push_back(T * p);
        return points;
    }

    void labelDrive(const drive::Drive &drive, const ObservedMaskOf &observed_of, const FrameLabelsSink &sink,
                    const LabelGeneratorOptions &options)
    {
        if (!observed_of || !sink)
            throw InputError("label drive: the observed-mask function and the sink must be set");
        LabelGenerator generator = LabelGenerator::forDrive(drive, options);
        for (const drive::Frame &frame : drive.frames())
        {
            const drive::PointCloud sweep = drive.loadSweep(frame);
            const cv::Mat observed = observed_of(frame);
            if (const std::string problem = generator.grid().checkImage(observed, "observed mask"); !problem.empty())
                throw InputError(drive.folder() + ": frame " + frame.stem + ": " + problem);
            sink(frame, generator.labelFrame(frame.stamp, pointsInVehicleFrame(sweep.xyz, drive.spec().lidar.T_vehicle_lidar),
                                             observed));
        }
    }

    void writeLabelImage(const std::string &path, const cv::Mat &labels, const LabelGrid &grid)
    {
        grid.requireImage(labels, "label image '" + path + "'");
        if (const std::string problem = detail::firstInvalidLabel(labels); !problem.empty())
            throw InputError("label image '" + path + "': " + problem);
        io::writeFileAtomically(path, [&](const std::string &temp_path) {
            if (!cv::imwrite(temp_path, labels, {cv::IMWRITE_PNG_COMPRESSION, 3}))
                throw InputError("cannot write label image '" + path + "' (OpenCV imwrite failed)");
        });
    }
}  // namespace trav::labels
