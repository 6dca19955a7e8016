#pragma once
/// \file
/// \brief State validity and motion validity of the vehicle's footprint on a traversability map.

#include "trav/curves/PlanarCostField.h"
#include "trav/curves/PlanarCurve.h"
#include "trav/plugin/PlanningContext.h"

#include <ompl/base/MotionValidator.h>
#include <ompl/base/StateValidityChecker.h>

#include <memory>
#include <string>

namespace trav::plugin
{
    /// \brief A state is valid when it lies within the space's bounds and the vehicle's rectangular
    /// footprint at it touches no obstacle cell of the pinned map (PlanningMap.h: lethal mask, cells
    /// below the lethal probability, unknown cells under UnknownPolicy::Forbid).
    ///
    /// Fast path: the obstacle distance transform accepts states far from obstacles in O(1); near them
    /// the footprint's cells are walked exactly. clearance() is the distance [m] from the cells the
    /// footprint touches to the nearest obstacle cell (0 when touching).
    class TraversabilityValidityChecker : public ompl::base::StateValidityChecker
    {
    public:
        TraversabilityValidityChecker(const ompl::base::SpaceInformationPtr &si,
                                      std::shared_ptr<const PlanningContext> context);

        bool isValid(const ompl::base::State *state) const override;
        bool isValid(const ompl::base::State *state, double &dist) const override;
        double clearance(const ompl::base::State *state) const override;

        /// \brief Empty when valid, else why not (bounds, or the first obstacle cell the footprint
        /// touches, with its index, position and reason): for error messages about starts and goals.
        std::string explainInvalid(const ompl::base::State *state) const;

    private:
        std::shared_ptr<const PlanningContext> context_;
    };

    /// \brief Checks a motion along its real curve (straight, Dubins or Reeds-Shepp) at arc-length steps
    /// of the map's check step (half a cell by default), with heading steps small enough that no
    /// footprint corner moves farther than that step; OMPL 1.5.2's validSegmentCount() is not used.
    /// As a curves::PlanarMotionSampling it tells planners these steps: checkMotion(a, b) accepts exactly
    /// when the TraversabilityValidityChecker it is installed with (install()) accepts every sampled pose.
    class CurveMotionValidator : public ompl::base::MotionValidator, public curves::PlanarMotionSampling
    {
    public:
        CurveMotionValidator(const ompl::base::SpaceInformationPtr &si, std::shared_ptr<const PlanningContext> context);

        bool checkMotion(const ompl::base::State *s1, const ompl::base::State *s2) const override;
        bool checkMotion(const ompl::base::State *s1, const ompl::base::State *s2,
                         std::pair<ompl::base::State *, double> &last_valid) const override;

        /// \brief The map's check step [m].
        double checkStep() const override;
        /// \brief checkStep() / the footprint's largest reach from the reference point [rad].
        double checkYawStep() const override;

    private:
        std::shared_ptr<const PlanningContext> context_;
        curves::PlanarCurveModel curve_model_;
    };
}  // namespace trav::plugin
