#pragma once
/// \file
/// \brief Building the route: a smooth closed loop through random waypoints around the world's centre
/// (private).

#include "Noise.h"

#include "trav/sim/World.h"

#include <vector>

namespace trav::sim::detail
{
    /// \brief A closed loop counter-clockwise around the origin: a Catmull-Rom spline through `waypoints`
    /// random waypoints at `radius` (1 +- wobble), resampled every 1 / kRouteSamplesPerMetre m and smoothed
    /// until its smallest radius of curvature is at least `min_radius`.
    /// \throws std::logic_error when no attempt reaches min_radius (the parameters are inconsistent).
    Route makeLoopRoute(Random &random, double radius, double wobble, double min_radius, double half_width);

    /// \brief A circle of `radius` around the origin, counter-clockwise.
    Route makeCircleRoute(double radius, double half_width);

    /// \brief A point `offset` [m] to the left (negative: right) of the route at arc length `s` [m].
    Eigen::Vector2d besideRoute(const Route &route, double s, double offset);

    /// \brief The distance [m] from `p` to the nearest centreline sample (brute force; samples are 0.5 m apart).
    double distanceToRoute(const Route &route, const Eigen::Vector2d &p);

    /// \brief Fills s, heading, curvature, length and min_radius of a closed loop of points.
    Route finishRoute(const std::vector<Eigen::Vector2d> &points, double half_width);
}  // namespace trav::sim::detail
