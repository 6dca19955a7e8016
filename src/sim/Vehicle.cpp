#include "trav/sim/Vehicle.h"

#include "Noise.h"

#include "trav/core/Error.h"

#include <cmath>

namespace trav::sim
{
    namespace
    {
        constexpr std::int64_t kNanosecondsPerSecond = 1000000000;
        constexpr double kIntegrationStep = 0.001;  ///< [s]
        constexpr int kNearestSearch = 60;          ///< route samples searched either side of the last nearest

        /// Tracks the route point nearest to the vehicle and looks ahead along the route.
        class RouteFollower
        {
        public:
            RouteFollower(const Route &route, const Eigen::Vector2d &start)
              : route_(route)
            {
                double best = std::numeric_limits<double>::infinity();
                for (std::size_t i = 0; i < route.points.size(); ++i)
                    if (const double d = (route.points[i].xy - start).squaredNorm(); d < best)
                    {
                        best = d;
                        index_ = i;
                    }
            }

            /// The arc length of the route point nearest to `p` (searched near the previous one).
            double nearestS(const Eigen::Vector2d &p)
            {
                const auto n = static_cast<long>(route_.points.size());
                std::size_t best_index = index_;
                double best = std::numeric_limits<double>::infinity();
                for (long k = -kNearestSearch; k <= kNearestSearch; ++k)
                {
                    const auto i = static_cast<std::size_t>(((static_cast<long>(index_) + k) % n + n) % n);
                    if (const double d = (route_.points[i].xy - p).squaredNorm(); d < best)
                    {
                        best = d;
                        best_index = i;
                    }
                }
                index_ = best_index;
                return route_.points[index_].s;
            }

            /// The largest |curvature| [1/m] over [s, s + distance].
            double curvatureAhead(double s, double distance) const
            {
                double largest = 0.0;
                for (double u = 0.0; u <= distance; u += 1.0)
                    largest = std::max(largest, std::abs(route_.at(s + u).curvature));
                return largest;
            }

        private:
            const Route &route_;
            std::size_t index_ = 0;
        };

        using PlanarState = BicycleState;

        double wrapAngle(double angle)
        {
            return std::atan2(std::sin(angle), std::cos(angle));
        }

        Eigen::Isometry3d poseOnTerrain(const World &world, const drive::VehicleGeometry &geometry,
                                        const PlanarState &state)
        {
            return vehiclePoseOnTerrain(world, geometry, state.rear_axle, state.yaw);
        }

        /// Pure pursuit and speed control, integrated over one step of `dt` [s].
        class Driver
        {
        public:
            Driver(const World &world, const VehicleOptions &options, unsigned seed, const PlanarState &start)
              : route_(world.route())
              , options_(options)
              , follower_(world.route(), start.rear_axle)
              , speed_seed_(detail::streamSeed(seed, 78))
            {
            }

            void step(PlanarState &state, double time, double dt)
            {
                const double s = follower_.nearestS(state.rear_axle);
                steerTowards(state, route_.at(s + lookaheadDistance(options_, state.speed)).xy, options_, dt);
                accelerate(state, s, time, dt);
                advance(state, state.speed * dt, options_.geometry.wheelbase);
            }

        private:

            void accelerate(PlanarState &state, double s, double time, double dt) const
            {
                const double middle = 0.5 * (options_.min_speed + options_.max_speed);
                const double swing = 0.5 * (options_.max_speed - options_.min_speed);
                const double cruise =
                    middle + swing * std::clamp(1.6 * detail::valueNoise(speed_seed_, time / 12.0, 0.5), -1.0, 1.0);
                const double curvature = follower_.curvatureAhead(s, std::max(10.0, 2.0 * state.speed));
                const double in_curve = std::sqrt(options_.max_lateral_acceleration / std::max(curvature, 1e-6));
                const double target = std::clamp(std::min(cruise, in_curve), options_.min_speed, options_.max_speed);
                const double max_change = options_.max_acceleration * dt;
                state.speed += std::clamp(target - state.speed, -max_change, max_change);
            }

            const Route &route_;
            const VehicleOptions &options_;
            RouteFollower follower_;
            std::uint64_t speed_seed_;
        };

        PlanarState startState(const World &world, const VehicleOptions &options, unsigned seed)
        {
            const RoutePoint &start = routeStart(world, seed);
            PlanarState state;
            state.rear_axle = start.xy;
            state.yaw = start.heading;
            state.speed = options.min_speed;
            return state;
        }

