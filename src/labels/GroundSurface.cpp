#include "trav/labels/GroundSurface.h"

#include "trav/core/Error.h"

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>

namespace trav::labels
{
    namespace
    {
        constexpr double kPi = 3.14159265358979323846;

        /// z = a x + b y + c.
        struct PlaneFit
        {
            double a = 0.0, b = 0.0, c = 0.0;
            double heightAt(const Eigen::Vector3d &p) const
            {
                return a * p.x() + b * p.y() + c;
            }
            double slope() const
            {
                return std::hypot(a, b);
            }
        };

        /// The plane through three samples (Cramer's rule on z = a x + b y + c); none when they are (nearly)
        /// collinear in the plane.
        std::optional<PlaneFit> planeThrough(const Eigen::Vector3d &p, const Eigen::Vector3d &q, const Eigen::Vector3d &r)
        {
            const double ux = q.x() - p.x(), uy = q.y() - p.y(), uz = q.z() - p.z();
            const double vx = r.x() - p.x(), vy = r.y() - p.y(), vz = r.z() - p.z();
            const double determinant = ux * vy - uy * vx;  // twice the signed area of the triangle in the plane
            if (std::abs(determinant) < 1e-4)
                return std::nullopt;
            const double a = (uz * vy - uy * vz) / determinant;
            const double b = (ux * vz - uz * vx) / determinant;
            return PlaneFit{a, b, p.z() - a * p.x() - b * p.y()};
        }

        /// A small, fast generator for RANSAC's picks (SplitMix64): a cell seeds its own in O(1), where a
        /// std::mt19937 would fill 624 words per cell.
        class SplitMix64
        {
        public:
            explicit SplitMix64(std::uint64_t seed) : state_(seed)
            {
            }
            std::uint64_t next()
            {
                std::uint64_t z = (state_ += 0x9e3779b97f4a7c15ULL);
                z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
                z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
                return z ^ (z >> 31);
            }
            /// Uniform in [0, n) (the modulo's bias, below n / 2^64, is irrelevant here).
            std::size_t below(std::size_t n)
            {
                return static_cast<std::size_t>(next() % n);
            }

        private:
            std::uint64_t state_;
        };

        std::optional<PlaneFit> leastSquaresPlane(const std::vector<Eigen::Vector3d> &points)
        {
            if (points.size() < 3)
                return std::nullopt;
            Eigen::Vector3d mean = Eigen::Vector3d::Zero();
            for (const Eigen::Vector3d &p : points)
                mean += p;
            mean /= static_cast<double>(points.size());
            Eigen::Matrix2d normal = Eigen::Matrix2d::Zero();
            Eigen::Vector2d rhs = Eigen::Vector2d::Zero();
            for (const Eigen::Vector3d &p : points)
            {
                const Eigen::Vector2d d = (p - mean).head<2>();
                normal += d * d.transpose();
                rhs += d * (p.z() - mean.z());
            }
            if (normal.determinant() < 1e-8 * std::max(1.0, normal.trace() * normal.trace()))
                return std::nullopt;
            const Eigen::Vector2d ab = normal.ldlt().solve(rhs);
            return PlaneFit{ab.x(), ab.y(), mean.z() - ab.x() * mean.x() - ab.y() * mean.y()};
        }

        struct PlaneScore
        {
            double score = 0.0;
            std::size_t inliers = 0;
            std::size_t below = 0;  ///< samples more than inlier_distance below the plane
        };

        /// A patch's samples as separate coordinate arrays, relative to the patch's first sample: the scoring
        /// loop, which RANSAC runs for every candidate, then vectorises (floats are ample for metres here).
        struct PatchCoordinates
        {
            std::vector<float> x, y, z;
            Eigen::Vector3d origin = Eigen::Vector3d::Zero();
            void assign(const std::vector<Eigen::Vector3d> &samples)
            {
                origin = samples.empty() ? Eigen::Vector3d::Zero() : samples.front();
                x.resize(samples.size());
                y.resize(samples.size());
                z.resize(samples.size());
                for (std::size_t i = 0; i < samples.size(); ++i)
                {
                    x[i] = static_cast<float>(samples[i].x() - origin.x());
                    y[i] = static_cast<float>(samples[i].y() - origin.y());
                    z[i] = static_cast<float>(samples[i].z() - origin.z());
                }
            }
        };

