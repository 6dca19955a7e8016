#include "trav/core/GridGeometry.h"

#include "trav/core/Error.h"
#include "trav/core/InputLimits.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <sstream>

namespace trav
{
    GridGeometry::GridGeometry(double resolution, const Eigen::Vector2d &origin, int size_x, int size_y)
      : resolution_(resolution), origin_(origin), size_x_(size_x), size_y_(size_y)
    {
        std::ostringstream why;
        if (!std::isfinite(resolution) || resolution <= 0.0)
            why << "resolution must be finite and > 0 [m], got " << resolution;
        else if (!origin.allFinite())
            why << "origin must be finite [m], got (" << origin.x() << ", " << origin.y() << ")";
        else if (size_x <= 0 || size_y <= 0)
            why << "grid size must be positive, got " << size_x << " x " << size_y;
        else if (std::int64_t{size_x} * size_y > limits::kMaxGridCells)
            why << size_x << " x " << size_y << " cells is more than the limit of " << limits::kMaxGridCells
                << " cells (limits::kMaxGridCells)";
        else if (resolution * std::max(size_x, size_y) > limits::kMaxGridExtent)
            why << "the grid spans " << resolution * std::max(size_x, size_y) << " m (resolution " << resolution
                << " m x " << std::max(size_x, size_y) << " cells), more than the limit of " << limits::kMaxGridExtent
                << " m (limits::kMaxGridExtent)";
        else if (origin.cwiseAbs().maxCoeff() > limits::kMaxGridCoordinate)
            why << "origin (" << origin.x() << ", " << origin.y() << ") m lies farther from 0 than the limit of "
                << limits::kMaxGridCoordinate << " m (limits::kMaxGridCoordinate)";
        if (!why.str().empty())
            throw InputError("grid geometry: " + why.str());
    }

    CellIndex GridGeometry::cellOf(const Eigen::Vector2d &point) const
    {
        const double fx = std::floor((point.x() - origin_.x()) / resolution_);
        const double fy = std::floor((point.y() - origin_.y()) / resolution_);
        // Clamp before the cast so that far-away or non-finite points give an off-grid index, not UB.
        const auto clampToInt = [](double v) {
            if (!std::isfinite(v))
                return -1;
            constexpr double kLimit = 1e9;
            return static_cast<int>(std::max(-kLimit, std::min(kLimit, v)));
        };
        return {clampToInt(fx), clampToInt(fy)};
    }
}  // namespace trav
