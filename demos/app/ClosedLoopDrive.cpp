#include "ClosedLoopDrive.h"

#include "CliSupport.h"
#include "MapRendering.h"
#include "PlanningJob.h"

#include "trav/core/Error.h"
#include "trav/io/AtomicFile.h"
#include "trav/learning/TraversabilityModel.h"
#include "trav/plugin/CostLayer.h"
#include "trav/sim/Sensors.h"

#include <ATen/Parallel.h>
#include <nlohmann/json.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <limits>
#include <sstream>

namespace trav::app
{
    namespace
    {
        namespace fs = std::filesystem;
        using Clock = std::chrono::steady_clock;

        constexpr double kStopMargin = 0.5;        ///< [m] the follower stops this short of a path's end
        constexpr double kGlobalPathStep = 0.5;    ///< [m] spacing of the global path's points
        constexpr double kRouteSamplePeriod = 0.1;  ///< [s] route.csv rate
        constexpr double kMapResolution = 0.2;     ///< [m] route.png cells
        constexpr double kMapMargin = 15.0;        ///< [m] route.png margin around the drive

        double milliseconds(Clock::time_point from, Clock::time_point to)
        {
            return std::chrono::duration<double, std::milli>(to - from).count();
        }

        /// SplitMix64 of (seed, frame, stream): the sensor noise of each frame.
        std::uint64_t sensorSeed(unsigned seed, std::size_t frame, std::uint64_t stream)
        {
            std::uint64_t z = (static_cast<std::uint64_t>(seed) << 32) ^ (static_cast<std::uint64_t>(frame) * 4 + stream);
            z += 0x9e3779b97f4a7c15ULL;
            z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
            z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
            return z ^ (z >> 31);
        }

        /// The path the vehicle is asked to drive (a mission's waypoints): poses every kGlobalPathStep.
        struct GlobalPath
        {
            std::vector<curves::Pose2D> poses;
            std::vector<double> s;

            double length() const
            {
                return s.empty() ? 0.0 : s.back();
            }
            const curves::Pose2D &at(double arc) const
            {
                const auto it = std::lower_bound(s.begin(), s.end(), arc);
                return poses[std::min<std::size_t>(static_cast<std::size_t>(it - s.begin()), poses.size() - 1)];
            }
        };

        GlobalPath routePath(const sim::Route &route, double start_s, double distance)
        {
            GlobalPath path;
            for (double u = 0.0;; u += kGlobalPathStep)
            {
                const double d = std::min(u, distance);
                const sim::RoutePoint &p = route.at(start_s + d);
                path.poses.push_back({p.xy.x(), p.xy.y(), p.heading});
                path.s.push_back(d);
                if (d >= distance)
                    break;
            }
            return path;
        }

        GlobalPath straightPath(const curves::Pose2D &start, const Eigen::Vector2d &goal)
        {
            GlobalPath path;
            const Eigen::Vector2d a(start.x, start.y);
            const double length = (goal - a).norm();
            const double heading = std::atan2(goal.y() - a.y(), goal.x() - a.x());
            for (double u = 0.0;; u += kGlobalPathStep)
            {
                const double d = std::min(u, length);
                const Eigen::Vector2d p = a + (length > 0.0 ? d / length : 0.0) * (goal - a);
                path.poses.push_back({p.x(), p.y(), heading});
                path.s.push_back(d);
                if (d >= length)
                    break;
            }
            return path;
        }

        /// Progress along the global path: the nearest point, searched in a window ahead of the last one.
        class Progress
        {
        public:
            explicit Progress(const GlobalPath &path) : path_(path) {}

            double update(const Eigen::Vector2d &p)
            {
                const std::size_t first = index_ >= 20 ? index_ - 20 : 0;
                const std::size_t last = std::min(path_.poses.size(), index_ + 200);
                double best = std::numeric_limits<double>::infinity();
                for (std::size_t i = first; i < last; ++i)
                    if (const double d = std::hypot(path_.poses[i].x - p.x(), path_.poses[i].y - p.y()); d < best)
                    {
                        best = d;
                        index_ = i;
                    }
                return path_.s[index_];
            }
            double s() const
            {
                return path_.s[index_];
            }

        private:
            const GlobalPath &path_;
            std::size_t index_ = 0;
        };

