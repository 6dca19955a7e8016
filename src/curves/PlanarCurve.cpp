#include "trav/curves/PlanarCurve.h"

#include "trav/core/Error.h"
#include "trav/curves/OmplCompat.h"
#include "trav/curves/RobustDubinsStateSpace.h"

#include <ompl/base/spaces/DubinsStateSpace.h>
#include <ompl/base/spaces/ReedsSheppStateSpace.h>
#include <ompl/base/spaces/SE2StateSpace.h>

#include <algorithm>
#include <cmath>

namespace trav::curves
{
    namespace ob = ompl::base;

    double wrapAngle(double angle)
    {
        angle = std::remainder(angle, 2.0 * M_PI);
        return angle >= M_PI ? angle - 2.0 * M_PI : angle;  // OMPL's SO(2) range is [-pi, pi)
    }

    void setPose(ob::State *state, double x, double y, double yaw)
    {
        auto *se2 = state->as<ob::SE2StateSpace::StateType>();
        se2->setXY(x, y);
        se2->setYaw(wrapAngle(yaw));
    }

    void setPose(ob::State *state, const Pose2D &pose)
    {
        setPose(state, pose.x, pose.y, pose.yaw);
    }

    namespace
    {
        // OMPL 1.5.2 has no getter for the turning radius; distance() is rho times the normalised
        // curve length, so one non-trivial pair of states gives rho exactly.
        template <typename Space, typename PathFn>
        double recoverTurningRadius(const Space &space, PathFn normalisedLength)
        {
            ob::State *a = space.allocState();
            ob::State *b = space.allocState();
            a->template as<ob::SE2StateSpace::StateType>()->setXY(0.0, 0.0);
            a->template as<ob::SE2StateSpace::StateType>()->setYaw(0.0);
            b->template as<ob::SE2StateSpace::StateType>()->setXY(0.0, 1.0);
            b->template as<ob::SE2StateSpace::StateType>()->setYaw(M_PI);
            const double rho = space.distance(a, b) / normalisedLength(a, b);
            space.freeState(a);
            space.freeState(b);
            return rho;
        }
    }  // namespace

    PlanarCurveModel::PlanarCurveModel(ob::StateSpacePtr space) : space_(std::move(space))
    {
        if (!space_)
            throw InputError("PlanarCurveModel: no state space given");
        if (const auto *robust = dynamic_cast<const RobustDubinsStateSpace *>(space_.get()))
        {
            kind_ = CurveKind::Dubins;
            robust_dubins_ = robust;
            turning_radius_ = robust->turningRadius();
        }
        else if (const auto *dubins = dynamic_cast<const ob::DubinsStateSpace *>(space_.get()))
        {
            kind_ = CurveKind::Dubins;
            turning_radius_ = recoverTurningRadius(*dubins, [dubins](const ob::State *a, const ob::State *b) {
                return ompl_compat::dubinsPath(*dubins, a, b).length();
            });
        }
        else if (const auto *rs = dynamic_cast<const ob::ReedsSheppStateSpace *>(space_.get()))
        {
            kind_ = CurveKind::ReedsShepp;
            turning_radius_ = recoverTurningRadius(*rs, [rs](const ob::State *a, const ob::State *b) {
                return ompl_compat::reedsSheppPath(*rs, a, b).length();
            });
        }
        else if (dynamic_cast<const ob::SE2StateSpace *>(space_.get()) != nullptr)
            kind_ = CurveKind::Straight;
        else
            throw InputError("PlanarCurveModel: state space '" + space_->getName() +
                             "' is not an SE(2) space (SE2, Dubins or Reeds-Shepp)");
    }

    Pose2D PlanarCurveModel::pose(const ob::State *state)
    {
        const auto *se2 = state->as<ob::SE2StateSpace::StateType>();
        return {se2->getX(), se2->getY(), se2->getYaw()};
    }

    double PlanarCurveModel::length(const ob::State *from, const ob::State *to) const
    {
        switch (kind_)
        {
            case CurveKind::Dubins:
                if (robust_dubins_ != nullptr)
                    return robust_dubins_->distance(from, to);
                return turning_radius_ *
                       ompl_compat::dubinsPath(*static_cast<const ob::DubinsStateSpace *>(space_.get()), from, to).length();
            case CurveKind::ReedsShepp:
                return turning_radius_ *
                       ompl_compat::reedsSheppPath(*static_cast<const ob::ReedsSheppStateSpace *>(space_.get()), from, to)
                                           .length();
            case CurveKind::Straight:
            default:
            {
                const Pose2D a = pose(from);
                const Pose2D b = pose(to);
                return std::hypot(b.x - a.x, b.y - a.y);
            }
        }
    }

    double PlanarCurveModel::sample(const ob::State *from, const ob::State *to, double max_step,
                                    double max_yaw_step, std::vector<Pose2D> &out) const
    {
        // Solve the curve once: its length sets the sample count, and the same path is then interpolated.
        ompl_compat::DubinsPath dubins_path;
        ompl_compat::ReedsSheppPath rs_path;
        bool first_time = true;
        double curve_length = 0.0;
        if (kind_ == CurveKind::ReedsShepp)
        {
            rs_path = ompl_compat::reedsSheppPath(*static_cast<const ob::ReedsSheppStateSpace *>(space_.get()), from, to);
            curve_length = turning_radius_ * rs_path.length();
            first_time = false;
        }
        else if (kind_ == CurveKind::Dubins && robust_dubins_ != nullptr)
        {
            dubins_path = robust_dubins_->shortestPath(from, to);
            curve_length = turning_radius_ * dubins_path.length();
            first_time = false;
        }
        else
            curve_length = length(from, to);

        const double yaw_change = std::abs(wrapAngle(pose(to).yaw - pose(from).yaw));
        // Curves turn at most 1/rho per metre, so the arc-length bound also bounds their heading steps;
        // an SE2 rotation in place needs the explicit heading bound.
        const double steps_by_length = max_step > 0.0 ? curve_length / max_step : 0.0;
        const double steps_by_yaw =
            (kind_ == CurveKind::Straight && max_yaw_step > 0.0) ? yaw_change / max_yaw_step : 0.0;
        const int segments = std::max(1, static_cast<int>(std::ceil(std::max(steps_by_length, steps_by_yaw) - 1e-9)));

        out.reserve(out.size() + static_cast<std::size_t>(segments) + 1);
        out.push_back(pose(from));
        ob::State *work = space_->allocState();
        for (int i = 1; i < segments; ++i)
        {
            const double t = static_cast<double>(i) / segments;
            if (kind_ == CurveKind::Dubins)
                static_cast<const ob::DubinsStateSpace *>(space_.get())->interpolate(from, to, t, first_time, dubins_path, work);
            else if (kind_ == CurveKind::ReedsShepp)
                static_cast<const ob::ReedsSheppStateSpace *>(space_.get())->interpolate(from, to, t, first_time, rs_path, work);
            else
                space_->interpolate(from, to, t, work);
            out.push_back(pose(work));
        }
        space_->freeState(work);
        out.push_back(pose(to));
        return curve_length;
    }
}  // namespace trav::curves
