#pragma once
/// \file
/// \brief One planning query on a recorded map, end to end: load, configure OMPL, check the endpoints,
/// solve, densify and re-check the path. Shared by `trav plan` and `trav bench`.

#include "trav/curves/PlanarCurve.h"
#include "trav/plugin/TraversabilitySetup.h"

#include <ompl/base/ScopedState.h>
#include <ompl/base/spaces/SE2StateSpace.h>

#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace trav::app
{
    /// \brief An SE(2) state of \p space at \p pose [m, m, rad], its yaw wrapped into OMPL's [-pi, pi).
    ompl::base::ScopedState<ompl::base::SE2StateSpace> toState(const ompl::base::StateSpacePtr &space,
                                                               const curves::Pose2D &pose);

    /// \brief What to plan.
    struct PlanRequest
    {
        std::string map_path;
        curves::Pose2D start;
        curves::Pose2D goal;
        std::string planner = "hybrid_astar";  ///< the space, footprint and costs are the job's (PlanningJob::options())
        double time_limit = 1.0;       ///< [s]
        double goal_tolerance = 0.05;  ///< goal region threshold, in the space's distance [m (+ rad)]
        /// \brief OMPL's random seed, for sampling planners. OMPL seeds once per process (a later setSeed only
        /// logs an error), so repeated solves in one process (trav run) leave it unset.
        std::optional<unsigned int> seed = 1;
    };

    /// \brief What came out.
    struct PlanResult
    {
        std::string planner;
        bool solved = false;
        bool exact = false;
        double cost = 0.0;      ///< the objective's cost of the path [cost units]
        double length_m = 0.0;  ///< length of the path's real curve [m]
        double time_s = 0.0;    ///< wall-clock time of the solve [s]
        std::vector<curves::Pose2D> states;     ///< the planner's states
        std::vector<curves::Pose2D> densified;  ///< along the real curve, at most half a cell apart
        bool collision_free = false;            ///< every densified footprint checked against the map
    };

    /// \brief A map loaded once and configured for planning; solve() answers queries on it.
    class PlanningJob
    {
    public:
        /// \throws InputError for a bad map file or bad options.
        PlanningJob(const std::string &map_path, const plugin::PlanningOptions &options);
        /// \brief On a map already loaded.
        PlanningJob(std::shared_ptr<const TraversabilityMap> map, const plugin::PlanningOptions &options);

        /// \brief Throws InputError when `pose` ("start" / "goal" in `what`) is not finite, off the map
        /// or in collision, saying which cell and why.
        void requireValidEndpoint(const curves::Pose2D &pose, const std::string &what) const;

        /// \brief Plans from `request.start` to `request.goal` with `request.planner` for
        /// `request.time_limit` seconds. \throws InputError for invalid endpoints or an unknown planner.
        PlanResult solve(const PlanRequest &request);

        /// \brief Densifies a path of states along the space's real curves, at most `max_step` [m] apart.
        std::vector<curves::Pose2D> densify(const std::vector<curves::Pose2D> &states, double max_step) const;

        /// \brief True when every pose is within bounds and its footprint touches no obstacle.
        bool collisionFree(const std::vector<curves::Pose2D> &poses) const;

        const plugin::TraversabilityPlanning &planning() const
        {
            return planning_;
        }
        /// \brief The options every query of this job plans with.
        const plugin::PlanningOptions &options() const
        {
            return planning_.context->options();
        }
        const TraversabilityMap &map() const
        {
            return *map_;
        }
        /// \brief The trav::planners hints derived from the map and options (cell size, turning radius).
        double cellSize() const
        {
            return map_->geometry().resolution();
        }

    private:
        std::shared_ptr<const TraversabilityMap> map_;
        plugin::CostLayer layer_;
        plugin::TraversabilityPlanning planning_;
    };
}  // namespace trav::app
