#include "trav/labels/ObstacleDetector.h"

#include "ObstacleFootprint.h"
#include "TrackedDirections.h"

#include "trav/core/Error.h"

#include <octomap/OcTree.h>

#include <algorithm>
#include <cmath>
#include <initializer_list>
#include <tuple>
#include <utility>

namespace trav::labels
{
    namespace
    {
        std::string positiveProblem(const char *name, double value)
        {
            if (!std::isfinite(value) || value <= 0.0)
                return std::string(name) + ": must be a finite number > 0, got " + std::to_string(value);
            return "";
        }

        std::string rangeProblem(const char *name, double value, double lo, double hi)
        {
            if (!(value >= lo && value <= hi))
                return std::string(name) + ": must lie in [" + std::to_string(lo) + ", " + std::to_string(hi) +
                       "], got " + std::to_string(value);
            return "";
        }

        std::string openRangeProblem(const char *name, double value, double lo, double hi)
        {
            if (!(value > lo && value < hi))
                return std::string(name) + ": must lie in (" + std::to_string(lo) + ", " + std::to_string(hi) +
                       "), got " + std::to_string(value);
            return "";
        }

        std::string firstProblem(std::initializer_list<std::string> problems)
        {
            for (const std::string &problem : problems)
                if (!problem.empty())
                    return problem;
            return "";
        }

        octomap::point3d toOctomap(const Eigen::Vector3d &p)
        {
            return {static_cast<float>(p.x()), static_cast<float>(p.y()), static_cast<float>(p.z())};
        }

        /// An in-band return of a scan.
        struct BandPoint
        {
            Eigen::Vector3f position;  ///< the return [m]
            Eigen::Vector2f foot;      ///< its foot on the ground [m]
            int cell = 0;              ///< the foot's cell
        };

        bool withinRange(const Eigen::Vector3f &p, const Eigen::Vector3d &origin, const ObstacleOptions &options)
        {
            const double range = (p.cast<double>() - origin).norm();
            return range >= options.min_range && range <= options.max_range;
        }

        /// The finite points within range.
        std::vector<Eigen::Vector3f> inRange(const std::vector<Eigen::Vector3f> &points, const Eigen::Vector3d &origin,
                                             const ObstacleOptions &options)
        {
            std::vector<Eigen::Vector3f> kept;
            kept.reserve(points.size());
            for (const Eigen::Vector3f &p : points)
                if (p.allFinite() && withinRange(p, origin, options))
                    kept.push_back(p);
            return kept;
        }

        /// The finite points within range; counts the others.
        std::vector<Eigen::Vector3f> usablePoints(const std::vector<Eigen::Vector3f> &points, const Eigen::Vector3d &origin,
                                                  const ObstacleOptions &options, ScanEvidence &evidence)
        {
            std::vector<Eigen::Vector3f> usable;
            usable.reserve(points.size());
            for (const Eigen::Vector3f &p : points)
            {
                if (!p.allFinite())
                    ++evidence.skipped_non_finite;
                else if (withinRange(p, origin, options))
                    usable.push_back(p);
            }
            evidence.used_points = usable.size();
            return usable;
        }

        /// The returns between min_height and max_height above the ground (along `up`), with their feet in
        /// the grid.
        std::vector<BandPoint> bandPoints(const std::vector<Eigen::Vector3f> &usable, const Eigen::Vector3d &up,
                                          const ObstacleOptions &options, const LabelGrid &grid, ScanEvidence &evidence)
        {
            std::vector<BandPoint> band;
            for (const Eigen::Vector3f &p : usable)
            {
                const auto height_and_foot = evidence.ground.heightAndFoot(p.cast<double>(), up);
                if (!height_and_foot)
                {
                    ++evidence.no_ground_points;
                    continue;
                }
                const auto &[height, foot] = *height_and_foot;
                if (height < options.min_height || height > options.max_height)
                    continue;
                if (const std::optional<BevCell> cell = grid.cellOf(foot.x(), foot.y()))
                    band.push_back(BandPoint{p, foot.head<2>().cast<float>(), cell->row * grid.cells() + cell->col});
            }
            return band;
        }

        /// The keys of the voxels holding `points` (vehicle frame) placed at T_odom_vehicle.
        octomap::KeySet voxelsOf(const std::vector<Eigen::Vector3f> &points, const Eigen::Isometry3d &T_odom_vehicle,
                                 const octomap::OcTree &tree)
        {
            octomap::KeySet keys;
            octomap::OcTreeKey key;
            for (const Eigen::Vector3f &p : points)
                if (tree.coordToKeyChecked(toOctomap(T_odom_vehicle * p.cast<double>()), key))
                    keys.insert(key);
            return keys;
        }

