#pragma once
/// \file
/// \brief A conservative LiDAR obstacle detector for non-traversable labels: positive obstacles by height
/// above a slope-aware local ground, confirmed by an occupancy map (OctoMap) accumulated over frames.
/// Precision matters far more than recall: a cell is labelled only where the evidence is sure.

#include "trav/labels/GroundSurface.h"
#include "trav/labels/LabelGrid.h"

#include <Eigen/Geometry>
#include <opencv2/core.hpp>

#include <cstddef>
#include <memory>
#include <string>
#include <vector>

namespace trav::labels
{
    /// \brief Options of ObstacleDetector.
    struct ObstacleOptions
    {
        GroundOptions ground;  ///< the per-scan ground estimate (GroundSurface)
        /// \brief Points lower than this above the local ground are ground, low vegetation or curbs a wheel
        /// climbs [m], > 0.
        double min_height = 0.3;
        /// \brief Points higher than this above the local ground are overhangs (canopy, branches above the
        /// vehicle) and never count [m], > min_height. Set it to about the vehicle's height.
        double max_height = 2.5;
        /// \brief A BEV cell is an obstacle candidate in a scan when at least this many of the scan's points
        /// fall into it within the height band, >= 1.
        int min_points_per_cell = 3;
        /// \brief Points closer to the sensor than this are ignored (the vehicle's own body) [m], >= 0.
        double min_range = 1.0;
        /// \brief Points farther from the sensor than this are ignored (sparse, and their rays long) [m].
        double max_range = 45.0;
        /// \brief Where confirmed returns become labelled cells. Ground truth is defined at cell centres (the
        /// spec), and a cell that an obstacle's surface merely crosses has its centre outside the obstacle about
        /// half the time, so two rules label only centres that lie inside:
        /// - enclosure: a cell (next to a confirmed one) whose centre lies inside the convex hull of the
        ///   confirmed returns' feet within enclosure_radius of it, by at least enclosure_margin, is labelled:
        ///   every foot lies in the obstacle's footprint, so for a (locally) convex footprint so does the hull
        ///   (volumes: bushes, tall grass, foliage, the tops of low objects);
        /// - surface: where the feet of the confirmed returns within surface_fit_radius of a cell's centre lie on
        ///   a thin line (a wall, a trunk or rock face seen from one side: the smaller principal axis of the feet
        ///   at most surface_max_thickness times the larger), each foot of the cell, moved onto that line and
        ///   then surface_depth behind it (away from the sensor), labels the cells whose centres lie within
        ///   surface_label_radius of it. Corners and scattered feet give no surface; with surface_depth >
        ///   surface_label_radius every labelled centre lies behind the visible surface.
        double enclosure_radius = 0.6;      ///< [m], > 0
        /// \brief [m], >= 0: range noise, foliage reaching over its ground edge; keep it above
        /// 0.1 x enclosure_radius (the hull test samples 32 directions).
        double enclosure_margin = 0.2;
        double surface_fit_radius = 0.3;    ///< [m], > 0
        /// \brief Ratio of the principal axes' standard deviations, in (0, 1]. 0.3 labelled the fringes of
        /// vegetation as surfaces once the LiDAR had 64 beams (obstacle precision 0.929 on offroad-summer seed 3,
        /// 12 frames); 0.15 keeps walls, trunks and rock faces (0.974 there, >= 0.995 on the other scenarios).
        double surface_max_thickness = 0.15;
        int surface_min_points = 6;         ///< fewer feet in the fit radius: no surface, >= 2
        double surface_depth = 0.1;         ///< [m], >= 0
        double surface_label_radius = 0.07;  ///< [m], >= 0

        double voxel_size = 0.2;         ///< OctoMap resolution [m], > 0
        double prob_hit = 0.7;           ///< OctoMap sensor model, in (0.5, 1)
        double prob_miss = 0.4;          ///< in (0, 0.5)
        double clamp_min = 0.12;         ///< OctoMap clamping thresholds, 0 < clamp_min < 0.5 < clamp_max < 1
        double clamp_max = 0.971;
        /// \brief Clear the voxels each ray passes (moving things, spurious returns). Only voxels that once
        /// held obstacle evidence are tracked: the rest of the free space would count as nothing anyway.
        bool ray_cast_free_space = true;
        /// \brief A candidate cell is confirmed (sure non-traversable) when the confidence of its voxels,
        /// 1 - prod(1 - p_v) over the distinct voxels v holding its in-band returns with occupancy p_v above
        /// 0.5, reaches this, in (0.5, 1). With the defaults one frame confirms a cell whose returns fill
        /// three or more voxels (about 0.6 m of vertical structure); a lower obstacle, or a lone return
        /// cluster, must be seen again in later frames (one voxel alone reaches 0.97 after five hits, clamped
        /// at clamp_max).
        double confidence_threshold = 0.97;
        /// \brief Every this many scans, voxels farther than forget_distance from the vehicle are dropped, so the
        /// map's memory stays bounded however long the drive; >= 0 (0: keep everything).
        int forget_every_scans = 50;
        /// \brief [m], >= max_range: evidence within it is kept (a place driven past and revisited later starts
        /// afresh).
        double forget_distance = 60.0;

        /// \brief Empty when valid, else what is wrong, naming the option (e.g. "ground.cell_size: ...").
        std::string validate() const;
    };