        /// The world's ground truth around the drive as a map: traversable p = 1, non-traversable lethal,
        /// outside the world unobserved.
        TraversabilityMap groundTruthMap(const sim::World &world, Eigen::Vector2d low, Eigen::Vector2d high)
        {
            const sim::WorldBounds &bounds = world.bounds();
            low = low.array() - kMapMargin;
            high = high.array() + kMapMargin;
            low = low.cwiseMax(Eigen::Vector2d(bounds.min_x, bounds.min_y));
            high = high.cwiseMin(Eigen::Vector2d(bounds.max_x, bounds.max_y));
            const int nx = std::max(1, static_cast<int>(std::ceil((high.x() - low.x()) / kMapResolution)));
            const int ny = std::max(1, static_cast<int>(std::ceil((high.y() - low.y()) / kMapResolution)));
            TraversabilityMap map(GridGeometry(kMapResolution, low, nx, ny));
            for (int y = 0; y < ny; ++y)
                for (int x = 0; x < nx; ++x)
                {
                    const Eigen::Vector2d c = map.geometry().cellCenter({x, y});
                    switch (world.groundTruthAt(c.x(), c.y()))
                    {
                    case sim::GroundTruth::Traversable:
                        map.setObserved({x, y}, 1.0F, false);
                        break;
                    case sim::GroundTruth::NonTraversable:
                        map.setObserved({x, y}, 0.0F, true);
                        break;
                    case sim::GroundTruth::Unknown:
                        break;
                    }
                }
            return map;
        }

        nlohmann::ordered_json eventJson(const DriveEvent &event)
        {
            return {{"t", event.t}, {"x", event.pose.x}, {"y", event.pose.y}, {"yaw", event.pose.yaw}};
        }

        std::string positive(const char *field, double value)
        {
            if (!std::isfinite(value) || value <= 0.0)
                return std::string(field) + ": must be > 0, got " + std::to_string(value);
            return "";
        }
    }  // namespace

    // ---------------------------------------------------------------------------------------------------------
    // PathFollower

    PathFollower::PathFollower(const sim::VehicleOptions &vehicle, double cruise, double braking)
      : vehicle_(vehicle)
      , cruise_(cruise)
      , braking_(braking)
    {
        throwIfInvalid(vehicle, "PathFollower: vehicle");
        if (!(cruise > 0.0) || !(braking > 0.0))
            throw InputError("PathFollower: cruise speed and braking must be > 0");
    }

    void PathFollower::setPath(std::vector<curves::Pose2D> path)
    {
        path_ = std::move(path);
        s_.assign(path_.size(), 0.0);
        for (std::size_t i = 1; i < path_.size(); ++i)
            s_[i] = s_[i - 1] + std::hypot(path_[i].x - path_[i - 1].x, path_[i].y - path_[i - 1].y);
        nearest_ = 0;
    }

    void PathFollower::clearPath()
    {
        path_.clear();
        s_.clear();
        nearest_ = 0;
    }

    double PathFollower::remaining() const
    {
        return hasPath() ? s_.back() - s_[nearest_] : 0.0;
    }

    double PathFollower::distanceToPath(const Eigen::Vector2d &p) const
    {
        if (!hasPath())
            return std::numeric_limits<double>::infinity();
        return std::hypot(path_[nearest_].x - p.x(), path_[nearest_].y - p.y());
    }

    void PathFollower::updateNearest(const Eigen::Vector2d &p)
    {
        // Forward from the last nearest point, at most 5 m of arc (the path may pass near itself later: do not
        // jump there).
        double best = std::hypot(path_[nearest_].x - p.x(), path_[nearest_].y - p.y());
        std::size_t best_index = nearest_;
        for (std::size_t i = nearest_ + 1; i < path_.size() && s_[i] <= s_[nearest_] + 5.0; ++i)
            if (const double d = std::hypot(path_[i].x - p.x(), path_[i].y - p.y()); d < best)
            {
                best = d;
                best_index = i;
            }
        nearest_ = best_index;
    }

    std::size_t PathFollower::indexAt(double s) const
    {
        const auto it = std::lower_bound(s_.begin() + static_cast<long>(nearest_), s_.end(), s);
        return std::min<std::size_t>(static_cast<std::size_t>(it - s_.begin()), path_.size() - 1);
    }

