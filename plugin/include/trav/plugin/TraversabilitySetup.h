#pragma once
/// \file
/// \brief One call that makes an OMPL SimpleSetup plan on a traversability map.

#include "trav/plugin/CostLayer.h"
#include "trav/plugin/PlanningContext.h"
#include "trav/plugin/PlanningOptions.h"
#include "trav/plugin/TraversabilityObjective.h"
#include "trav/plugin/TraversabilityValidityChecker.h"

#include <ompl/geometric/SimpleSetup.h>

#include <memory>

namespace trav::plugin
{
    /// \brief What install() put on a SimpleSetup, to keep and reuse.
    struct TraversabilityPlanning
    {
        ompl::geometric::SimpleSetupPtr setup;                     ///< null when installed on a given one
        std::shared_ptr<PlanningContext> context;                  ///< pin / refresh maps here
        std::shared_ptr<TraversabilityObjective> objective;
        std::shared_ptr<TraversabilityValidityChecker> checker;
        std::shared_ptr<CurveMotionValidator> motion_validator;
    };

    /// \brief The OMPL state space of `options.space` (SE2, Dubins or Reeds-Shepp with
    /// options.turning_radius), its x/y bounds the extent of `grid` [m].
    ompl::base::StateSpacePtr makeStateSpace(const PlanningOptions &options, const GridGeometry &grid);

    /// \brief Installs the objective, validity checker and curve motion validator of `context` on `ss`,
    /// and sets the space's x/y bounds to the pinned map's extent.
    /// \throws trav::InputError when the space is not the SE(2)-type space options.space names (or its
    /// turning radius differs from options.turning_radius), or when no map is pinned.
    TraversabilityPlanning install(ompl::geometric::SimpleSetup &ss, std::shared_ptr<PlanningContext> context);

    /// \brief Everything in one call: the space, a SimpleSetup, and install(), on the latest map of
    /// `layer`. Call `result.context->refresh(layer)` between solves to plan on newer maps of the same
    /// geometry (a map of another extent needs a new setup).
    TraversabilityPlanning makeTraversabilityPlanning(const CostLayer &layer, const PlanningOptions &options);
}  // namespace trav::plugin
