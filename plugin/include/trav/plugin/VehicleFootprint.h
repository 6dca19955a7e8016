#pragma once
/// \file
/// \brief The vehicle's rectangular footprint and the grid cells it covers.

#include "trav/core/GridGeometry.h"

#include <Eigen/Core>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <string>

namespace trav::plugin
{
    /// \brief A rectangular vehicle body in the vehicle frame (x forward, y left, origin at the centre of
    /// the rear axle, the state's reference point): x in [-rear_overhang, length - rear_overhang],
    /// y in [-width / 2, width / 2]. Defaults are those of trav-drive/1's example car.
    struct VehicleFootprint
    {
        double length = 4.5;         ///< bumper to bumper [m], > 0
        double width = 2.0;          ///< [m], > 0
        double rear_overhang = 1.0;  ///< rear bumper behind the rear axle [m], in [0, length]

        /// \brief Empty when valid, else what is wrong.
        std::string validate() const;

        /// \brief Centre of the rectangle in the vehicle frame [m].
        Eigen::Vector2d centerInVehicle() const
        {
            return {length / 2.0 - rear_overhang, 0.0};
        }
        /// \brief Radius of the circle about the rectangle's centre that contains it [m].
        double circumscribedRadius() const;
        /// \brief Radius of the largest circle about the rectangle's centre inside it [m].
        double inscribedRadius() const;
        /// \brief Largest distance from the reference point (rear axle) to the body [m].
        double maxReachFromReference() const;
        /// \brief Distance from the reference point to the nearest edge of the body [m] (>= 0).
        double referenceDepth() const;

        /// \brief The four corners in the world for a pose (x, y [m], yaw [rad]), counter-clockwise.
        std::array<Eigen::Vector2d, 4> corners(double x, double y, double yaw) const;
    };

    /// \brief Calls `visit(CellIndex)` for every cell of `geometry` (also indices off the grid) whose
    /// square intersects the convex quadrilateral `corners`, row by row; stops early and returns false as
    /// soon as `visit` returns false. Conservative: a cell touched only on its boundary may be visited.
    template <typename Visitor>
    bool forEachCellInConvexQuad(const std::array<Eigen::Vector2d, 4> &corners, const GridGeometry &geometry,
                                 Visitor &&visit);

    /// \brief The x-extent [cells] of a convex quadrilateral given in continuous cell coordinates inside
    /// the strip row <= y <= row + 1; false when it does not reach into the strip.
    bool quadExtentInRow(const std::array<Eigen::Vector2d, 4> &quad, double y_min, double y_max, long row,
                         double &x_min, double &x_max);

    template <typename Visitor>
    bool forEachCellInConvexQuad(const std::array<Eigen::Vector2d, 4> &corners, const GridGeometry &geometry,
                                 Visitor &&visit)
    {
        std::array<Eigen::Vector2d, 4> quad;
        double y_min = std::numeric_limits<double>::infinity();
        double y_max = -y_min;
        for (std::size_t i = 0; i < 4; ++i)
        {
            quad[i] = (corners[i] - geometry.origin()) / geometry.resolution();
            y_min = std::min(y_min, quad[i].y());
            y_max = std::max(y_max, quad[i].y());
        }
        if (!std::isfinite(y_min) || !std::isfinite(y_max))
            return true;
        const long row_first = static_cast<long>(std::floor(y_min));
        const long row_last = static_cast<long>(std::floor(y_max));
        for (long row = row_first; row <= row_last; ++row)
        {
            double x_min = 0.0;
            double x_max = 0.0;
            if (!quadExtentInRow(quad, y_min, y_max, row, x_min, x_max))
                continue;
            const long col_last = static_cast<long>(std::floor(x_max));
            for (long col = static_cast<long>(std::floor(x_min)); col <= col_last; ++col)
                if (!visit(CellIndex{static_cast<int>(col), static_cast<int>(row)}))
                    return false;
        }
        return true;
    }
}  // namespace trav::plugin
