#pragma once
/// \file
/// \brief The exact line integral of a piecewise-constant cell field along a segment: the one walk that the
/// traversability objective (trav::plugin's PlanningMap) and Hybrid-A*'s primitive tables (trav::planners)
/// both charge motions with, so that "objective cost == primitive cost" holds by construction, not by a copy.
/// Standard C++ only.

#include <algorithm>
#include <cmath>
#include <limits>

namespace trav::curves
{
    /// \brief Where a grid of cells lies in the plane. Cell (x, y) covers [origin_x + x r, origin_x + (x + 1) r)
    /// x [origin_y + y r, origin_y + (y + 1) r), r = resolution.
    struct CellGridPlacement
    {
        double resolution = 0.0;  ///< cell edge [m], > 0
        double origin_x = 0.0;    ///< lower-left corner of cell (0, 0) [m]
        double origin_y = 0.0;    ///< [m]
        long size_x = 0;          ///< cells along x
        long size_y = 0;          ///< cells along y
    };

    /// \brief Exact integral along the segment (ax, ay) -> (bx, by) [m] of the field that is `value_of(x, y)`
    /// inside cell (x, y) of `grid` and `outside_value` off it [field units x m].
    ///
    /// The segment is walked cell by cell (Amanatides & Woo 1987), so the result is the sum over the crossed
    /// cells of value x length inside the cell; on a cell boundary the cell on the far side counts (the cell of
    /// floor((p - origin) / r)). A value of +infinity makes the integral +infinity when the segment has positive
    /// length in its cell. A zero-length segment integrates to 0.
    /// \param value_of callable (long x, long y) -> double, called for cells on the grid only
    template <typename CellValue>
    double segmentIntegral(const CellGridPlacement &grid, const CellValue &value_of, double outside_value, double ax,
                           double ay, double bx, double by)
    {
        const double length = std::hypot(bx - ax, by - ay);
        if (!(length > 0.0))
            return 0.0;
        const double r = grid.resolution;
        // Continuous cell coordinates.
        const double pax = (ax - grid.origin_x) / r;
        const double pay = (ay - grid.origin_y) / r;
        const double dirx = (bx - grid.origin_x) / r - pax;
        const double diry = (by - grid.origin_y) / r - pay;
        const auto valueAt = [&](long cx, long cy) -> double {
            if (cx < 0 || cy < 0 || cx >= grid.size_x || cy >= grid.size_y)
                return outside_value;
            return value_of(cx, cy);
        };
        long cx = static_cast<long>(std::floor(pax));
        long cy = static_cast<long>(std::floor(pay));
        // Most of Hybrid-A*'s primitive chords stay inside one cell: the walk below would give value x length too.
        if (cx == static_cast<long>(std::floor(pax + dirx)) && cy == static_cast<long>(std::floor(pay + diry)))
            return valueAt(cx, cy) * length;
        constexpr double kInfinity = std::numeric_limits<double>::infinity();
        const int step_x = dirx > 0.0 ? 1 : (dirx < 0.0 ? -1 : 0);
        const int step_y = diry > 0.0 ? 1 : (diry < 0.0 ? -1 : 0);
        // Parameter t in [0, 1] along the segment at which the next x / y cell boundary is crossed.
        const auto firstCrossing = [](double p, double d, long c, int step) {
            if (step == 0)
                return kInfinity;
            const double boundary = step > 0 ? static_cast<double>(c + 1) : static_cast<double>(c);
            return (boundary - p) / d;
        };
        double t_next_x = firstCrossing(pax, dirx, cx, step_x);
        double t_next_y = firstCrossing(pay, diry, cy, step_y);
        const double t_delta_x = step_x != 0 ? 1.0 / std::abs(dirx) : kInfinity;
        const double t_delta_y = step_y != 0 ? 1.0 / std::abs(diry) : kInfinity;
        double t = 0.0;
        double integral = 0.0;
        // Bound the walk: a segment crosses at most |dx| + |dy| + 2 cells.
        const long max_cells = static_cast<long>(std::abs(dirx) + std::abs(diry)) + 4;
        for (long i = 0; i < max_cells && t < 1.0; ++i)
        {
            const double t_exit = std::min({t_next_x, t_next_y, 1.0});
            const double piece = (t_exit - t) * length;
            if (piece > 0.0)
            {
                const double value = valueAt(cx, cy);
                integral += std::isinf(value) ? value : value * piece;
            }
            t = t_exit;
            if (t >= 1.0)
                break;
            if (t_next_x <= t_next_y)
            {
                cx += step_x;
                t_next_x += t_delta_x;
            }
            else
            {
                cy += step_y;
                t_next_y += t_delta_y;
            }
        }
        return integral;
    }
}  // namespace trav::curves
