#include "StripRaster.h"

#include <algorithm>
#include <cmath>

namespace trav::labels::detail
{
    namespace
    {
        /// Cells are shrunk by this much before the crossing test, so a segment running along a border
        /// touches neither neighbour.
        constexpr double kBorderTolerance = 1e-9;

        /// Liang-Barsky: narrows [t0, t1] to where p + t d lies within [lo, hi] along one axis.
        bool clipAxis(double p, double d, double lo, double hi, double &t0, double &t1)
        {
            if (std::abs(d) < 1e-15)
                return p > lo && p < hi;
            double ta = (lo - p) / d;
            double tb = (hi - p) / d;
            if (ta > tb)
                std::swap(ta, tb);
            t0 = std::max(t0, ta);
            t1 = std::min(t1, tb);
            return t0 < t1;
        }

        /// floor(coordinate) clamped to [0, size - 1], safe for coordinates far off the grid.
        int clampedIndex(double coordinate, int size)
        {
            return static_cast<int>(std::clamp(std::floor(coordinate), 0.0, static_cast<double>(size - 1)));
        }
    }  // namespace

    double distanceToSegment(const Eigen::Vector2d &p, const Eigen::Vector2d &a, const Eigen::Vector2d &b)
    {
        const Eigen::Vector2d ab = b - a;
        const double length_squared = ab.squaredNorm();
        if (length_squared <= 0.0)
            return (p - a).norm();
        const double t = std::clamp((p - a).dot(ab) / length_squared, 0.0, 1.0);
        return (p - (a + t * ab)).norm();
    }

    bool segmentCrossesCell(const Eigen::Vector2d &a, const Eigen::Vector2d &b, int row, int col)
    {
        const Eigen::Vector2d d = b - a;
        double t0 = 0.0;
        double t1 = 1.0;
        const double lo_u = row + kBorderTolerance, hi_u = row + 1.0 - kBorderTolerance;
        const double lo_v = col + kBorderTolerance, hi_v = col + 1.0 - kBorderTolerance;
        if (d.squaredNorm() <= 0.0)
            return a.x() > lo_u && a.x() < hi_u && a.y() > lo_v && a.y() < hi_v;
        return clipAxis(a.x(), d.x(), lo_u, hi_u, t0, t1) && clipAxis(a.y(), d.y(), lo_v, hi_v, t0, t1);
    }

    void drawStrip(cv::Mat &mask, const Eigen::Vector2d &a, const Eigen::Vector2d &b, double half_width)
    {
        const double reach = std::max(half_width, 0.0) + 1.0;
        if (!a.allFinite() || !b.allFinite() || !std::isfinite(reach) || std::max(a.x(), b.x()) + reach < 0.0 ||
            std::max(a.y(), b.y()) + reach < 0.0 || std::min(a.x(), b.x()) - reach >= mask.rows ||
            std::min(a.y(), b.y()) - reach >= mask.cols)
            return;
        const int row_begin = clampedIndex(std::min(a.x(), b.x()) - reach, mask.rows);
        const int row_end = clampedIndex(std::max(a.x(), b.x()) + reach, mask.rows);
        const int col_begin = clampedIndex(std::min(a.y(), b.y()) - reach, mask.cols);
        const int col_end = clampedIndex(std::max(a.y(), b.y()) + reach, mask.cols);
        for (int row = row_begin; row <= row_end; ++row)
        {
            auto *cells = mask.ptr<std::uint8_t>(row);
            for (int col = col_begin; col <= col_end; ++col)
            {
                if (cells[col] != 0)
                    continue;
                const Eigen::Vector2d centre(row + 0.5, col + 0.5);
                if (distanceToSegment(centre, a, b) <= half_width || segmentCrossesCell(a, b, row, col))
                    cells[col] = 255;
            }
        }
    }
}  // namespace trav::labels::detail