    double PathFollower::curvatureAhead(double distance) const
    {
        double largest = 0.0;
        const double start = s_[nearest_];
        for (double u = 0.0; u < distance && start + u < s_.back(); u += 0.5)
        {
            const std::size_t a = indexAt(start + u);
            const std::size_t b = indexAt(start + u + 1.0);
            if (b > a && s_[b] - s_[a] > 0.25)
                largest = std::max(largest, std::abs(curves::wrapAngle(path_[b].yaw - path_[a].yaw)) / (s_[b] - s_[a]));
        }
        return largest;
    }

    double PathFollower::step(VehicleMotion &state, double dt)
    {
        const double wheelbase = vehicle_.geometry.wheelbase;
        double target_speed = 0.0;
        if (hasPath())
        {
            updateNearest(state.rear_axle);
            const double wanted_s = s_[nearest_] + sim::lookaheadDistance(vehicle_, state.speed);
            Eigen::Vector2d target;
            if (wanted_s <= s_.back())
            {
                const curves::Pose2D &p = path_[indexAt(wanted_s)];
                target = {p.x, p.y};
            }
            else
            {
                const curves::Pose2D &end = path_.back();
                const double beyond = wanted_s - s_.back();
                target = {end.x + beyond * std::cos(end.yaw), end.y + beyond * std::sin(end.yaw)};
            }
            sim::steerTowards(state, target, vehicle_, dt);

            const double curvature = curvatureAhead(std::max(10.0, 2.0 * state.speed));
            const double in_curve = std::sqrt(vehicle_.max_lateral_acceleration / std::max(curvature, 1e-6));
            const double to_end = std::max(0.0, remaining() - kStopMargin);
            target_speed = std::min({cruise_, in_curve, std::sqrt(2.0 * braking_ * to_end)});
        }
        const double change = target_speed - state.speed;
        state.speed = std::max(0.0, state.speed + std::clamp(change, -braking_ * dt, vehicle_.max_acceleration * dt));
        const double moved = state.speed * dt;
        sim::advance(state, moved, wheelbase);
        return moved;
    }

    // ---------------------------------------------------------------------------------------------------------
    // Collision check

    FootprintCheck checkFootprint(const sim::World &world, const drive::VehicleGeometry &geometry,
                                  const curves::Pose2D &pose, double spacing)
    {
        if (!(spacing > 0.0))
            throw InputError("checkFootprint: spacing must be > 0");
        const double rear = geometry.rearOverhang();
        const int nx = static_cast<int>(std::ceil(geometry.length / spacing - 1e-9));
        const int ny = static_cast<int>(std::ceil(geometry.width / spacing - 1e-9));
        const double c = std::cos(pose.yaw), s = std::sin(pose.yaw);
        FootprintCheck check;
        for (int i = 0; i <= nx; ++i)
        {
            const double u = -rear + std::min(i * spacing, geometry.length);
            for (int j = 0; j <= ny; ++j)
            {
                const double v = -geometry.width / 2.0 + std::min(j * spacing, geometry.width);
                const double x = pose.x + c * u - s * v;
                const double y = pose.y + s * u + c * v;
                ++check.samples;
                switch (world.groundTruthAt(x, y))
                {
                case sim::GroundTruth::NonTraversable:
                    ++check.non_traversable;
                    break;
                case sim::GroundTruth::Unknown:
                    ++check.unknown;
                    break;
                case sim::GroundTruth::Traversable:
                    break;
                }
            }
        }
        return check;
    }

    // ---------------------------------------------------------------------------------------------------------
    // Options

    plugin::PlanningOptions ClosedLoopOptions::defaultClosedLoopPlanning()
    {
        plugin::PlanningOptions planning = LiveRunOptions::defaultLivePlanning();
        planning.space = plugin::SpaceType::Dubins;  // the follower drives forward only
        // Cost 1 + 12 (1 - T) per metre: a detour of 12 m pays for a metre on T = 0 ground. With the default weight
        // of 4 the plans cut curves over low-T fringes of the track (3 collisions in 300 m on offroad-summer seed 8,
        // where this weight was chosen; held-out seeds 11-13: 0 collisions either way, docs/BENCHMARKS.md).
        planning.cost.weight = 12.0;
        return planning;
    }

