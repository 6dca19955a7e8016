#include "trav/plugin/TraversabilitySetup.h"

#include "trav/core/Error.h"
#include "trav/curves/RobustDubinsStateSpace.h"

#include <ompl/base/spaces/DubinsStateSpace.h>
#include <ompl/base/spaces/ReedsSheppStateSpace.h>
#include <ompl/base/spaces/SE2StateSpace.h>

#include <cmath>
#include <sstream>

namespace trav::plugin
{
    namespace ob = ompl::base;

    namespace
    {
        void setBoundsToGrid(ob::StateSpace &space, const GridGeometry &grid)
        {
            ob::RealVectorBounds bounds(2);
            bounds.setLow(0, grid.origin().x());
            bounds.setLow(1, grid.origin().y());
            bounds.setHigh(0, grid.upperCorner().x());
            bounds.setHigh(1, grid.upperCorner().y());
            space.as<ob::SE2StateSpace>()->setBounds(bounds);
        }

        curves::CurveKind curveKindOf(SpaceType space)
        {
            switch (space)
            {
                case SpaceType::Dubins:
                    return curves::CurveKind::Dubins;
                case SpaceType::ReedsShepp:
                    return curves::CurveKind::ReedsShepp;
                case SpaceType::SE2:
                default:
                    return curves::CurveKind::Straight;
            }
        }
    }  // namespace

    ob::StateSpacePtr makeStateSpace(const PlanningOptions &options, const GridGeometry &grid)
    {
        throwIfInvalid(options, "planning options");
        // A limit before allocation: curves of a radius wider than the map leave it, and sampling their motions
        // (about 2 pi r long) at the map's resolution took gigabytes for r = 1e12 m.
        const double diagonal = grid.extent().norm();
        if (options.space != SpaceType::SE2 && options.turning_radius > diagonal)
        {
            std::ostringstream why;
            why << "turning_radius " << options.turning_radius << " m is larger than the map's diagonal " << diagonal
                << " m (the limit: a vehicle that cannot turn within its map)";
            throw InputError(why.str());
        }
        ob::StateSpacePtr space;
        switch (options.space)
        {
            case SpaceType::Dubins:
                space = std::make_shared<curves::RobustDubinsStateSpace>(options.turning_radius);
                break;
            case SpaceType::ReedsShepp:
                space = std::make_shared<ob::ReedsSheppStateSpace>(options.turning_radius);
                break;
            case SpaceType::SE2:
            default:
                space = std::make_shared<ob::SE2StateSpace>();
                break;
        }
        setBoundsToGrid(*space, grid);
        return space;
    }

    TraversabilityPlanning install(ompl::geometric::SimpleSetup &ss, std::shared_ptr<PlanningContext> context)
    {
        if (!context)
            throw InputError("trav::plugin::install: no planning context given");
        const PlanningOptions &options = context->options();
        const ob::SpaceInformationPtr &si = ss.getSpaceInformation();
        const curves::PlanarCurveModel model(si->getStateSpace());
        if (model.kind() != curveKindOf(options.space))
            throw InputError("trav::plugin::install: the SimpleSetup's state space '" +
                             si->getStateSpace()->getName() + "' is not the " + toString(options.space) +
                             " space the planning options ask for");
        if (model.kind() != curves::CurveKind::Straight &&
            std::abs(model.turningRadius() - options.turning_radius) > 1e-9 * options.turning_radius)
        {
            std::ostringstream why;
            why << "trav::plugin::install: the space's turning radius " << model.turningRadius()
                << " m differs from the planning options' " << options.turning_radius << " m";
            throw InputError(why.str());
        }
        const PlanningMap &map = context->map();
        setBoundsToGrid(*si->getStateSpace(), map.geometry());

        TraversabilityPlanning planning;
        planning.context = context;
        planning.checker = std::make_shared<TraversabilityValidityChecker>(si, context);
        planning.motion_validator = std::make_shared<CurveMotionValidator>(si, context);
        planning.objective = std::make_shared<TraversabilityObjective>(si, context);
        ss.setStateValidityChecker(planning.checker);
        si->setMotionValidator(planning.motion_validator);
        // Only planners that interpolate with validSegmentCount() read this; keep it at the check step.
        si->setStateValidityCheckingResolution(map.checkStep() / si->getStateSpace()->getMaximumExtent());
        ss.setOptimizationObjective(planning.objective);
        return planning;
    }

    TraversabilityPlanning makeTraversabilityPlanning(const CostLayer &layer, const PlanningOptions &options)
    {
        auto context = std::make_shared<PlanningContext>(options, layer);
        auto setup = std::make_shared<ompl::geometric::SimpleSetup>(makeStateSpace(options, context->map().geometry()));
        TraversabilityPlanning planning = install(*setup, context);
        planning.setup = setup;
        return planning;
    }
}  // namespace trav::plugin
