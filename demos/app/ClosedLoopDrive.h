#pragma once
/// \file
/// \brief `trav drive`: the closed-loop experiment. The vehicle drives a generated simulator world on its own:
/// per frame the sensors are rendered at its true pose, the live cost layer (section III-D) maps the world,
/// Hybrid-A* replans on the newest map, and a pure-pursuit follower drives the plan for one frame period
/// while the footprint is checked against the world's ground truth.

#include "LiveRun.h"

#include "trav/curves/PlanarCurve.h"
#include "trav/drive/VehicleGeometry.h"
#include "trav/online/PrototypeBank.h"
#include "trav/online/TraversabilityCostLayer.h"
#include "trav/plugin/PlanningOptions.h"
#include "trav/sim/Scenario.h"
#include "trav/sim/Simulation.h"
#include "trav/sim/Vehicle.h"
#include "trav/sim/World.h"

#include <Eigen/Core>

#include <cstddef>
#include <functional>
#include <optional>
#include <string>
#include <vector>

namespace trav::app
{
    /// \brief The planar state of the driven vehicle (reference point: the rear axle centre).
    struct VehicleMotion : sim::BicycleState  // speed >= 0 here: the follower drives forward only
    {
        curves::Pose2D pose() const
        {
            return {rear_axle.x(), rear_axle.y(), yaw};
        }
    };

    /// \brief Pure pursuit on a planned path with bicycle kinematics (forward only: the plans are Dubins).
    ///
    /// Per step: the path point nearest to the rear axle (searched forward from the last one); the lookahead
    /// point `max(min_lookahead, speed * lookahead_time)` farther along the path (past its end: on the line
    /// through the end along its heading); steering `atan(2 wheelbase sin(alpha) / distance)` towards it,
    /// clamped to max_steering and changed at most max_steering_rate dt; speed towards
    /// `min(cruise, sqrt(max_lateral_acceleration / |curvature ahead|), sqrt(2 braking (remaining - 0.5 m)))`
    /// (accelerating at most max_acceleration, braking at most `braking`); then the bicycle model
    /// (x += v dt cos yaw, yaw += v dt tan(steering) / wheelbase). Without a path it brakes to a stop.
    class PathFollower
    {
    public:
        /// \param braking deceleration limit [m/s^2], > 0 \param cruise speed limit [m/s], > 0
        PathFollower(const sim::VehicleOptions &vehicle, double cruise, double braking);

        /// \brief Follows `path` from now on (poses along it, any spacing; at least two for a path).
        void setPath(std::vector<curves::Pose2D> path);
        void clearPath();
        bool hasPath() const
        {
            return path_.size() >= 2;
        }
        /// \brief Arc length from the nearest path point to the end [m] (0 without a path).
        double remaining() const;
        /// \brief Distance from `p` to the nearest path point found by the last step() [m] (+inf without a path).
        double distanceToPath(const Eigen::Vector2d &p) const;

        /// \brief Advances `state` by one step of `dt` [s]; returns the distance driven [m].
        double step(VehicleMotion &state, double dt);

    private:
        void updateNearest(const Eigen::Vector2d &p);
        double curvatureAhead(double distance) const;
        std::size_t indexAt(double s) const;

        sim::VehicleOptions vehicle_;
        double cruise_;
        double braking_;
        std::vector<curves::Pose2D> path_;
        std::vector<double> s_;  ///< arc length of each path pose [m]
        std::size_t nearest_ = 0;
    };

    /// \brief What the footprint covers of the world's ground truth.
    struct FootprintCheck
    {
        std::size_t samples = 0;         ///< grid points checked
        std::size_t non_traversable = 0;  ///< of them on GroundTruth::NonTraversable
        std::size_t unknown = 0;          ///< of them outside the world
        bool collision() const
        {
            return non_traversable > 0;
        }
    };

    /// \brief Samples the body rectangle of `geometry` (x in [-rear_overhang, length - rear_overhang], y in
    /// [-width / 2, width / 2], edges included) at the vehicle pose on a grid of `spacing` [m] (the last row /
    /// column on the edge) and looks each point up in World::groundTruthAt().
    FootprintCheck checkFootprint(const sim::World &world, const drive::VehicleGeometry &geometry,
                                  const curves::Pose2D &pose, double spacing = 0.1);

