#include "PlanningJob.h"

#include "trav/core/Error.h"
#include "trav/io/RecordedMapIO.h"
#include "trav/planners/PlannerRegistry.h"

#include <ompl/base/ScopedState.h>
#include <ompl/base/spaces/SE2StateSpace.h>
#include <ompl/util/RandomNumbers.h>

#include <chrono>
#include <cmath>
#include <sstream>

namespace trav::app
{
    namespace ob = ompl::base;

    ob::ScopedState<ob::SE2StateSpace> toState(const ob::StateSpacePtr &space, const curves::Pose2D &pose)
    {
        ob::ScopedState<ob::SE2StateSpace> state(space);
        curves::setPose(state.get(), pose);  // the yaw wrapped into OMPL's [-pi, pi)
        return state;
    }

    namespace
    {
        std::string describe(const curves::Pose2D &pose)
        {
            std::ostringstream text;
            text << "(" << pose.x << ", " << pose.y << ", " << pose.yaw << ")";
            return text.str();
        }
    }  // namespace

    PlanningJob::PlanningJob(const std::string &map_path, const plugin::PlanningOptions &options)
      : PlanningJob(std::make_shared<const TraversabilityMap>(io::loadMap(map_path)), options)
    {
    }

    PlanningJob::PlanningJob(std::shared_ptr<const TraversabilityMap> map, const plugin::PlanningOptions &options)
      : map_(std::move(map)), layer_(map_)
    {
        planning_ = plugin::makeTraversabilityPlanning(layer_, options);
        planning_.setup->getSpaceInformation()->setup();
    }

    void PlanningJob::requireValidEndpoint(const curves::Pose2D &pose, const std::string &what) const
    {
        const auto state = toState(planning_.setup->getStateSpace(), pose);
        const std::string why = planning_.checker->explainInvalid(state.get());
        if (!why.empty())
            throw InputError(what + " " + describe(pose) + " is not a valid state: " + why);
    }

    PlanResult PlanningJob::solve(const PlanRequest &request)
    {
        requireValidEndpoint(request.start, "start");
        requireValidEndpoint(request.goal, "goal");
        ompl::geometric::SimpleSetup &ss = *planning_.setup;
        if (request.seed)
            ompl::RNG::setSeed(*request.seed);

        planners::PlannerHints hints;
        hints.cell_size = cellSize();
        hints.turning_radius = planning_.context->options().turning_radius;
        ss.setPlanner(planners::makePlanner(request.planner, ss.getSpaceInformation(), hints));
        ss.setStartAndGoalStates(toState(ss.getStateSpace(), request.start), toState(ss.getStateSpace(), request.goal),
                                 request.goal_tolerance);
        ss.setup();

        const auto begin = std::chrono::steady_clock::now();
        const ob::PlannerStatus status = ss.solve(request.time_limit);
        PlanResult result;
        result.time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - begin).count();
        result.planner = request.planner;
        result.solved = status == ob::PlannerStatus::EXACT_SOLUTION || status == ob::PlannerStatus::APPROXIMATE_SOLUTION;
        result.exact = status == ob::PlannerStatus::EXACT_SOLUTION;
        if (!result.solved || !ss.haveSolutionPath())
        {
            result.solved = false;
            return result;
        }
        const ompl::geometric::PathGeometric &path = ss.getSolutionPath();
        for (std::size_t i = 0; i < path.getStateCount(); ++i)
            result.states.push_back(curves::PlanarCurveModel::pose(path.getState(i)));
        result.cost = path.cost(planning_.objective).value();
        const curves::PlanarCurveModel &curve = planning_.objective->curveModel();
        for (std::size_t i = 0; i + 1 < path.getStateCount(); ++i)
            result.length_m += curve.length(path.getState(i), path.getState(i + 1));
        result.densified = densify(result.states, cellSize() / 2.0);
        result.collision_free = collisionFree(result.densified);
        return result;
    }

    std::vector<curves::Pose2D> PlanningJob::densify(const std::vector<curves::Pose2D> &states, double max_step) const
    {
        std::vector<curves::Pose2D> dense;
        if (states.empty())
            return dense;
        const ob::StateSpacePtr &space = planning_.setup->getStateSpace();
        const curves::PlanarCurveModel &curve = planning_.objective->curveModel();
        dense.push_back(states.front());
        std::vector<curves::Pose2D> piece;
        // The heading step keeps the footprint's far corner within max_step for rotations in place.
        const double yaw_step = max_step / planning_.context->options().footprint.maxReachFromReference();
        for (std::size_t i = 0; i + 1 < states.size(); ++i)
        {
            piece.clear();
            curve.sample(toState(space, states[i]).get(), toState(space, states[i + 1]).get(), max_step, yaw_step, piece);
            dense.insert(dense.end(), piece.begin() + 1, piece.end());
        }
        return dense;
    }

    bool PlanningJob::collisionFree(const std::vector<curves::Pose2D> &poses) const
    {
        const auto &space = planning_.setup->getStateSpace();
        for (const curves::Pose2D &pose : poses)
            if (!planning_.checker->isValid(toState(space, pose).get()))
                return false;
        return true;
    }
}  // namespace trav::app