        PlaneScore scorePlane(const PlaneFit &plane, const PatchCoordinates &patch, const GroundOptions &options)
        {
            // The plane in the patch's relative coordinates: z' = a x' + b y' + c'.
            const float a = static_cast<float>(plane.a), b = static_cast<float>(plane.b);
            const float c = static_cast<float>(plane.heightAt(patch.origin) - patch.origin.z());
            const float distance = static_cast<float>(options.inlier_distance);
            int inliers = 0, below = 0;
            const std::size_t n = patch.x.size();
            for (std::size_t i = 0; i < n; ++i)
            {
                const float residual = patch.z[i] - (a * patch.x[i] + b * patch.y[i] + c);
                inliers += std::abs(residual) <= distance ? 1 : 0;
                below += residual < -distance ? 1 : 0;
            }
            PlaneScore score;
            score.inliers = static_cast<std::size_t>(inliers);
            score.below = static_cast<std::size_t>(below);
            score.score = static_cast<double>(inliers) - options.below_weight * static_cast<double>(below);
            return score;
        }

        std::vector<Eigen::Vector3d> inliersOf(const PlaneFit &plane, const std::vector<Eigen::Vector3d> &samples,
                                               double distance)
        {
            std::vector<Eigen::Vector3d> inliers;
            for (const Eigen::Vector3d &sample : samples)
                if (std::abs(sample.z() - plane.heightAt(sample)) <= distance)
                    inliers.push_back(sample);
            return inliers;
        }

        /// Iterations after which a plane with inlier fraction w has been drawn with probability `confidence`
        /// (three inliers at once: 1 - (1 - w^3)^n >= confidence).
        int iterationsNeeded(double inlier_fraction, double confidence)
        {
            const double all_inliers = inlier_fraction * inlier_fraction * inlier_fraction;
            if (all_inliers >= 1.0)
                return 1;
            if (all_inliers <= 0.0)
                return std::numeric_limits<int>::max();
            return static_cast<int>(std::ceil(std::log(1.0 - confidence) / std::log(1.0 - all_inliers)));
        }

        std::optional<PlaneFit> bestRansacPlane(const std::vector<Eigen::Vector3d> &samples,
                                                const PatchCoordinates &coordinates, const GroundOptions &options,
                                                SplitMix64 &random)
        {
            const double max_slope = std::tan(options.max_slope_deg * kPi / 180.0);
            const double max_slope_squared = max_slope * max_slope;
            std::optional<PlaneFit> best;
            double best_score = -1e300;
            int needed = options.ransac_iterations;
            for (int iteration = 0; iteration < needed; ++iteration)
            {
                const std::size_t i = random.below(samples.size()), j = random.below(samples.size()),
                                  k = random.below(samples.size());
                if (i == j || j == k || i == k)
                    continue;
                const std::optional<PlaneFit> plane = planeThrough(samples[i], samples[j], samples[k]);
                if (!plane || plane->a * plane->a + plane->b * plane->b > max_slope_squared)
                    continue;
                const PlaneScore score = scorePlane(*plane, coordinates, options);
                if (score.score > best_score)
                {
                    best_score = score.score;
                    best = plane;
                    const double fraction = static_cast<double>(score.inliers) / static_cast<double>(samples.size());
                    needed = std::min(options.ransac_iterations,
                                      std::max(options.min_ransac_iterations,
                                               iterationsNeeded(fraction, options.ransac_confidence)));
                }
            }
            return best;
        }
    }  // namespace

    /// Builds a GroundSurface: bins the points, then fits one plane per occupied ground cell.
    class GroundSurfaceBuilder
    {
    public:
        explicit GroundSurfaceBuilder(const GroundOptions &options) : options_(options)
        {
            surface_.cell_size_ = options.cell_size;
            surface_.half_extent_ = options.half_extent;
            surface_.cells_per_side_ = static_cast<int>(std::ceil(2.0 * options.half_extent / options.cell_size));
            const std::size_t cells = static_cast<std::size_t>(surface_.cells_per_side_) * surface_.cells_per_side_;
            lowest_.resize(cells);
            surface_.planes_.resize(cells);
        }

        GroundSurface build(const std::vector<Eigen::Vector3f> &points)
        {
            for (const Eigen::Vector3f &p : points)
                addPoint(p);
            collectSamples();
            for (std::size_t cell = 0; cell < lowest_.size(); ++cell)
                if (has_sample_[cell])
                    surface_.planes_[cell] = fitCell(cell);
            return std::move(surface_);
        }