        bool keyLess(const octomap::OcTreeKey &a, const octomap::OcTreeKey &b)
        {
            return std::make_tuple(a[0], a[1], a[2]) < std::make_tuple(b[0], b[1], b[2]);
        }

        /// A grid cell (row-major index) and a voxel holding one of its in-band returns.
        using CellVoxel = std::pair<int, octomap::OcTreeKey>;
    }  // namespace

    std::string ObstacleOptions::validate() const
    {
        if (std::string problem = ground.validate(); !problem.empty())
            return "ground." + problem;
        std::string problem = firstProblem(
            {positiveProblem("min_height", min_height), positiveProblem("max_height", max_height),
             positiveProblem("max_range", max_range), rangeProblem("voxel_size", voxel_size, 0.01, 5.0),
             openRangeProblem("prob_hit", prob_hit, 0.5, 1.0), openRangeProblem("prob_miss", prob_miss, 0.0, 0.5),
             openRangeProblem("clamp_min", clamp_min, 0.0, 0.5), openRangeProblem("clamp_max", clamp_max, 0.5, 1.0),
             openRangeProblem("confidence_threshold", confidence_threshold, 0.5, 1.0),
             positiveProblem("enclosure_radius", enclosure_radius),
             rangeProblem("enclosure_margin", enclosure_margin, 0.0, 1.0),
             positiveProblem("surface_fit_radius", surface_fit_radius),
             rangeProblem("surface_max_thickness", surface_max_thickness, 1e-6, 1.0),
             rangeProblem("surface_depth", surface_depth, 0.0, 1.0),
             rangeProblem("surface_label_radius", surface_label_radius, 0.0, 1.0),
             positiveProblem("forget_distance", forget_distance)});
        if (!problem.empty())
            return problem;
        if (forget_every_scans < 0)
            return "forget_every_scans: must be >= 0 (0: never forget), got " + std::to_string(forget_every_scans);
        if (forget_every_scans > 0 && forget_distance < max_range)
            return "forget_distance: must be >= max_range (" + std::to_string(max_range) + " m) or the map forgets what "
                   "the sensor still sees, got " + std::to_string(forget_distance);
        if (max_height <= min_height)
            return "max_height: must be > min_height = " + std::to_string(min_height) + ", got " +
                   std::to_string(max_height);
        if (min_points_per_cell < 1)
            return "min_points_per_cell: must be >= 1, got " + std::to_string(min_points_per_cell);
        if (surface_min_points < 2)
            return "surface_min_points: must be >= 2, got " + std::to_string(surface_min_points);
        if (!std::isfinite(min_range) || min_range < 0.0 || min_range >= max_range)
            return "min_range: must be a finite number in [0, max_range), got " + std::to_string(min_range);
        return "";
    }

    struct ObstacleDetector::Map
    {
        explicit Map(const ObstacleOptions &options) : tree(options.voxel_size)
        {
            tree.setProbHit(options.prob_hit);
            tree.setProbMiss(options.prob_miss);
            tree.setClampingThresMin(options.clamp_min);
            tree.setClampingThresMax(options.clamp_max);
            tree.setOccupancyThres(0.5);
        }

        /// The occupancy of the voxel `key`; 0.5 when it was never observed.
        double occupancy(const octomap::OcTreeKey &key) const
        {
            const octomap::OcTreeNode *node = tree.search(key);
            return node ? node->getOccupancy() : 0.5;
        }

        /// The voxels that ever got a hit which the rays from the sensor to `points` (vehicle frame, at
        /// T_odom_vehicle) pass through, except the scan's own endpoint voxels and `occupied`.
        octomap::KeySet trackedVoxelsPassed(const std::vector<Eigen::Vector3f> &points,
                                            const Eigen::Isometry3d &T_odom_vehicle, const Eigen::Vector3d &origin_vehicle,
                                            const octomap::KeySet &occupied) const
        {
            octomap::KeySet passed;
            if (ever_hit.empty())
                return passed;
            const octomap::KeySet endpoints = voxelsOf(points, T_odom_vehicle, tree);
            const octomap::point3d origin = toOctomap(T_odom_vehicle * origin_vehicle);
            const detail::TrackedDirections directions(ever_hit, tree, origin);
            octomap::KeyRay ray;
            for (const octomap::OcTreeKey &end : endpoints)
                if (const octomap::point3d end_point = tree.keyToCoord(end);
                    directions.mayPass(end_point) && tree.computeRayKeys(origin, end_point, ray))
                    for (const octomap::OcTreeKey &key : ray)
                        if (ever_hit.count(key) && !occupied.count(key) && !endpoints.count(key))
                            passed.insert(key);
            return passed;
        }