    std::string ClosedLoopOptions::validate() const
    {
        if (model.empty() || out.empty())
            return "model and out are required";
        if (goal && !goal->allFinite())
            return "goal: must be finite";
        const std::pair<const char *, double> positives[] = {{"distance", distance},
                                                             {"max_time", max_time},
                                                             {"plan_time", plan_time},
                                                             {"goal_tolerance", goal_tolerance},
                                                             {"min_horizon", min_horizon},
                                                             {"braking", braking},
                                                             {"collision_spacing", collision_spacing}};
        for (const auto &[field, value] : positives)
            if (std::string problem = positive(field, value); !problem.empty())
                return problem;
        if (!std::isfinite(frames_per_second) || frames_per_second <= 0.0 || frames_per_second > 20.0)
            return "frames_per_second: must lie in (0, 20], got " + std::to_string(frames_per_second);
        if (!std::isfinite(horizon) || horizon <= min_horizon)
            return "horizon: must be > min_horizon, got " + std::to_string(horizon);
        if (std::string problem = vehicle_planning.validate(); !problem.empty())
            return problem;
        if (max_failed_frames < 1)
            return "max_failed_frames: must be >= 1, got " + std::to_string(max_failed_frames);
        if (max_interventions < 0)
            return "max_interventions: must be >= 0, got " + std::to_string(max_interventions);
        if (!std::isfinite(intervention_skip) || intervention_skip < 0.0)
            return "intervention_skip: must be >= 0, got " + std::to_string(intervention_skip);
        if (!std::isfinite(integration_step) || integration_step <= 0.0 || integration_step > 0.05)
            return "integration_step: must lie in (0, 0.05] s, got " + std::to_string(integration_step);
        if (std::string problem = threadsProblem(threads); !problem.empty())
            return problem;
        if (std::string problem = simulation.lidar.validate(); !problem.empty())
            return "simulation.lidar." + problem;
        if (std::string problem = simulation.camera.validate(); !problem.empty())
            return "simulation.camera." + problem;
        if (std::string problem = simulation.vehicle.validate(); !problem.empty())
            return "simulation.vehicle." + problem;
        if (!std::isfinite(cruise_speed) || cruise_speed <= 0.0 || cruise_speed > simulation.vehicle.max_speed)
            return "cruise_speed: must lie in (0, vehicle max_speed = " + std::to_string(simulation.vehicle.max_speed) +
                   "] m/s, got " + std::to_string(cruise_speed);
        if (planning.space != plugin::SpaceType::Dubins)
            return "planning.space: must be dubins (the follower drives forward only)";
        if (std::string problem = layer.validate(); !problem.empty())
            return "layer." + problem;
        if (std::string problem = prototypes.validate(); !problem.empty())
            return "prototypes." + problem;
        return planning.validate();
    }

    // ---------------------------------------------------------------------------------------------------------
    // The closed loop

