#include "trav/plugin/TraversabilityValidityChecker.h"

#include <ompl/base/SpaceInformation.h>
#include <ompl/base/spaces/SE2StateSpace.h>

#include <algorithm>
#include <cmath>
#include <sstream>
#include <vector>

namespace trav::plugin
{
    namespace ob = ompl::base;

    namespace
    {
        bool withinBounds(const ob::SpaceInformation &si, const curves::Pose2D &pose)
        {
            const auto *se2 = si.getStateSpace()->as<ob::SE2StateSpace>();
            const ob::RealVectorBounds &b = se2->getBounds();
            return pose.x >= b.low[0] && pose.x <= b.high[0] && pose.y >= b.low[1] && pose.y <= b.high[1] &&
                   std::isfinite(pose.yaw);
        }
    }  // namespace

    TraversabilityValidityChecker::TraversabilityValidityChecker(const ob::SpaceInformationPtr &si,
                                                                 std::shared_ptr<const PlanningContext> context)
      : ob::StateValidityChecker(si), context_(std::move(context))
    {
        // Tells OMPL that clearance() is meaningful (e.g. for path simplification).
        specs_.clearanceComputationType = ob::StateValidityCheckerSpecs::EXACT;
    }

    bool TraversabilityValidityChecker::isValid(const ob::State *state) const
    {
        const curves::Pose2D pose = curves::PlanarCurveModel::pose(state);
        return withinBounds(*si_, pose) && context_->map().isPoseValid(pose);
    }

    bool TraversabilityValidityChecker::isValid(const ob::State *state, double &dist) const
    {
        dist = clearance(state);
        return isValid(state);
    }

    double TraversabilityValidityChecker::clearance(const ob::State *state) const
    {
        return context_->map().clearance(curves::PlanarCurveModel::pose(state));
    }

    std::string TraversabilityValidityChecker::explainInvalid(const ob::State *state) const
    {
        const curves::Pose2D pose = curves::PlanarCurveModel::pose(state);
        std::ostringstream why;
        if (!std::isfinite(pose.x) || !std::isfinite(pose.y) || !std::isfinite(pose.yaw))
        {
            why << "the state (" << pose.x << ", " << pose.y << ", " << pose.yaw << ") is not finite";
            return why.str();
        }
        if (!withinBounds(*si_, pose))
        {
            const auto &b = si_->getStateSpace()->as<ob::SE2StateSpace>()->getBounds();
            why << "the position (" << pose.x << ", " << pose.y << ") m lies outside the map bounds [" << b.low[0]
                << ", " << b.high[0] << "] x [" << b.low[1] << ", " << b.high[1] << "] m";
            return why.str();
        }
        std::string reason;
        if (!context_->map().isPoseValid(pose, &reason))
            return reason;
        return {};
    }

    CurveMotionValidator::CurveMotionValidator(const ob::SpaceInformationPtr &si,
                                               std::shared_ptr<const PlanningContext> context)
      : ob::MotionValidator(si), context_(std::move(context)), curve_model_(si->getStateSpace())
    {
    }

    double CurveMotionValidator::checkStep() const
    {
        return context_->map().checkStep();
    }

    double CurveMotionValidator::checkYawStep() const
    {
        // Heading step such that no footprint point moves farther than the check step by rotation.
        const PlanningMap &map = context_->map();
        return map.checkStep() / std::max(map.options().footprint.maxReachFromReference(), 1e-6);
    }

    bool CurveMotionValidator::checkMotion(const ob::State *s1, const ob::State *s2) const
    {
        std::pair<ob::State *, double> unused(nullptr, 0.0);
        return checkMotion(s1, s2, unused);
    }

    bool CurveMotionValidator::checkMotion(const ob::State *s1, const ob::State *s2,
                                           std::pair<ob::State *, double> &last_valid) const
    {
        const PlanningMap &map = context_->map();
        std::vector<curves::Pose2D> poses;
        curve_model_.sample(s1, s2, checkStep(), checkYawStep(), poses);
        // OMPL's contract: s1 is valid already; check everything after it.
        const std::size_t segments = poses.size() - 1;
        for (std::size_t i = 1; i < poses.size(); ++i)
        {
            if (withinBounds(*si_, poses[i]) && map.isPoseValid(poses[i]))
                continue;
            const double fraction = static_cast<double>(i - 1) / static_cast<double>(segments);
            if (last_valid.first != nullptr)
                si_->getStateSpace()->interpolate(s1, s2, fraction, last_valid.first);
            last_valid.second = fraction;
            ++invalid_;
            return false;
        }
        ++valid_;
        return true;
    }
}  // namespace trav::plugin