        /// One scan's update: a miss for each passed voxel, a hit for each occupied one.
        void update(const octomap::KeySet &passed, const octomap::KeySet &occupied)
        {
            for (const octomap::OcTreeKey &key : passed)
                tree.updateNode(key, false);
            for (const octomap::OcTreeKey &key : occupied)
            {
                tree.updateNode(key, true);
                ever_hit.insert(key);
            }
            ++scans;
        }

        /// Drops the voxels farther than `distance` [m] (horizontally) from `position` (odom): the map then holds
        /// the evidence around the vehicle only, so memory stays bounded over a drive of any length. The octree
        /// is rebuilt from the kept voxels (deleting leaves one by one could remove a pruned parent).
        void forgetFarFrom(const Eigen::Vector3d &position, double distance)
        {
            std::vector<std::pair<octomap::OcTreeKey, float>> kept;
            octomap::KeySet kept_keys;
            for (const octomap::OcTreeKey &key : ever_hit)
            {
                const octomap::point3d p = tree.keyToCoord(key);
                if (std::hypot(p.x() - position.x(), p.y() - position.y()) > distance)
                    continue;
                kept_keys.insert(key);
                if (const octomap::OcTreeNode *node = tree.search(key))
                    kept.emplace_back(key, node->getLogOdds());
            }
            if (kept_keys.size() == ever_hit.size())
                return;
            tree.clear();
            for (const auto &[key, log_odds] : kept)
                tree.setNodeValue(key, log_odds);
            ever_hit.swap(kept_keys);
        }

        /// Per grid cell: whether the cell's in-band returns of `evidence` are confirmed, i.e.
        /// 1 - prod(1 - p_v) over their distinct voxels v with p_v > 0.5 reaches the confidence threshold.
        std::vector<bool> confirmedCells(const ScanEvidence &evidence, const Eigen::Isometry3d &T_odom_vehicle,
                                         const ObstacleOptions &options, const LabelGrid &grid) const
        {
            const std::vector<CellVoxel> voxels = distinctCellVoxels(evidence, T_odom_vehicle);
            std::vector<bool> confirmed(static_cast<std::size_t>(grid.cells()) * grid.cells(), false);
            for (std::size_t begin = 0; begin < voxels.size();)
            {
                const int cell = voxels[begin].first;
                double all_free = 1.0;
                std::size_t end = begin;
                for (; end < voxels.size() && voxels[end].first == cell; ++end)
                    if (const double p = occupancy(voxels[end].second); p > 0.5)
                        all_free *= 1.0 - p;
                confirmed[static_cast<std::size_t>(cell)] = 1.0 - all_free >= options.confidence_threshold;
                begin = end;
            }
            return confirmed;
        }

        /// The distinct (cell, voxel) pairs of the in-band returns, sorted by cell.
        std::vector<CellVoxel> distinctCellVoxels(const ScanEvidence &evidence, const Eigen::Isometry3d &T_odom_vehicle) const
        {
            std::vector<CellVoxel> voxels;
            octomap::OcTreeKey key;
            for (std::size_t i = 0; i < evidence.obstacle_points.size(); ++i)
                if (tree.coordToKeyChecked(toOctomap(T_odom_vehicle * evidence.obstacle_points[i].cast<double>()), key))
                    voxels.emplace_back(evidence.obstacle_cells[i], key);
            std::sort(voxels.begin(), voxels.end(), [](const CellVoxel &a, const CellVoxel &b) {
                return a.first != b.first ? a.first < b.first : keyLess(a.second, b.second);
            });
            voxels.erase(std::unique(voxels.begin(), voxels.end()), voxels.end());
            return voxels;
        }

        octomap::OcTree tree;
        /// \brief The voxels that ever got a hit. Misses are applied to these only: every other voxel is at
        /// most free, and free or unknown voxels count alike (nothing) in confirm(), so ray casting need not
        /// build the whole free space (most of its cost).
        octomap::KeySet ever_hit;
        std::size_t scans = 0;
    };

    ObstacleDetector::ObstacleDetector(const ObstacleOptions &options, const LabelGrid &grid)
        : options_(options), grid_(grid)
    {
        throwIfInvalid(options, "obstacle detector");
        map_ = std::make_unique<Map>(options);
    }

    ObstacleDetector::~ObstacleDetector() = default;
    ObstacleDetector::ObstacleDetector(ObstacleDetector &&) noexcept = default;
    ObstacleDetector &ObstacleDetector::operator=(ObstacleDetector &&) noexcept = default;

