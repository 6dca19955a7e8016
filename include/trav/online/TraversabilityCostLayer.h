#pragma once
/// \file
/// \brief The live traversability cost layer (the method paper, section III-D): per frame, fuse the sweep
/// into the BEV, run the network, feed the features under the wheels of the current and past poses to the
/// prototype queue, score every pixel by its similarity to the queue, override sure LiDAR obstacles, and
/// publish the result as an odom-frame map for the planners.

#include "trav/bev/BevOptions.h"
#include "trav/bev/BevPipeline.h"
#include "trav/core/TraversabilityMap.h"
#include "trav/drive/Drive.h"
#include "trav/drive/DriveSpec.h"
#include "trav/drive/PointCloud.h"
#include "trav/eval/Calibration.h"
#include "trav/labels/ObstacleDetector.h"
#include "trav/labels/WheelTrackLabeller.h"
#include "trav/learning/TraversabilityModel.h"
#include "trav/online/OdomMapProjection.h"
#include "trav/online/PrototypeBank.h"
#include "trav/online/SimilarityMapping.h"

#include <Eigen/Geometry>
#include <opencv2/core.hpp>

#include <cstddef>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <random>
#include <string>
#include <vector>

namespace trav::online
{
    /// \brief Everything the cost layer does, with the paper's values.
    struct CostLayerOptions
    {
        bev::BevOptions bev;
        // The prototype queue's options are the bank's own (PrototypeBank::options()): the layer takes the bank.
        /// \brief Similarity -> T (linear by default; `trav run --similarity-mapping model` uses the model's fit).
        SimilarityMapping mapping;
        /// \brief Applied to T after `mapping` (before the obstacle override) when set: a calibration fitted on
        /// an earlier run's self-supervised labels (`trav calibrate`, eval::fitIsotonicCalibration).
        std::optional<eval::IsotonicCalibration> calibration;
        /// \brief Wheel tracks of the current and past poses only (future_* are forced to 0: this runs live).
        labels::WheelTrackOptions wheels;
        /// \brief The most wheel-track pixels fed to the prototype queue per frame (a random subset,
        /// seeded), > 0: bounds the per-frame cost.
        std::size_t max_wheel_samples = 256;
        unsigned seed = 1;  ///< for the subset above
        /// \brief Wheel-track cells feed the queue only where the BEV is observed this far all around them [m],
        /// >= 0 (floored to whole cells). The network's features near the edge of the observed region mix in the
        /// zero input of unobserved cells, so samples there open prototypes of "half-seen ground" that then score
        /// sparsely seen vegetation as traversable (measured on the material-switch drive, docs/BENCHMARKS.md,
        /// "Online adaptation": mean T of tall grass after the switch 0.64 with no margin, 0.21 / 0.18 with
        /// 0.2 / 0.6 m).
        double wheel_sample_margin = 0.4;
        /// \brief Sure LiDAR obstacles of the current frame override T to 0 (and mark the map lethal).
        bool obstacle_override = true;
        /// \brief Run the obstacle detector on its own thread while the BEV, the network and the queue run on
        /// the caller's (they are independent until the override); false: in sequence, on the caller's thread.
        bool concurrent_obstacles = true;
        labels::ObstacleOptions obstacles;
        OdomMapOptions map;
        /// \brief Poses kept for the wheel tracks [s] beyond wheels.past_seconds (older ones are dropped).
        double pose_history_margin = 1.0;
        std::string validate() const;
    };

    /// \brief One frame as a vehicle delivers it.
    struct LiveFrame
    {
        double stamp = 0.0;                            ///< [s]
        drive::PointCloud sweep;                       ///< in the LiDAR frame; may be empty
        std::map<std::string, cv::Mat> images;         ///< camera name -> BGR image; cameras may be missing
        std::optional<Eigen::Isometry3d> T_odom_vehicle;  ///< the pose at `stamp`, if odometry has one
    };

    /// \brief Frame `frame` of a recorded drive as the vehicle delivered it (replay): its sweep, its camera
    /// images and the drive's odometry pose at its stamp (none in a gap of the pose track).
    /// \throws InputError naming the file when the sweep or an image is missing or corrupt.
    LiveFrame liveFrameFromDrive(const drive::Drive &drive, const drive::Frame &frame);