    private:
        void addPoint(const Eigen::Vector3f &point)
        {
            if (!point.allFinite())
                return;
            const std::optional<std::size_t> cell = surface_.cellIndex(point.x(), point.y());
            if (!cell)
                return;
            std::vector<Eigen::Vector3d> &low = lowest_[*cell];
            const Eigen::Vector3d p = point.cast<double>();
            const std::size_t keep = static_cast<std::size_t>(options_.low_rank) + 1;
            if (low.size() == keep && p.z() >= low.back().z())
                return;
            const auto at = std::upper_bound(low.begin(), low.end(), p,
                                             [](const Eigen::Vector3d &a, const Eigen::Vector3d &b) { return a.z() < b.z(); });
            low.insert(at, p);
            if (low.size() > keep)
                low.pop_back();
        }

        /// A cell's sample: its low_rank-th lowest point (its highest one when it has fewer).
        void collectSamples()
        {
            samples_.resize(lowest_.size());
            has_sample_.assign(lowest_.size(), false);
            for (std::size_t cell = 0; cell < lowest_.size(); ++cell)
            {
                if (lowest_[cell].empty())
                    continue;
                samples_[cell] = lowest_[cell].back();
                has_sample_[cell] = true;
            }
        }

        /// The samples of the cells whose centres lie within `radius` of `cell`'s, into `patch` (cleared first).
        void patchSamples(std::size_t cell, double radius, std::vector<Eigen::Vector3d> &patch) const
        {
            const int side = surface_.cells_per_side_;
            const int cx = static_cast<int>(cell % side), cy = static_cast<int>(cell / side);
            const int reach = static_cast<int>(std::ceil(radius / options_.cell_size));
            const double reach_squared = std::pow(radius / options_.cell_size, 2);
            patch.clear();
            for (int dy = -reach; dy <= reach; ++dy)
                for (int dx = -reach; dx <= reach; ++dx)
                {
                    const int x = cx + dx, y = cy + dy;
                    if (x < 0 || y < 0 || x >= side || y >= side || dx * dx + dy * dy > reach_squared)
                        continue;
                    const std::size_t other = static_cast<std::size_t>(y) * side + x;
                    if (has_sample_[other])
                        patch.push_back(samples_[other]);
                }
        }

        /// The ground plane of a cell from the patch of `radius`, then (if that fails) of fallback_radius.
        GroundSurface::Plane fitCell(std::size_t cell)
        {
            std::optional<PlaneFit> plane = fitPatch(cell, options_.fit_radius);
            if (!plane && options_.fallback_radius > options_.fit_radius)
                plane = fitPatch(cell, options_.fallback_radius);
            if (!plane)
                return {};
            return GroundSurface::Plane{plane->a, plane->b, plane->c, true};
        }

        /// RANSAC, then least squares on the inliers; std::nullopt when the patch is too small, the plane too
        /// steep, its inliers too few, or too many samples lie below it (then it is not the ground).
        std::optional<PlaneFit> fitPatch(std::size_t cell, double radius)
        {
            std::vector<Eigen::Vector3d> &patch = patch_;
            patchSamples(cell, radius, patch);
            if (static_cast<int>(patch.size()) < options_.min_patch_cells)
                return std::nullopt;
            SplitMix64 random((static_cast<std::uint64_t>(options_.seed) << 32) ^ static_cast<std::uint64_t>(cell));
            coordinates_.assign(patch);
            const std::optional<PlaneFit> candidate = bestRansacPlane(patch, coordinates_, options_, random);
            if (!candidate)
                return std::nullopt;
            const std::optional<PlaneFit> refined =
                leastSquaresPlane(inliersOf(*candidate, patch, options_.inlier_distance));
            if (!refined)
                return std::nullopt;
            const double max_slope = std::tan(options_.max_slope_deg * kPi / 180.0);
            const double samples = static_cast<double>(patch.size());
            const PlaneScore fit = scorePlane(*refined, coordinates_, options_);
            if (refined->slope() > max_slope ||
                static_cast<double>(fit.inliers) < std::max(3.0, options_.min_inlier_fraction * samples) ||
                static_cast<double>(fit.below) > options_.max_below_fraction * samples)
                return std::nullopt;
            return refined;
        }

        GroundOptions options_;
        GroundSurface surface_;
        std::vector<std::vector<Eigen::Vector3d>> lowest_;
        std::vector<Eigen::Vector3d> samples_;
        std::vector<bool> has_sample_;
        /// Scratch for fitPatch (one builder serves one estimate() call on one thread).
        std::vector<Eigen::Vector3d> patch_;
        PatchCoordinates coordinates_;
    };