    ScanEvidence ObstacleDetector::analyse(const std::vector<Eigen::Vector3f> &points_vehicle,
                                           const Eigen::Vector3d &sensor_origin_vehicle,
                                           const Eigen::Vector3d &up_vehicle) const
    {
        if (!sensor_origin_vehicle.allFinite())
            throw InputError("obstacle detector: the sensor origin is not finite");
        if (!up_vehicle.allFinite() || up_vehicle.norm() < 1e-6)
            throw InputError("obstacle detector: the up direction must be a finite, non-zero vector");
        ScanEvidence evidence;
        evidence.sensor_origin = sensor_origin_vehicle;
        const std::vector<Eigen::Vector3f> usable = usablePoints(points_vehicle, sensor_origin_vehicle, options_, evidence);
        evidence.ground = GroundSurface::estimate(usable, options_.ground);
        const std::vector<BandPoint> band = bandPoints(usable, up_vehicle.normalized(), options_, grid_, evidence);

        std::vector<int> counts(static_cast<std::size_t>(grid_.cells()) * grid_.cells(), 0);
        for (const BandPoint &point : band)
            ++counts[static_cast<std::size_t>(point.cell)];
        evidence.candidates = grid_.makeImage(0);
        for (const BandPoint &point : band)
        {
            if (counts[static_cast<std::size_t>(point.cell)] < options_.min_points_per_cell)
                continue;
            evidence.candidates.at<std::uint8_t>(point.cell / grid_.cells(), point.cell % grid_.cells()) = 255;
            evidence.obstacle_points.push_back(point.position);
            evidence.obstacle_feet.push_back(point.foot);
            evidence.obstacle_cells.push_back(point.cell);
        }
        return evidence;
    }

    void ObstacleDetector::integrate(const ScanEvidence &evidence, const std::vector<Eigen::Vector3f> &points_vehicle,
                                     const Eigen::Isometry3d &T_odom_vehicle, const Eigen::Vector3d &sensor_origin_vehicle)
    {
        const octomap::KeySet occupied = voxelsOf(evidence.obstacle_points, T_odom_vehicle, map_->tree);
        const octomap::KeySet passed =
            options_.ray_cast_free_space
                ? map_->trackedVoxelsPassed(inRange(points_vehicle, sensor_origin_vehicle, options_), T_odom_vehicle,
                                            sensor_origin_vehicle, occupied)
                : octomap::KeySet();
        map_->update(passed, occupied);
        if (options_.forget_every_scans > 0 && map_->scans % static_cast<std::size_t>(options_.forget_every_scans) == 0)
            map_->forgetFarFrom(T_odom_vehicle.translation(), options_.forget_distance);
    }

    ObstacleLabels ObstacleDetector::confirm(const ScanEvidence &evidence, const Eigen::Isometry3d &T_odom_vehicle) const
    {
        detail::ConfirmedFeet confirmed{evidence.obstacle_feet, evidence.obstacle_cells,
                                        map_->confirmedCells(evidence, T_odom_vehicle, options_, grid_)};
        ObstacleLabels labels;
        labels.candidate_cells = static_cast<std::size_t>(cv::countNonZero(evidence.candidates));
        labels.confirmed_cells =
            static_cast<std::size_t>(std::count(confirmed.confirmed.begin(), confirmed.confirmed.end(), true));
        labels.non_traversable =
            detail::placeObstacleLabels(confirmed, evidence.sensor_origin.head<2>(), options_, grid_);
        labels.labelled_cells = static_cast<std::size_t>(cv::countNonZero(labels.non_traversable));
        return labels;
    }

    ObstacleLabels ObstacleDetector::addScan(const std::vector<Eigen::Vector3f> &points_vehicle,
                                             const Eigen::Isometry3d &T_odom_vehicle,
                                             const Eigen::Vector3d &sensor_origin_vehicle)
    {
        const Eigen::Vector3d up_vehicle = T_odom_vehicle.linear().transpose() * Eigen::Vector3d::UnitZ();
        const ScanEvidence evidence = analyse(points_vehicle, sensor_origin_vehicle, up_vehicle);
        integrate(evidence, points_vehicle, T_odom_vehicle, sensor_origin_vehicle);
        return confirm(evidence, T_odom_vehicle);
    }

    double ObstacleDetector::occupancyAt(const Eigen::Vector3d &p_odom) const
    {
        octomap::OcTreeKey key;
        if (!p_odom.allFinite() || !map_->tree.coordToKeyChecked(toOctomap(p_odom), key))
            return 0.5;
        return map_->occupancy(key);
    }

    std::size_t ObstacleDetector::scanCount() const
    {
        return map_->scans;
    }
}  // namespace trav::labels
