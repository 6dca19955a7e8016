#pragma once
/// \file
/// \brief A slope-aware estimate of the ground under a point cloud: lowest points per cell, then a robust
/// plane per local patch.

#include <Eigen/Core>

#include <cstddef>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace trav::labels
{
    /// \brief Options of GroundSurface::estimate().
    struct GroundOptions
    {
        double cell_size = 0.4;    ///< edge of a ground cell [m], > 0
        double half_extent = 32.0;  ///< the ground is estimated for |x|, |y| <= this [m], > 0
        double fit_radius = 2.0;   ///< the patch of a cell: ground cells whose centres lie this close [m], > 0
        /// \brief A cell's ground sample is its `low_rank`-th lowest point (0 = the lowest): one stray
        /// return below the ground (multipath) does not pull the ground down; >= 0.
        int low_rank = 1;
        /// \brief Where the patch of fit_radius gives no plane (too few cells, ground seen only along a ring
        /// or two), the patch of this radius is tried [m]; <= fit_radius: no second try.
        double fallback_radius = 4.0;
        int min_patch_cells = 6;         ///< fewer ground cells in a patch: no ground there (unknown), >= 3
        double inlier_distance = 0.12;   ///< a cell fits a plane when its sample is this close to it [m], > 0
        double min_inlier_fraction = 0.4;  ///< of the patch's cells, in (0, 1]
        double max_slope_deg = 40.0;     ///< steeper planes are not ground, in (0, 90)
        /// \brief RANSAC scores a plane by its inliers minus `below_weight` times the cells lying more than
        /// `inlier_distance` below it: the ground is the lowest consistent surface, never an obstacle's
        /// top with ground visible beneath it. >= 0.
        double below_weight = 2.0;
        /// \brief A plane with more than this fraction of the patch's samples more than inlier_distance below
        /// it is rejected: it is an obstacle's top, not the ground; in [0, 1].
        double max_below_fraction = 0.1;
        int ransac_iterations = 48;  ///< the most candidate planes per patch, > 0
        /// \brief RANSAC stops early once the best plane so far, with inlier fraction w, would have been drawn
        /// with this probability (1 - (1 - w^3)^n >= it after n candidates; adaptive RANSAC), in (0, 1):
        /// flat open ground settles in a few candidates, cluttered patches use all ransac_iterations.
        double ransac_confidence = 0.999;
        int min_ransac_iterations = 8;  ///< candidates drawn before stopping early, in [1, ransac_iterations]
        unsigned seed = 7;           ///< RANSAC's random generator (deterministic per cell)

        /// \brief Empty when valid, else what is wrong, naming the option.
        std::string validate() const;
    };

    /// \brief The ground under a point cloud in the cloud's own frame (z up, roughly).
    ///
    /// Method: the points are binned into ground cells (cell_size); each cell's sample is its
    /// `low_rank`-th lowest z. For every cell with points, a plane z = a x + b y + c is fitted to the samples
    /// of the cells within fit_radius by RANSAC (candidate planes through three samples, scored by inliers
    /// minus a penalty for samples clearly below the plane; adaptive stopping, ransac_confidence), refined by least squares on the inliers. A plane
    /// steeper than max_slope_deg, with too few cells or inliers, or with more than max_below_fraction of the
    /// samples clearly below it is rejected; then the wider patch of fallback_radius is tried, and if that
    /// fails too there is no ground there: the caller treats such places as unknown. Planes follow slopes, so a hillside is ground and its points have small
    /// heights; curvature within a patch (a few metres) is absorbed by inlier_distance.
    class GroundSurface
    {
    public:
        /// \brief No ground anywhere.
        GroundSurface() = default;

        /// \brief Estimates the ground under `points` [m]; non-finite points are skipped.
        /// \throws InputError when the options are invalid.
        static GroundSurface estimate(const std::vector<Eigen::Vector3f> &points, const GroundOptions &options = {});

        /// \brief The ground height [m] at (x, y) [m]: the plane of the ground cell containing (x, y), or
        /// std::nullopt where there is no ground estimate (off the extent, no points, rejected plane).
        std::optional<double> heightAt(double x, double y) const;

        /// \brief Where a point stands on the ground, looking along `up` (a unit vector, e.g. gravity's up
        /// in this frame): its height above the ground along `up` [m] and its foot, the point of the ground
        /// plane straight below it. Uses the plane of the ground cell containing (p.x, p.y); std::nullopt where
        /// there is no ground there, or when `up` runs (nearly) parallel to the plane.
        std::optional<std::pair<double, Eigen::Vector3d>> heightAndFoot(const Eigen::Vector3d &p,
                                                                         const Eigen::Vector3d &up) const;

        /// \brief The ground cells with a plane.
        std::size_t groundCellCount() const;

    private:
        struct Plane
        {
            double a = 0.0, b = 0.0, c = 0.0;  ///< z = a x + b y + c
            bool valid = false;
        };
        std::optional<std::size_t> cellIndex(double x, double y) const;

        double cell_size_ = 1.0;
        double half_extent_ = 0.0;
        int cells_per_side_ = 0;
        std::vector<Plane> planes_;

        friend class GroundSurfaceBuilder;
    };
}  // namespace trav::labels