    std::string GroundOptions::validate() const
    {
        const std::pair<const char *, double> positives[] = {
            {"cell_size", cell_size}, {"half_extent", half_extent}, {"fit_radius", fit_radius},
            {"inlier_distance", inlier_distance}};
        for (const auto &[name, value] : positives)
            if (!std::isfinite(value) || value <= 0.0)
                return std::string(name) + ": must be a finite number > 0, got " + std::to_string(value);
        if (half_extent / cell_size > 4096.0)
            return "half_extent: at most 4096 cells of cell_size, got " + std::to_string(half_extent / cell_size);
        if (low_rank < 0 || low_rank > 64)
            return "low_rank: must lie in [0, 64], got " + std::to_string(low_rank);
        if (!std::isfinite(fallback_radius) || fallback_radius < 0.0)
            return "fallback_radius: must be a finite number >= 0, got " + std::to_string(fallback_radius);
        if (!(max_below_fraction >= 0.0 && max_below_fraction <= 1.0))
            return "max_below_fraction: must lie in [0, 1], got " + std::to_string(max_below_fraction);
        if (min_patch_cells < 3)
            return "min_patch_cells: must be >= 3, got " + std::to_string(min_patch_cells);
        if (!(min_inlier_fraction > 0.0 && min_inlier_fraction <= 1.0))
            return "min_inlier_fraction: must lie in (0, 1], got " + std::to_string(min_inlier_fraction);
        if (!(max_slope_deg > 0.0 && max_slope_deg < 90.0))
            return "max_slope_deg: must lie in (0, 90), got " + std::to_string(max_slope_deg);
        if (!std::isfinite(below_weight) || below_weight < 0.0)
            return "below_weight: must be a finite number >= 0, got " + std::to_string(below_weight);
        if (ransac_iterations <= 0)
            return "ransac_iterations: must be > 0, got " + std::to_string(ransac_iterations);
        if (min_ransac_iterations <= 0 || min_ransac_iterations > ransac_iterations)
            return "min_ransac_iterations: must lie in [1, ransac_iterations], got " + std::to_string(min_ransac_iterations);
        if (!(ransac_confidence > 0.0 && ransac_confidence < 1.0))
            return "ransac_confidence: must lie in (0, 1), got " + std::to_string(ransac_confidence);
        return "";
    }

    GroundSurface GroundSurface::estimate(const std::vector<Eigen::Vector3f> &points, const GroundOptions &options)
    {
        throwIfInvalid(options, "ground");
        return GroundSurfaceBuilder(options).build(points);
    }

    std::optional<std::size_t> GroundSurface::cellIndex(double x, double y) const
    {
        if (cells_per_side_ == 0 || !std::isfinite(x) || !std::isfinite(y))
            return std::nullopt;
        const double fx = std::floor((x + half_extent_) / cell_size_);
        const double fy = std::floor((y + half_extent_) / cell_size_);
        if (fx < 0.0 || fy < 0.0 || fx >= cells_per_side_ || fy >= cells_per_side_)
            return std::nullopt;
        return static_cast<std::size_t>(fy) * static_cast<std::size_t>(cells_per_side_) + static_cast<std::size_t>(fx);
    }

    std::optional<double> GroundSurface::heightAt(double x, double y) const
    {
        const std::optional<std::size_t> cell = cellIndex(x, y);
        if (!cell || !planes_[*cell].valid)
            return std::nullopt;
        const Plane &plane = planes_[*cell];
        return plane.a * x + plane.b * y + plane.c;
    }

    std::optional<std::pair<double, Eigen::Vector3d>> GroundSurface::heightAndFoot(const Eigen::Vector3d &p,
                                                                                    const Eigen::Vector3d &up) const
    {
        const std::optional<std::size_t> cell = cellIndex(p.x(), p.y());
        if (!cell || !planes_[*cell].valid || !up.allFinite())
            return std::nullopt;
        const Plane &plane = planes_[*cell];
        // (p - t up).z = a (p - t up).x + b (p - t up).y + c, solved for t.
        const double denominator = up.z() - plane.a * up.x() - plane.b * up.y();
        if (std::abs(denominator) < 1e-3)
            return std::nullopt;
        const double t = (p.z() - (plane.a * p.x() + plane.b * p.y() + plane.c)) / denominator;
        return std::make_pair(t, Eigen::Vector3d(p - t * up));
    }

    std::size_t GroundSurface::groundCellCount() const
    {
        return static_cast<std::size_t>(
            std::count_if(planes_.begin(), planes_.end(), [](const Plane &plane) { return plane.valid; }));
    }
}  // namespace trav::labels
