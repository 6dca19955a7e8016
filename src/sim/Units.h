#pragma once
/// \file
/// \brief Angle constants and the ruts' geometry the simulator's files share, defined once (private).

namespace trav::sim::detail
{
    inline constexpr double kPi = 3.14159265358979323846;
    inline constexpr double kTwoPi = 2.0 * kPi;
    inline constexpr double kDegree = kPi / 180.0;  ///< [rad]
    /// Wheel ruts' distance from a track's centreline [m]: the terrain's dips and the ruts' material.
    inline constexpr double kRutOffset = 0.8;
}  // namespace trav::sim::detail