    /// \brief What one scan says, before confirmation.
    struct ScanEvidence
    {
        GroundSurface ground;  ///< the scan's ground, in the vehicle frame of the scan
        Eigen::Vector3d sensor_origin = Eigen::Vector3d::Zero();  ///< the LiDAR's origin, vehicle frame [m]
        /// \brief grid-sized CV_8UC1: 255 where the cell is an obstacle candidate in this scan.
        cv::Mat candidates;
        /// \brief The in-band returns of candidate cells in the vehicle frame [m] (they go into the occupancy
        /// map) ...
        std::vector<Eigen::Vector3f> obstacle_points;
        /// \brief ... where they stand in the BEV: their feet on the ground, straight below them along the
        /// gravity's up (vehicle frame (x, y) [m]) ...
        std::vector<Eigen::Vector2f> obstacle_feet;
        /// \brief ... and the cells of their feet (row-major index row * cells + col).
        std::vector<int> obstacle_cells;
        std::size_t used_points = 0;        ///< finite points within range
        std::size_t skipped_non_finite = 0;  ///< NaN / inf points skipped
        std::size_t no_ground_points = 0;   ///< in-range points with no ground estimate beneath (not used)
    };

    /// \brief The obstacle cells of one frame.
    struct ObstacleLabels
    {
        /// \brief grid-sized CV_8UC1: 255 where the cell is surely non-traversable, 0 elsewhere (unknown).
        cv::Mat non_traversable;
        std::size_t candidate_cells = 0;  ///< candidates of the scan
        std::size_t confirmed_cells = 0;  ///< of those, confirmed by the accumulated map
        std::size_t labelled_cells = 0;   ///< cells set in `non_traversable` (ObstacleOptions: where)
    };

    /// \brief Accumulates scans in an occupancy octree (octomap::OcTree, odom frame) and labels the obstacle
    /// cells of a frame.
    ///
    /// Per scan (analyse()): the ground is estimated (GroundSurface); a BEV cell is a candidate when at least
    /// min_points_per_cell returns lie in it between min_height and max_height above the local ground (so a
    /// slope, whatever its gradient, is not an obstacle; canopy above the vehicle does not count; cells with no
    /// ground estimate are never candidates). integrate() inserts the scan into the octree in the odom frame
    /// with ray casting: the voxels of the candidates' in-band returns get a hit, the voxels every ray passes
    /// get a miss (an endpoint voxel is never also cleared by the same scan; see ray_cast_free_space), ground
    /// and overhang returns only clear their rays. confirm() keeps the candidates whose voxels are confidently
    /// occupied (see ObstacleOptions::confidence_threshold): a return cluster seen once is not enough unless it
    /// is tall, and a voxel that later rays pass through loses its confidence. Finally the confirmed returns'
    /// feet are turned into labelled cells by the enclosure and surface rules (ObstacleOptions), which label
    /// only cell centres inside the obstacle, since ground truth is defined at cell centres.
    ///
    /// Frames: analyse() works in the vehicle frame of the scan; the map lives in the odom frame of the poses
    /// given to integrate() / confirm(). One detector accumulates one drive; it is not thread-safe.
    class ObstacleDetector
    {
    public:
        /// \throws InputError when the options are invalid (naming the option).
        explicit ObstacleDetector(const ObstacleOptions &options = {}, const LabelGrid &grid = LabelGrid());
        ~ObstacleDetector();
        ObstacleDetector(ObstacleDetector &&) noexcept;
        ObstacleDetector &operator=(ObstacleDetector &&) noexcept;
        ObstacleDetector(const ObstacleDetector &) = delete;
        ObstacleDetector &operator=(const ObstacleDetector &) = delete;

        /// \brief The candidates of one scan. \param points_vehicle the scan in the vehicle frame [m]
        /// (NaN / inf points skipped and counted) \param sensor_origin_vehicle the LiDAR's origin in the
        /// vehicle frame [m] (T_vehicle_lidar's translation) \param up_vehicle gravity's up in the vehicle
        /// frame (T_odom_vehicle's rotation transposed times odom's z; the vehicle's z when unknown): heights
        /// are measured along it, and a return stands in the BEV cell of its foot on the ground below it, so
        /// that the walls of an obstacle seen from a pitched or rolled vehicle fall on the obstacle's footprint.
        /// \throws InputError when the sensor origin or `up_vehicle` is not finite or `up_vehicle` is zero.
        ScanEvidence analyse(const std::vector<Eigen::Vector3f> &points_vehicle,
                             const Eigen::Vector3d &sensor_origin_vehicle,
                             const Eigen::Vector3d &up_vehicle = Eigen::Vector3d::UnitZ()) const;

        /// \brief Inserts a scan, taken at pose T_odom_vehicle, into the occupancy map.
        void integrate(const ScanEvidence &evidence, const std::vector<Eigen::Vector3f> &points_vehicle,
                       const Eigen::Isometry3d &T_odom_vehicle, const Eigen::Vector3d &sensor_origin_vehicle);

        /// \brief The candidates of `evidence` (a scan at pose T_odom_vehicle) that the map confirms.
        ObstacleLabels confirm(const ScanEvidence &evidence, const Eigen::Isometry3d &T_odom_vehicle) const;

        /// \brief analyse(), integrate() and confirm() of one scan.
        ObstacleLabels addScan(const std::vector<Eigen::Vector3f> &points_vehicle,
                               const Eigen::Isometry3d &T_odom_vehicle, const Eigen::Vector3d &sensor_origin_vehicle);

        /// \brief The occupancy probability of the voxel at `p_odom` [m] (0.5 where it is unknown).
        double occupancyAt(const Eigen::Vector3d &p_odom) const;

        /// \brief Scans integrated so far.
        std::size_t scanCount() const;

        const ObstacleOptions &options() const
        {
            return options_;
        }
        const LabelGrid &grid() const
        {
            return grid_;
        }

    private:
        struct Map;
        ObstacleOptions options_;
        LabelGrid grid_;
        std::unique_ptr<Map> map_;
    };
}  // namespace trav::labels