    ClosedLoopSummary runClosedLoopDrive(const ClosedLoopOptions &options, const ClosedLoopProgressCallback &progress)
    {
        throwIfInvalid(options, "trav drive");
        requireEmptyOrAbsent(options.out);

        sim::SimulationOptions simulation = options.simulation;
        simulation.scenario = options.scenario;
        simulation.seed = options.seed;
        const drive::DriveSpec rig = sim::simulatedRig(simulation);
        const drive::VehicleGeometry &geometry = simulation.vehicle.geometry;
        const sim::World world = sim::simulatedWorld(simulation);

        // Start, goal and the global path.
        ClosedLoopSummary summary;
        const sim::RoutePoint &start_point =
            options.start_at_seeded_point ? sim::routeStart(world, options.seed) : world.route().points.front();
        summary.start = {start_point.xy.x(), start_point.xy.y(), start_point.heading};
        GlobalPath global;
        if (options.goal)
        {
            const Eigen::Vector2d goal = *options.goal;
            const std::string where = "goal " + std::to_string(goal.x()) + "," + std::to_string(goal.y());
            if (!world.bounds().contains(goal.x(), goal.y()))
            {
                const sim::WorldBounds &b = world.bounds();
                throw InputError(where + ": outside the world [" + std::to_string(b.min_x) + ", " +
                                 std::to_string(b.max_x) + "] x [" + std::to_string(b.min_y) + ", " +
                                 std::to_string(b.max_y) + "]");
            }
            if (world.groundTruthAt(goal.x(), goal.y()) != sim::GroundTruth::Traversable)
                throw InputError(where + ": on non-traversable ground (the world's ground truth)");
            if ((goal - start_point.xy).norm() <= options.goal_tolerance)
                throw InputError(where + ": within goal_tolerance of the start (" + std::to_string(start_point.xy.x()) +
                                 "," + std::to_string(start_point.xy.y()) + ")");
            global = straightPath(summary.start, goal);
        }
        else
        {
            if (options.distance >= world.route().length)
                throw InputError("distance: " + std::to_string(options.distance) + " m is not shorter than the route (" +
                                 std::to_string(world.route().length) + " m)");
            global = routePath(world.route(), start_point.s, options.distance);
        }
        summary.goal = {global.poses.back().x, global.poses.back().y};

        // The model and the live cost layer (as trav run).
        if (options.threads > 0)
            at::set_num_threads(options.threads);
        learning::InferenceOptions inference;
        inference.device = options.device;
        learning::TraversabilityModel model = learning::TraversabilityModel::load(options.model, inference);
        const online::CostLayerOptions layer_options = layerOptionsFor(options.layer, model, options.model, options.similarity_mapping,
                                                                       options.calibration);
        std::string bank_path = options.bank;
        if (bank_path.empty() && options.warm_start && options.prototypes.mode == online::PrototypeMode::Adaptive &&
            fs::exists(fs::path(options.model) / "prototypes.json"))
            bank_path = (fs::path(options.model) / "prototypes.json").string();
        online::PrototypeBank bank = initialPrototypeBank(options.model, bank_path, options.prototypes,
                                                          model.config().feature_dim);
        plugin::CostLayer layer;
        online::TraversabilityCostLayer costs(rig, std::move(model), layer_options, std::move(bank),
                                              [&layer](std::shared_ptr<const TraversabilityMap> map, double stamp) {
                                                  layer.publish(std::move(map), stamp);
                                              });
        const plugin::PlanningOptions planning =
            options.vehicle_planning.applyTo(options.planning, geometry, simulation.vehicle.minTurningRadius());
        throwIfInvalid(planning, "trav drive: planning");

        createDirectories(options.out);

        PathFollower follower(simulation.vehicle, options.cruise_speed, options.braking);
        VehicleMotion state;
        state.rear_axle = start_point.xy;
        state.yaw = start_point.heading;
        Progress along(global);

        const double period = 1.0 / options.frames_per_second;
        const int substeps = std::max(1, static_cast<int>(std::ceil(period / options.integration_step - 1e-9)));
        const double dt = period / substeps;
        const auto max_frames = static_cast<std::size_t>(std::ceil(options.max_time * options.frames_per_second - 1e-9));
        const int sample_every = std::max(1, static_cast<int>(std::lround(kRouteSamplePeriod / dt)));

        const std::vector<std::string> stages = {"render",    "bev",       "inference",      "prototypes",
                                                 "traversability", "obstacles", "obstacles_wait", "publish",
                                                 "cost_layer", "plan",      "follow",         "frame"};
        std::vector<std::vector<double>> stage_ms(stages.size());
        std::ostringstream route_csv;
        route_csv.setf(std::ios::fixed);
        route_csv.precision(4);
        route_csv << "t,x,y,yaw,speed\n";
        std::vector<curves::Pose2D> driven{state.pose()};
        std::vector<std::vector<curves::Pose2D>> plan_snapshots;
        nlohmann::ordered_json notes = nlohmann::ordered_json::array();

        double t = 0.0;
        double since_check = options.collision_spacing;  // check the start pose
        bool in_collision = false;
        int failed_frames = 0;
        std::size_t step_count = 0;
        const auto loop_start = Clock::now();
        const auto reachedGoal = [&] { return (state.rear_axle - summary.goal).norm() <= options.goal_tolerance; };

        while (summary.stop_reason.empty())
        {
            if (reachedGoal())
            {
                summary.stop_reason = "goal";
                break;
            }
            if (summary.frames >= max_frames)
            {
                summary.stop_reason = "max_time";
                break;
            }
            const auto frame_start = Clock::now();
            // 1. The sensors at the true pose.
            const Eigen::Isometry3d T_world_vehicle =
                sim::vehiclePoseOnTerrain(world, geometry, state.rear_axle, state.yaw);
            online::LiveFrame frame;
            frame.stamp = t;
            frame.sweep = sim::simulateSweep(world, T_world_vehicle * simulation.lidar.T_vehicle_lidar, simulation.lidar,
                                             sensorSeed(options.seed, summary.frames, 1))
                              .finitePoints();
            frame.images[simulation.camera.name] =
                sim::renderCamera(world, T_world_vehicle * simulation.camera.T_vehicle_camera, simulation.camera,
                                  sensorSeed(options.seed, summary.frames, 2));
            frame.T_odom_vehicle = T_world_vehicle;
            const auto rendered = Clock::now();

            // 2. The live cost layer.
            const online::CostLayerFrame result = costs.update(frame);
            for (const std::string &note : result.notes)
                if (notes.size() < 50)
                    notes.push_back("t=" + std::to_string(t) + ": " + note);
            const auto mapped = Clock::now();

            // 3. Replan to a sub-goal of the global path on the newest map.
            bool planned = false;
            if (result.published)
            {
                ++summary.plans_tried;
                try
                {
                    PlanningJob job(layer.latest()->map, planning);
                    const double progress_s = along.update(state.rear_axle);
                    std::optional<curves::Pose2D> sub_goal;
                    // The farthest valid sub-goal within the horizon, 1 m steps back to min_horizon.
                    const double farthest = std::min(progress_s + options.horizon, global.length());
                    const double nearest = std::min(progress_s + options.min_horizon, farthest);
                    for (double s = farthest; s >= nearest - 1e-9 && !sub_goal; s -= 1.0)
                    {
                        const curves::Pose2D &candidate = s >= global.length() - 1e-9 ? global.poses.back() : global.at(s);
                        try
                        {
                            job.requireValidEndpoint(candidate, "sub-goal");
                            sub_goal = candidate;
                        }
                        catch (const InputError &)
                        {
                        }
                    }
                    if (sub_goal)
                    {
                        PlanRequest request;
                        request.start = state.pose();
                        request.goal = *sub_goal;
                        request.planner = "hybrid_astar";
                        request.seed.reset();  // Hybrid-A* is deterministic; OMPL would refuse a reseed every frame
                        request.time_limit = options.plan_time;
                        const PlanResult plan = job.solve(request);
                        if (plan.solved && plan.exact && plan.densified.size() >= 2)
                        {
                            planned = true;
                            ++summary.plans_solved;
                            follower.setPath(plan.densified);
                            plan_snapshots.push_back(plan.densified);
                        }
                    }
                }
                catch (const InputError &)  // the vehicle's own pose is blocked on this map: no plan this frame
                {
                }
            }
            failed_frames = planned ? 0 : failed_frames + 1;
            const auto plan_done = Clock::now();

            // An intervention: the safety driver puts the vehicle back on the global path, ahead, at rest.
            if (failed_frames >= options.max_failed_frames)
            {
                summary.intervention_events.push_back({t, state.pose()});
                failed_frames = 0;
                follower.clearPath();
                if (summary.intervention_events.size() > static_cast<std::size_t>(options.max_interventions))
                {
                    summary.stop_reason = "interventions";
                    break;
                }
                const curves::Pose2D &back_on =
                    global.at(std::min(along.update(state.rear_axle) + options.intervention_skip, global.length()));
                state = VehicleMotion{};
                state.rear_axle = {back_on.x, back_on.y};
                state.yaw = back_on.yaw;
                driven.push_back({std::numeric_limits<double>::quiet_NaN(), 0.0, 0.0});  // a break in the drawn path
                driven.push_back(state.pose());
            }

            // 4. + 5. Follow the plan for one frame period, checking the footprint against the ground truth.
            for (int i = 0; i < substeps; ++i)
            {
                const double moved = follower.step(state, dt);
                t += dt;
                ++step_count;
                summary.distance_driven_m += moved;
                since_check += moved;
                if (since_check >= options.collision_spacing)
                {
                    since_check = 0.0;
                    const FootprintCheck check =
                        checkFootprint(world, geometry, state.pose(), options.collision_spacing);
                    ++summary.collision_checks;
                    if (check.collision())
                    {
                        ++summary.colliding_checks;
                        if (!in_collision)
                        {
                            ++summary.collisions;
                            summary.collision_events.push_back({t, state.pose()});
                        }
                    }
                    in_collision = check.collision();
                    if (check.unknown > 0)
                        summary.stop_reason = "left_world";
                }
                if (step_count % static_cast<std::size_t>(sample_every) == 0)
                {
                    route_csv << t << ',' << state.rear_axle.x() << ',' << state.rear_axle.y() << ',' << state.yaw << ','
                              << state.speed << '\n';
                    driven.push_back(state.pose());
                }
                if (reachedGoal() || !summary.stop_reason.empty())
                    break;
            }
            const auto frame_end = Clock::now();
            ++summary.frames;

            const online::CostLayerTimings &lt = result.timings;
            const double values[] = {milliseconds(frame_start, rendered),
                                     lt.bev_ms,
                                     lt.inference_ms,
                                     lt.prototypes_ms,
                                     lt.traversability_ms,
                                     lt.obstacles_ms,
                                     lt.obstacles_wait_ms,
                                     lt.publish_ms,
                                     milliseconds(rendered, mapped),
                                     milliseconds(mapped, plan_done),
                                     milliseconds(plan_done, frame_end),
                                     milliseconds(frame_start, frame_end)};
            for (std::size_t s = 0; s < stages.size(); ++s)
                stage_ms[s].push_back(values[s]);
            if (progress)
            {
                ClosedLoopProgress p;
                p.frame = summary.frames;
                p.max_frames = max_frames;
                p.t = t;
                p.distance_m = summary.distance_driven_m;
                p.to_goal_m = (state.rear_axle - summary.goal).norm();
                p.speed = state.speed;
                p.planned = planned;
                p.collisions = summary.collisions;
                p.interventions = summary.intervention_events.size();
                progress(p);
            }
        }
        if (summary.stop_reason == "goal" || reachedGoal())
        {
            summary.stop_reason = "goal";
            summary.reached_goal = true;
        }
        summary.wall_s = std::chrono::duration<double>(Clock::now() - loop_start).count();
        summary.frames_per_wall_second = summary.wall_s > 0.0 ? summary.frames / summary.wall_s : 0.0;
        summary.duration_s = t;
        summary.average_speed_mps = t > 0.0 ? summary.distance_driven_m / t : 0.0;
        summary.final_distance_to_goal_m = (state.rear_axle - summary.goal).norm();
        if (driven.empty() || driven.back().x != state.pose().x || driven.back().y != state.pose().y)
        {
            route_csv << t << ',' << state.rear_axle.x() << ',' << state.rear_axle.y() << ',' << state.yaw << ','
                      << state.speed << '\n';
            driven.push_back(state.pose());
        }
        nlohmann::ordered_json timings;
        for (std::size_t s = 0; s < stages.size(); ++s)
        {
            StageTiming timing{stages[s], percentile(stage_ms[s], 0.5), percentile(stage_ms[s], 0.95)};
            summary.timings.push_back(timing);
            timings[stages[s]] = {{"p50_ms", timing.p50_ms}, {"p95_ms", timing.p95_ms}};
        }

        // route.png: the ground truth around the drive, the global path, plan snapshots, the driven path.
        Eigen::Vector2d low = summary.goal, high = summary.goal;
        for (const auto &poses : {driven, global.poses})
            for (const curves::Pose2D &p : poses)
                if (std::isfinite(p.x))
                {
                    low = low.cwiseMin(Eigen::Vector2d(p.x, p.y));
                    high = high.cwiseMax(Eigen::Vector2d(p.x, p.y));
                }
        MapCanvas canvas(groundTruthMap(world, low, high), 1200);
        canvas.drawPath(global.poses, cv::Scalar(255, 255, 255), 1);
        const std::size_t every = std::max<std::size_t>(1, plan_snapshots.size() / 25);
        for (std::size_t i = 0; i < plan_snapshots.size(); i += every)
            canvas.drawPath(plan_snapshots[i], cv::Scalar(255, 200, 0), 1);
        std::vector<curves::Pose2D> piece;
        for (const curves::Pose2D &p : driven)
        {
            if (!std::isfinite(p.x))
            {
                canvas.drawPath(piece, cv::Scalar(200, 40, 0), 3);
                piece.clear();
            }
            else
                piece.push_back(p);
        }
        canvas.drawPath(piece, cv::Scalar(200, 40, 0), 3);
        canvas.drawPose(summary.start, cv::Scalar(255, 0, 255), "start");
        canvas.drawPose({summary.goal.x(), summary.goal.y(), global.poses.back().yaw}, cv::Scalar(0, 140, 255), "goal");
        for (const DriveEvent &event : summary.intervention_events)
            canvas.drawPose(event.pose, cv::Scalar(0, 255, 255), "intervention");
        canvas.drawLegend({{"driven", cv::Scalar(200, 40, 0)},
                           {"plans (snapshots)", cv::Scalar(255, 200, 0)},
                           {"global path", cv::Scalar(255, 255, 255)},
                           {"collision", cv::Scalar(0, 0, 255)},
                           {"non-traversable (truth)", cv::Scalar(0, 0, 0)}});
        cv::Mat picture = canvas.image().clone();
        for (const DriveEvent &event : summary.collision_events)
            cv::circle(picture, canvas.toPixel(event.pose.x, event.pose.y), 9, cv::Scalar(0, 0, 255), 3, cv::LINE_AA);

        const fs::path out(options.out);
        io::writeTextFileAtomically((out / "route.csv").string(), route_csv.str());
        writePngAtomically((out / "route.png").string(), picture);

        nlohmann::ordered_json json;
        json["format"] = "trav-closed-loop/1";
        json["scenario"] = sim::toString(options.scenario);
        json["time_of_day"] = sim::toString(options.simulation.time_of_day);
        json["seed"] = options.seed;
        json["model"] = options.model;
        json["device"] = options.device;
        json["prototypes"] = online::toString(options.prototypes.mode);
        json["initial_bank"] = bank_path.empty() ? nlohmann::ordered_json() : nlohmann::ordered_json(bank_path);
        json["start"] = {{"x", summary.start.x}, {"y", summary.start.y}, {"yaw", summary.start.yaw}};
        json["goal"] = {{"x", summary.goal.x()}, {"y", summary.goal.y()},
                        {"source", options.goal ? "given" : "route"},
                        {"global_path_m", global.length()}};
        json["reached_goal"] = summary.reached_goal;
        json["stop_reason"] = summary.stop_reason;
        json["final_distance_to_goal_m"] = summary.final_distance_to_goal_m;
        json["distance_driven_m"] = summary.distance_driven_m;
        json["duration_s"] = summary.duration_s;
        json["average_speed_mps"] = summary.average_speed_mps;
        json["average_speed_kmh"] = 3.6 * summary.average_speed_mps;
        nlohmann::ordered_json first = summary.collision_events.empty() ? nlohmann::ordered_json()
                                                                         : eventJson(summary.collision_events.front());
        nlohmann::ordered_json all_collisions = nlohmann::ordered_json::array();
        for (const DriveEvent &event : summary.collision_events)
            all_collisions.push_back(eventJson(event));
        json["collisions"] = {{"count", summary.collisions},
                              {"first", first},
                              {"checks", summary.collision_checks},
                              {"colliding_checks", summary.colliding_checks},
                              {"events", all_collisions}};
        nlohmann::ordered_json interventions = nlohmann::ordered_json::array();
        for (const DriveEvent &event : summary.intervention_events)
            interventions.push_back(eventJson(event));
        json["interventions"] = summary.intervention_events.size();
        json["intervention_events"] = interventions;
        json["frames"] = summary.frames;
        json["frames_per_second"] = options.frames_per_second;
        json["replans"] = {{"tried", summary.plans_tried}, {"solved", summary.plans_solved}};
        json["timings"] = timings;
        json["wall_s"] = summary.wall_s;
        json["frames_per_wall_second"] = summary.frames_per_wall_second;
        json["options"] = {{"plan_time", options.plan_time},
                           {"max_time", options.max_time},
                           {"goal_tolerance", options.goal_tolerance},
                           {"horizon", options.horizon},
                           {"max_failed_frames", options.max_failed_frames},
                           {"max_interventions", options.max_interventions},
                           {"cruise_speed", options.cruise_speed},
                           {"turning_radius", planning.turning_radius},
                           {"space", plugin::toString(planning.space)},
                           {"unknown_policy", plugin::toString(planning.unknown_policy)}};
        json["notes"] = notes;
        io::writeTextFileAtomically((out / "drive.json").string(), json.dump(2) + "\n");
        return summary;
    }
}  // namespace trav::app