    /// \brief Wall-clock time of each stage of update() [ms].
    struct CostLayerTimings
    {
        double bev_ms = 0.0;           ///< colour + fuse + rasterise
        double inference_ms = 0.0;     ///< the network
        double prototypes_ms = 0.0;    ///< wheel tracks + sampling + CRP update
        double traversability_ms = 0.0;  ///< similarity to the queue + mapping
        double obstacles_ms = 0.0;     ///< the LiDAR obstacle detector (concurrent: on its own thread)
        double obstacles_wait_ms = 0.0;  ///< the caller's wait for it after the queue (0 when it was done)
        double publish_ms = 0.0;       ///< projection to the odom map + publication
        double total_ms = 0.0;
    };

    /// \brief What update() did, and the frame's traversability in the BEV layout.
    struct CostLayerFrame
    {
        cv::Mat bev_rgb;         ///< CV_8UC3 BEV layout: the BEV's colour (for pictures)
        cv::Mat traversability;  ///< CV_32F BEV layout: T in [0, 1] where `known`, 0 elsewhere
        cv::Mat observed;        ///< CV_8UC1: 255 where the BEV observed the ground
        /// \brief CV_8UC1: 255 where T is defined, what the published map marks observed: every observed cell
        /// once the queue holds a supported prototype (PrototypeBankOptions::min_support); before that (the
        /// vehicle has not yet driven on enough observed ground, so the layer knows no traversable terrain)
        /// only the sure obstacles, at T = 0, and the rest is unknown.
        cv::Mat known;
        cv::Mat lethal;          ///< CV_8UC1: 255 where a sure obstacle overrode T
        cv::Mat wheel_cells;     ///< CV_8UC1: 255 under the wheel tracks used this frame
        std::size_t prototypes = 0;     ///< queue size after the update
        PrototypeUpdate update;         ///< what the queue did
        bool has_pose = false;
        bool has_points = false;
        bool has_colour = false;
        bool published = false;         ///< a map was published (needs a pose)
        std::vector<std::string> notes;  ///< why something was skipped ("no pose: ...")
        CostLayerTimings timings;
    };

    /// \brief Where maps go: e.g. `[&](auto map, double stamp) { layer.publish(map, stamp); }` with a
    /// trav::plugin::CostLayer, whose snapshots the planners' objective and validity checker read.
    using MapPublisher = std::function<void(std::shared_ptr<const TraversabilityMap> map, double stamp)>;

    /// \brief The live pipeline of one vehicle. update() is called from one thread (it may be another
    /// thread than the planners': they only see published, immutable snapshots).
    class TraversabilityCostLayer
    {
    public:
        /// \param rig the vehicle, LiDAR mounting and cameras (a drive's drive.yaml, or a live vehicle's)
        /// \param bank the prototype queue to start from (empty for a fresh drive; a saved bank to continue)
        /// \throws InputError for invalid options, a model whose BEV does not match options.bev, or a bank of
        /// another feature dimension.
        TraversabilityCostLayer(const drive::DriveSpec &rig, learning::TraversabilityModel model,
                                const CostLayerOptions &options, PrototypeBank bank, MapPublisher publish = {});

        /// \brief Processes one frame (see the file comment). A frame without a pose is rasterised alone and
        /// scored, but neither updates the queue nor publishes; one without points or images is handled
        /// (nothing observed / no colour) and noted.
        /// \throws InputError when an image has the wrong size or names an unknown camera.
        CostLayerFrame update(const LiveFrame &frame);

        const PrototypeBank &prototypes() const
        {
            return bank_;
        }
        const CostLayerOptions &options() const
        {
            return options_;
        }

    private:
        /// \brief `observed` without the cells within options_.wheel_sample_margin of an unobserved cell.
        cv::Mat sampleableGround(const cv::Mat &observed) const;
        at::Tensor sampleWheelFeatures(const at::Tensor &pixels, const cv::Mat &wheel_cells);
        void rememberPose(double stamp, const Eigen::Isometry3d &T_odom_vehicle);

        CostLayerOptions options_;
        drive::VehicleGeometry vehicle_;
        Eigen::Isometry3d T_vehicle_lidar_;
        bev::BevPipeline pipeline_;
        learning::TraversabilityModel model_;
        PrototypeBank bank_;
        labels::WheelTrackLabeller wheels_;
        labels::ObstacleDetector obstacles_;
        MapPublisher publish_;
        std::vector<double> history_stamps_;
        std::vector<Eigen::Isometry3d> history_poses_;
        std::mt19937 random_;
    };
}  // namespace trav::online