    /// \brief What `trav drive` does. The rig (vehicle, LiDAR, camera) is `simulation`'s
    /// (sim::simulatedRig); its scenario and seed are replaced by `scenario` and `seed`.
    struct ClosedLoopOptions
    {
        sim::Scenario scenario = sim::Scenario::OffroadSummer;
        unsigned seed = 1;  ///< world, start and sensor noise
        std::string model;  ///< `trav train` output folder
        std::string out;    ///< output folder (created; must be empty or absent)
        /// \brief World-frame goal [m]; none: the route point `distance` metres ahead of the start along
        /// World::route(). With a goal the global path is the straight line from the start to it.
        std::optional<Eigen::Vector2d> goal;
        double distance = 150.0;  ///< [m] along the route, > 0 (without `goal`)
        /// \brief Start at the route point sim::routeStart() gives for `seed` (where `trav simulate --seed` starts);
        /// false: at the route's s = 0.
        bool start_at_seeded_point = true;
        double max_time = 120.0;          ///< simulated time limit [s], > 0
        double frames_per_second = 2.0;   ///< sensor frames (and replans) per simulated second, in (0, 20]
        double plan_time = 0.5;           ///< Hybrid-A* time limit per frame [s], > 0
        double goal_tolerance = 2.0;      ///< reached when the rear axle is this close to the goal [m], > 0
        /// \brief Each replan aims at the farthest point of the global path at most this far ahead of the
        /// vehicle's progress along it [m] whose pose is a valid endpoint on the live map, > min_horizon.
        double horizon = 20.0;
        double min_horizon = 4.0;  ///< nearest sub-goal tried [m], > 0
        /// \brief An intervention after this many frames in a row without a solved plan (>= 1): a safety driver
        /// puts the vehicle back on the global path `intervention_skip` metres ahead of its progress, at rest.
        int max_failed_frames = 6;
        double intervention_skip = 5.0;  ///< [m], >= 0
        int max_interventions = 5;       ///< the run stops after this many, >= 0
        double cruise_speed = 5.0;       ///< follower speed limit [m/s], in (0, vehicle.max_speed]
        double braking = 2.0;            ///< follower deceleration limit [m/s^2], > 0
        /// \brief The planning footprint and turning radius from the vehicle's (its minimum: wheelbase / tan
        /// max_steering).
        VehiclePlanning vehicle_planning;
        double integration_step = 0.001;  ///< follower and kinematics step [s], in (0, 0.05]
        double collision_spacing = 0.1;   ///< footprint grid [m] and the travel between two checks, > 0
        std::string device = "cpu";
        int threads = 1;  ///< LibTorch intra-op CPU threads (0: LibTorch's default), >= 0
        online::PrototypeBankOptions prototypes;  ///< the queue (as LiveRunOptions::prototypes)
        std::string bank;         ///< the bank to start from (see initialPrototypeBank)
        /// \brief Adaptive without `bank`: start from `<model>/prototypes.json` (the training set's prototypes,
        /// written by trav train) when it exists, and adapt from there. False: a fresh queue, which scores every
        /// cell 0 until the wheels touch observed ground (the LiDAR's blind zone: at rest they never do), so the
        /// first replans fail and the first intervention bootstraps the queue.
        bool warm_start = true;
        std::string calibration;  ///< a calibration.json applied to T; empty: none
        std::string similarity_mapping;  ///< similarity -> T, as LiveRunOptions::similarity_mapping
        sim::SimulationOptions simulation;
        online::CostLayerOptions layer;
        /// \brief Forward-only (Dubins) Hybrid-A*, unobserved cells allowed at a cost, cost weight 12 (low-T ground
        /// is avoided at the price of longer paths). The footprint and the
        /// turning radius are replaced by the vehicle's (vehicle_planning).
        plugin::PlanningOptions planning = defaultClosedLoopPlanning();

        static plugin::PlanningOptions defaultClosedLoopPlanning();
        std::string validate() const;
    };

    /// \brief Where something happened.
    struct DriveEvent
    {
        double t = 0.0;  ///< simulated time [s]
        curves::Pose2D pose;
    };

    /// \brief One frame's progress, for progress bars.
    struct ClosedLoopProgress
    {
        std::size_t frame = 0;       ///< frames done
        std::size_t max_frames = 0;  ///< frames at max_time
        double t = 0.0;              ///< [s]
        double distance_m = 0.0;     ///< driven so far
        double to_goal_m = 0.0;      ///< rear axle to goal
        double speed = 0.0;          ///< [m/s]
        bool planned = false;        ///< this frame's plan was solved
        std::size_t collisions = 0;
        std::size_t interventions = 0;
    };

    /// \brief What came out (also in drive.json).
    struct ClosedLoopSummary
    {
        curves::Pose2D start;
        Eigen::Vector2d goal = Eigen::Vector2d::Zero();
        bool reached_goal = false;
        std::string stop_reason;  ///< "goal", "max_time", "interventions" or "left_world"
        double distance_driven_m = 0.0;
        double duration_s = 0.0;  ///< simulated
        double average_speed_mps = 0.0;
        double final_distance_to_goal_m = 0.0;
        std::size_t collisions = 0;          ///< entries of the footprint into non-traversable ground truth
        std::size_t collision_checks = 0;    ///< footprint checks done
        std::size_t colliding_checks = 0;    ///< of them in collision
        std::vector<DriveEvent> collision_events;  ///< where each collision began
        std::vector<DriveEvent> intervention_events;
        std::size_t frames = 0;
        std::size_t plans_tried = 0;
        std::size_t plans_solved = 0;
        std::vector<StageTiming> timings;  ///< per stage and "frame"
        double wall_s = 0.0;               ///< wall-clock time of the frame loop [s]
        double frames_per_wall_second = 0.0;
    };

    using ClosedLoopProgressCallback = std::function<void(const ClosedLoopProgress &)>;

    /// \brief Drives and writes `out/route.csv` (t,x,y,yaw,speed at 10 Hz of simulated time), `out/route.png`
    /// (the drive over the world's ground truth) and `out/drive.json` (last).
    /// \throws InputError for bad options, a bad goal (off the world, on non-traversable ground truth, closer
    /// than goal_tolerance to the start) or a bad model, before anything is written.
    ClosedLoopSummary runClosedLoopDrive(const ClosedLoopOptions &options,
                                         const ClosedLoopProgressCallback &progress = {});
}  // namespace trav::app
