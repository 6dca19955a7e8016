#pragma once
/// \file
/// \brief The geometry of a vehicle as trav-drive/1's `vehicle:` block gives it: wheel contact points and
/// the body footprint.

#include <Eigen/Core>

#include <array>
#include <optional>
#include <string>

namespace trav::drive
{
    /// \brief A vehicle's wheels and body. The vehicle frame: x forward, y left, z up, origin at the
    /// centre of the rear axle, `base_to_ground` above the ground. Defaults: the spec's example car.
    struct VehicleGeometry
    {
        double wheelbase = 2.8;    ///< rear axle to front axle [m], > 0
        double track_width = 1.6;  ///< left to right wheel centre [m], > 0
        double wheel_width = 0.3;  ///< tyre (or track) width [m], > 0
        double length = 4.5;       ///< body footprint length, for collision checking [m], > 0
        double width = 2.0;        ///< body footprint width [m], > 0
        /// \brief Rear bumper behind the rear axle [m], in [0, length]; absent: (length - wheelbase) / 2.
        std::optional<double> rear_overhang;
        double base_to_ground = 0.0;  ///< height of the vehicle frame's origin above the ground [m], >= 0
        std::optional<double> min_turning_radius;  ///< smallest turning radius [m], > 0 when given

        /// \brief The rear overhang [m]: `rear_overhang` when given, else (length - wheelbase) / 2.
        double rearOverhang() const;

        /// \brief The four wheel contact points in the vehicle frame [m], in the order rear-left,
        /// rear-right, front-left, front-right: x = 0 (rear) or wheelbase (front), y = +/- track_width / 2,
        /// z = -base_to_ground.
        std::array<Eigen::Vector3d, 4> wheelContactPoints() const;

        /// \brief Empty when valid, else what is wrong (names the field).
        std::string validate() const;
    };
}  // namespace trav::drive
