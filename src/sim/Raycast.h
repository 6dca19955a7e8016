#pragma once
/// \file
/// \brief Casting rays into a world's data (private; World::raycast() is the public entry).

#include "WorldData.h"

#include <optional>

namespace trav::sim::detail
{
    /// \brief The first hit along `origin + t direction` (direction unit), 0 <= t <= max_range.
    std::optional<RayHit> castRay(const WorldData &world, const Eigen::Vector3d &origin,
                                  const Eigen::Vector3d &direction, double max_range, const RaycastOptions &options);

    /// \brief The ground normal (unit, z > 0) from central differences `half_baseline` [m] either side.
    Eigen::Vector3d groundNormal(const WorldData &world, double x, double y, double half_baseline);
}  // namespace trav::sim::detail
