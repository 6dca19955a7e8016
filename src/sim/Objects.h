#pragma once
/// \file
/// \brief The analytic objects of a world (private): ray intersection, footprints, and the uniform grid that
/// finds them.

#include "WorldData.h"

#include <Eigen/Core>

#include <optional>

namespace trav::sim::detail
{
    /// \brief Half width [m] to which thin obstructing objects are widened in the ground truth.
    constexpr double kMinFootprintHalfWidth = 0.15;

    /// \brief An intersection of a ray with a primitive.
    struct ObjectIntersection
    {
        double t = 0.0;                                     ///< ray parameter [m]
        Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();  ///< unit, world frame (outward)
    };

    /// \brief The primitive of `object` standing on ground of height `ground_z` [m] under its centre.
    Primitive makePrimitive(const WorldObject &object, double ground_z);

    /// \brief The first intersection of `origin + t direction` with the primitive for t in (t_min, t_max).
    std::optional<ObjectIntersection> intersect(const Primitive &primitive, const Eigen::Vector3d &origin,
                                                const Eigen::Vector3d &direction, double t_min, double t_max);

    /// \brief Whether (x, y) lies in the primitive's obstructing footprint (see World::groundTruthAt()).
    bool inFootprint(const Primitive &primitive, double x, double y);

    /// \brief A grid of `cell` [m] over `bounds` listing the primitives overlapping each cell.
    ObjectGrid makeObjectGrid(const std::vector<Primitive> &primitives, const WorldBounds &bounds, double cell);

    /// \brief The cell index of (x, y) in the grid, or -1 outside it.
    int objectCellOf(const ObjectGrid &grid, double x, double y);
}  // namespace trav::sim::detail