        std::string positive(const char *field, double value)
        {
            if (!std::isfinite(value) || value <= 0.0)
                return std::string(field) + ": must be > 0, got " + std::to_string(value);
            return "";
        }
    }  // namespace

    double lookaheadDistance(const VehicleOptions &vehicle, double speed)
    {
        return std::max(vehicle.min_lookahead, speed * vehicle.lookahead_time);
    }

    void steerTowards(BicycleState &state, const Eigen::Vector2d &target, const VehicleOptions &vehicle, double dt)
    {
        const Eigen::Vector2d to_target = target - state.rear_axle;
        const double alpha = wrapAngle(std::atan2(to_target.y(), to_target.x()) - state.yaw);
        const double wanted =
            std::atan(2.0 * vehicle.geometry.wheelbase * std::sin(alpha) / std::max(to_target.norm(), 1e-6));
        const double limited = std::clamp(wanted, -vehicle.max_steering, vehicle.max_steering);
        const double max_change = vehicle.max_steering_rate * dt;
        state.steering = std::clamp(state.steering + std::clamp(limited - state.steering, -max_change, max_change),
                                    -vehicle.max_steering, vehicle.max_steering);
    }

    void advance(BicycleState &state, double distance, double wheelbase)
    {
        state.rear_axle += distance * Eigen::Vector2d(std::cos(state.yaw), std::sin(state.yaw));
        state.yaw = wrapAngle(state.yaw + distance * std::tan(state.steering) / wheelbase);
    }

    Eigen::Isometry3d vehiclePoseOnTerrain(const World &world, const drive::VehicleGeometry &geometry,
                                           const Eigen::Vector2d &rear_axle, double yaw)
    {
        const Eigen::Vector2d forward(std::cos(yaw), std::sin(yaw));
        const Eigen::Vector2d left(-forward.y(), forward.x());
        const auto ground = [&world](const Eigen::Vector2d &p) {
            return Eigen::Vector3d(p.x(), p.y(), world.heightAt(p.x(), p.y()));
        };
        const double half_track = geometry.track_width / 2.0;
        const Eigen::Vector2d front = rear_axle + geometry.wheelbase * forward;
        const Eigen::Vector3d rear_left = ground(rear_axle + half_track * left);
        const Eigen::Vector3d rear_right = ground(rear_axle - half_track * left);
        const Eigen::Vector3d front_left = ground(front + half_track * left);
        const Eigen::Vector3d front_right = ground(front - half_track * left);
        const Eigen::Vector3d rear_mid = 0.5 * (rear_left + rear_right);
        const Eigen::Vector3d x_axis = (0.5 * (front_left + front_right) - rear_mid).normalized();
        const Eigen::Vector3d left_axis = 0.5 * ((rear_left + front_left) - (rear_right + front_right));
        const Eigen::Vector3d z_axis = x_axis.cross(left_axis).normalized();
        Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
        T.linear().col(0) = x_axis;
        T.linear().col(1) = z_axis.cross(x_axis);
        T.linear().col(2) = z_axis;
        T.translation() = rear_mid + geometry.base_to_ground * z_axis;
        return T;
    }

    const RoutePoint &routeStart(const World &world, unsigned seed)
    {
        detail::Random random(detail::streamSeed(seed, 77));
        return world.route().at(random.uniform(0.0, world.route().length));
    }

    double VehicleOptions::minTurningRadius() const
    {
        return geometry.wheelbase / std::tan(max_steering);
    }

    drive::VehicleGeometry VehicleOptions::driveGeometry() const
    {
        drive::VehicleGeometry result = geometry;
        result.min_turning_radius = minTurningRadius();
        return result;
    }

    std::string VehicleOptions::validate() const
    {
        if (std::string problem = geometry.validate(); !problem.empty())
            return "geometry." + problem;
        if (!std::isfinite(max_steering) || max_steering <= 0.0 || max_steering >= 1.2)
            return "max_steering: must lie in (0, 1.2) rad, got " + std::to_string(max_steering);
        const std::pair<const char *, double> positives[] = {{"max_steering_rate", max_steering_rate},
                                                             {"min_speed", min_speed},
                                                             {"max_lateral_acceleration", max_lateral_acceleration},
                                                             {"max_acceleration", max_acceleration},
                                                             {"lookahead_time", lookahead_time},
                                                             {"min_lookahead", min_lookahead}};
        for (const auto &[field, value] : positives)
            if (std::string problem = positive(field, value); !problem.empty())
                return problem;
        if (!std::isfinite(max_speed) || max_speed < min_speed || max_speed > 30.0)
            return "max_speed: must lie in [min_speed, 30] m/s, got " + std::to_string(max_speed);
        return "";
    }

