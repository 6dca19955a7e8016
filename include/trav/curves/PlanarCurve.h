#pragma once
/// \file
/// \brief The real planar path between two SE(2) states of an OMPL space: a straight segment for
/// SE2StateSpace, the Dubins or Reeds-Shepp curve for those spaces. Knows only OMPL.
///
/// OMPL 1.5.2 checks Dubins / Reeds-Shepp motions with `validSegmentCount()` computed from SE(2)
/// `distance()` and so under-samples long curves; everything in trav that integrates or checks along a
/// motion samples it here instead, by arc length of the reference point [m].

#include <ompl/base/StateSpace.h>

#include <vector>

namespace trav::curves
{
    class RobustDubinsStateSpace;

    /// \brief Which curve connects two states.
    enum class CurveKind
    {
        Straight,   ///< ompl::base::SE2StateSpace: straight line, heading interpolated linearly
        Dubins,     ///< ompl::base::DubinsStateSpace: forward-only shortest curve of bounded curvature
        ReedsShepp  ///< ompl::base::ReedsSheppStateSpace: shortest curve with reverse allowed
    };

    /// \brief A planar pose: position [m] and heading [rad].
    struct Pose2D
    {
        double x = 0.0;
        double y = 0.0;
        double yaw = 0.0;
    };

    /// \brief The curve model of an SE(2)-type OMPL space.
    class PlanarCurveModel
    {
    public:
        /// \brief Recognises the space (SE2, Dubins, Reeds-Shepp, also when wrapped by a derived class)
        /// and reads the turning radius of the curved ones. Prefer RobustDubinsStateSpace to OMPL's
        /// DubinsStateSpace: OMPL's can abort on an assertion (RobustDubinsStateSpace.h).
        /// \throws trav::InputError when the space is not an SE(2) space.
        explicit PlanarCurveModel(ompl::base::StateSpacePtr space);

        CurveKind kind() const
        {
            return kind_;
        }
        /// \brief Minimum turning radius [m] of Dubins / Reeds-Shepp spaces; 0 for straight lines.
        double turningRadius() const
        {
            return turning_radius_;
        }
        const ompl::base::StateSpacePtr &space() const
        {
            return space_;
        }

        /// \brief Length [m] of the path the reference point traces from `from` to `to` (the curve's
        /// length, not the chord). 0 for an in-place rotation in SE2.
        double length(const ompl::base::State *from, const ompl::base::State *to) const;

        /// \brief Appends poses along the curve from `from` to `to` to `out`, both ends included, spaced
        /// evenly by arc length at most `max_step` [m] apart, and with heading steps of at most
        /// `max_yaw_step` [rad] (so that an in-place rotation is sampled too). Solves the curve once.
        /// \return the curve's length [m], as length() gives it.
        double sample(const ompl::base::State *from, const ompl::base::State *to, double max_step,
                    double max_yaw_step, std::vector<Pose2D> &out) const;

        /// \brief The pose of an SE(2) state of this space.
        static Pose2D pose(const ompl::base::State *state);

    private:
        ompl::base::StateSpacePtr space_;
        const RobustDubinsStateSpace *robust_dubins_ = nullptr;  ///< set for trav's robust Dubins space
        CurveKind kind_ = CurveKind::Straight;
        double turning_radius_ = 0.0;
    };

    /// \brief Wraps an angle to [-pi, pi) [rad], OMPL's SO(2) range.
    double wrapAngle(double angle);

    /// \brief Sets a state of an SE(2) space (SE2, Dubins, Reeds-Shepp): x, y [m] as given, the yaw [rad] wrapped
    /// into [-pi, pi), so that any yaw a user or a file gives (3.15, -3.141592654, 7) satisfies the space's bounds.
    /// Finite input expected: callers validate what they read.
    void setPose(ompl::base::State *state, double x, double y, double yaw);
    /// \brief setPose() from a Pose2D.
    void setPose(ompl::base::State *state, const Pose2D &pose);
}  // namespace trav::curves
