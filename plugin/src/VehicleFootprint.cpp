#include "trav/plugin/VehicleFootprint.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

namespace trav::plugin
{
    std::string VehicleFootprint::validate() const
    {
        std::ostringstream why;
        if (!std::isfinite(length) || length <= 0.0)
            why << "length: must be finite and > 0 [m], got " << length;
        else if (!std::isfinite(width) || width <= 0.0)
            why << "width: must be finite and > 0 [m], got " << width;
        else if (!std::isfinite(rear_overhang) || rear_overhang < 0.0 || rear_overhang > length)
            why << "rear_overhang: must lie in [0, length = " << length << "] [m], got " << rear_overhang;
        return why.str();
    }

    double VehicleFootprint::circumscribedRadius() const
    {
        return 0.5 * std::hypot(length, width);
    }

    double VehicleFootprint::inscribedRadius() const
    {
        return 0.5 * std::min(length, width);
    }

    double VehicleFootprint::maxReachFromReference() const
    {
        const double reach_x = std::max(rear_overhang, length - rear_overhang);
        return std::hypot(reach_x, width / 2.0);
    }

    double VehicleFootprint::referenceDepth() const
    {
        return std::min({rear_overhang, length - rear_overhang, width / 2.0});
    }

    std::array<Eigen::Vector2d, 4> VehicleFootprint::corners(double x, double y, double yaw) const
    {
        const double c = std::cos(yaw);
        const double s = std::sin(yaw);
        const auto toWorld = [&](double vx, double vy) -> Eigen::Vector2d {
            return {x + c * vx - s * vy, y + s * vx + c * vy};
        };
        const double rear = -rear_overhang;
        const double front = length - rear_overhang;
        const double half = width / 2.0;
        return {toWorld(rear, -half), toWorld(front, -half), toWorld(front, half), toWorld(rear, half)};
    }

    bool quadExtentInRow(const std::array<Eigen::Vector2d, 4> &quad, double y_min, double y_max, long row,
                         double &x_min, double &x_max)
    {
        // Vertices inside the strip and the crossings of the edges with the strip's boundary lines.
        const double lo = std::max(static_cast<double>(row), y_min);
        const double hi = std::min(static_cast<double>(row + 1), y_max);
        x_min = std::numeric_limits<double>::infinity();
        x_max = -std::numeric_limits<double>::infinity();
        for (std::size_t i = 0; i < 4; ++i)
        {
            const Eigen::Vector2d &a = quad[i];
            const Eigen::Vector2d &b = quad[(i + 1) % 4];
            if (a.y() >= lo && a.y() <= hi)
            {
                x_min = std::min(x_min, a.x());
                x_max = std::max(x_max, a.x());
            }
            for (const double line : {lo, hi})
            {
                if ((a.y() - line) * (b.y() - line) < 0.0)
                {
                    const double x = a.x() + (line - a.y()) / (b.y() - a.y()) * (b.x() - a.x());
                    x_min = std::min(x_min, x);
                    x_max = std::max(x_max, x);
                }
            }
        }
        return x_min <= x_max;
    }
}  // namespace trav::plugin