    std::string OdometryDriftOptions::validate() const
    {
        const std::pair<const char *, double> values[] = {{"yaw_bias", yaw_bias},
                                                          {"yaw_random_walk", yaw_random_walk},
                                                          {"scale_error", scale_error},
                                                          {"vertical_drift", vertical_drift}};
        for (const auto &[field, value] : values)
            if (!std::isfinite(value))
                return std::string(field) + ": must be finite";
        if (yaw_random_walk < 0.0)
            return "yaw_random_walk: must be >= 0, got " + std::to_string(yaw_random_walk);
        if (std::abs(scale_error) >= 0.5)
            return "scale_error: must lie in (-0.5, 0.5), got " + std::to_string(scale_error);
        return "";
    }

    std::vector<VehicleState> driveRoute(const World &world, const VehicleOptions &options, double duration,
                                         unsigned seed, double pose_rate_hz)
    {
        throwIfInvalid(options, "VehicleOptions");
        if (!std::isfinite(duration) || duration < 0.0)
            throw InputError("driveRoute: duration must be >= 0 s, got " + std::to_string(duration));
        if (!std::isfinite(pose_rate_hz) || pose_rate_hz <= 0.0 || pose_rate_hz > 1000.0)
            throw InputError("driveRoute: pose_rate_hz must lie in (0, 1000], got " + std::to_string(pose_rate_hz));
        const auto period_ns = static_cast<std::int64_t>(std::llround(1e9 / pose_rate_hz));
        const double period = static_cast<double>(period_ns) / 1e9;
        const int substeps = std::max(1, static_cast<int>(std::ceil(period / kIntegrationStep - 1e-9)));
        const double dt = period / substeps;
        const auto poses = static_cast<std::size_t>(std::ceil(duration / period - 1e-9)) + 1;
        PlanarState state = startState(world, options, seed);
        Driver driver(world, options, seed, state);
        std::vector<VehicleState> track;
        track.reserve(poses);
        for (std::size_t k = 0; k < poses; ++k)
        {
            VehicleState pose;
            pose.stamp_ns = static_cast<std::int64_t>(k) * period_ns;
            pose.T_world_vehicle = poseOnTerrain(world, options.geometry, state);
            pose.yaw = state.yaw;
            pose.speed = state.speed;
            pose.steering = state.steering;
            track.push_back(pose);
            for (int i = 0; i < substeps; ++i)
                driver.step(state, static_cast<double>(pose.stamp_ns) / kNanosecondsPerSecond + i * dt, dt);
        }
        return track;
    }

    std::vector<Eigen::Isometry3d> driftedPoses(const std::vector<VehicleState> &truth,
                                                const OdometryDriftOptions &options, unsigned seed)
    {
        throwIfInvalid(options, "OdometryDriftOptions");
        std::vector<Eigen::Isometry3d> drifted;
        if (truth.empty())
            return drifted;
        detail::Random random(detail::streamSeed(seed, 91));
        const double vertical_sign = random.chance(0.5) ? 1.0 : -1.0;
        double yaw_rate_error = options.yaw_bias;
        drifted.push_back(truth.front().T_world_vehicle);
        for (std::size_t k = 1; k < truth.size(); ++k)
        {
            const double dt = static_cast<double>(truth[k].stamp_ns - truth[k - 1].stamp_ns) / kNanosecondsPerSecond;
            yaw_rate_error += options.yaw_random_walk * std::sqrt(dt) * random.normal();
            Eigen::Isometry3d step = truth[k - 1].T_world_vehicle.inverse(Eigen::Isometry) * truth[k].T_world_vehicle;
            const double travelled = step.translation().norm();
            step.translation() *= 1.0 + options.scale_error;
            step.translation().z() += vertical_sign * options.vertical_drift * travelled;
            step.linear() =
                Eigen::AngleAxisd(yaw_rate_error * dt, Eigen::Vector3d::UnitZ()).toRotationMatrix() * step.linear();
            Eigen::Isometry3d next = drifted.back() * step;
            next.linear() = Eigen::Quaterniond(next.linear()).normalized().toRotationMatrix();
            drifted.push_back(next);
        }
        return drifted;
    }
}  // namespace trav::sim
