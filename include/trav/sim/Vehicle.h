#pragma once
/// \file
/// \brief The simulated vehicle: a car-like (bicycle-model) vehicle following the world's route with pure
/// pursuit, its poses on the terrain, and optional odometry drift.

#include "trav/drive/VehicleGeometry.h"
#include "trav/sim/World.h"

#include <Eigen/Geometry>

#include <cstdint>
#include <string>
#include <vector>

namespace trav::sim
{
    /// \brief The vehicle and how it is driven.
    struct VehicleOptions
    {
        /// \brief Its geometry (wheelbase, track, footprint; base_to_ground 0). min_turning_radius is
        /// ignored here: the drive's is wheelbase / tan(max_steering).
        drive::VehicleGeometry geometry;
        double max_steering = 0.5;              ///< front-wheel angle limit [rad], in (0, 1.2)
        double max_steering_rate = 0.8;         ///< [rad/s], > 0
        double min_speed = 3.0;                 ///< [m/s], > 0
        double max_speed = 6.0;                 ///< [m/s], >= min_speed
        double max_lateral_acceleration = 2.0;  ///< caps the speed in curves [m/s^2], > 0
        double max_acceleration = 1.0;          ///< [m/s^2], > 0
        double lookahead_time = 0.8;            ///< pure pursuit lookahead = max(min_lookahead, speed * this) [s]
        double min_lookahead = 3.0;             ///< [m], > 0

        /// \brief wheelbase / tan(max_steering) [m].
        double minTurningRadius() const;
        /// \brief The geometry with min_turning_radius set, for drive.yaml.
        drive::VehicleGeometry driveGeometry() const;
        /// \brief Empty when valid, else what is wrong (names the field).
        std::string validate() const;
    };

    /// \brief The planar motion of a car-like vehicle (bicycle model about the rear axle).
    struct BicycleState
    {
        Eigen::Vector2d rear_axle = Eigen::Vector2d::Zero();  ///< [m], world frame
        double yaw = 0.0;                                     ///< heading [rad]
        double speed = 0.0;                                   ///< [m/s]
        double steering = 0.0;                                ///< front-wheel angle [rad]
    };

    /// \brief Pure pursuit's lookahead distance [m] at `speed` [m/s]: max(min_lookahead, speed x lookahead_time).
    double lookaheadDistance(const VehicleOptions &vehicle, double speed);

    /// \brief Pure pursuit (Coulter 1992): turns the front wheels towards atan(2 L sin(alpha) / d) for the point
    /// `target` [m] (alpha its bearing from the heading [rad], d its distance from the rear axle [m], L the
    /// wheelbase), limited to +/- max_steering and changing by at most max_steering_rate x dt [s]. The route
    /// driver of the simulator and trav drive's path follower both steer with it.
    void steerTowards(BicycleState &state, const Eigen::Vector2d &target, const VehicleOptions &vehicle, double dt);

    /// \brief Bicycle kinematics, one explicit step: moves the rear axle `distance` [m] along the heading and
    /// turns the heading by distance x tan(steering) / wheelbase [rad] (wrapped into [-pi, pi]).
    void advance(BicycleState &state, double distance, double wheelbase);

    /// \brief One pose of the vehicle.
    struct VehicleState
    {
        std::int64_t stamp_ns = 0;  ///< [ns]
        /// \brief Vehicle frame (x forward, y left, z up, origin at the rear axle centre on the ground) ->
        /// world frame: z on the terrain under the rear axle, roll and pitch from the wheels' ground heights.
        Eigen::Isometry3d T_world_vehicle = Eigen::Isometry3d::Identity();
        double yaw = 0.0;       ///< heading [rad]
        double speed = 0.0;     ///< [m/s]
        double steering = 0.0;  ///< front-wheel angle [rad]
    };

    /// \brief The vehicle frame on the terrain for the planar pose `rear_axle` (the rear axle centre's x, y
    /// [m]) and heading `yaw` [rad]: origin between the rear wheels' ground points (plus base_to_ground along
    /// z), x towards the midpoint of the front wheels' ground points, z normal to both axles (roll and pitch
    /// from the four wheels' ground heights, World::heightAt). What driveRoute() reports.
    Eigen::Isometry3d vehiclePoseOnTerrain(const World &world, const drive::VehicleGeometry &geometry,
                                           const Eigen::Vector2d &rear_axle, double yaw);

    /// \brief The route point where driveRoute() starts for `seed` (a seed-dependent arc length; heading along
    /// the route).
    const RoutePoint &routeStart(const World &world, unsigned seed);

    /// \brief Drives the route for `duration` [s] and returns the poses every 1/pose_rate_hz from stamp 0
    /// (stamps are exact multiples of the period in nanoseconds). Bicycle kinematics integrated at 1 kHz;
    /// pure pursuit on the route's centreline; speed between min_speed and max_speed (a slow random
    /// variation from `seed`, capped by the lateral acceleration), starting at a seed-dependent place.
    /// \throws InputError for invalid options, duration < 0 or pose_rate_hz <= 0.
    std::vector<VehicleState> driveRoute(const World &world, const VehicleOptions &options, double duration,
                                         unsigned seed, double pose_rate_hz = 50.0);

    /// \brief How odometry drifts from the truth.
    struct OdometryDriftOptions
    {
        double yaw_bias = 0.0005;         ///< constant yaw-rate error [rad/s] (about 1.7 deg per minute)
        double yaw_random_walk = 0.0002;  ///< yaw-rate random walk [rad/s/sqrt(s)]
        double scale_error = 0.005;       ///< relative error of the distance travelled
        double vertical_drift = 0.002;    ///< height drift per metre travelled [m/m]

        /// \brief Empty when valid, else what is wrong (names the field).
        std::string validate() const;
    };

    /// \brief The poses an odometry with slowly accumulating yaw, scale and height error would report:
    /// equal to the truth at the first pose, then integrating the true motion increments with the errors.
    /// \throws InputError for invalid options.
    std::vector<Eigen::Isometry3d> driftedPoses(const std::vector<VehicleState> &truth,
                                                const OdometryDriftOptions &options, unsigned seed);
}  // namespace trav::sim
