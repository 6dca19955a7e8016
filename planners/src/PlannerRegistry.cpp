#include "trav/planners/PlannerRegistry.h"

#include "trav/planners/HybridAStar.h"

#include <ompl/base/spaces/DubinsStateSpace.h>
#include <ompl/base/spaces/ReedsSheppStateSpace.h>
#include <ompl/geometric/planners/fmt/FMT.h>
#include <ompl/geometric/planners/informedtrees/BITstar.h>
#include <ompl/geometric/planners/prm/PRMstar.h>
#include <ompl/geometric/planners/rrt/InformedRRTstar.h>
#include <ompl/geometric/planners/rrt/LBTRRT.h>
#include <ompl/geometric/planners/rrt/RRTstar.h>

#include <memory>
#include <stdexcept>
#include <utility>

namespace trav::planners
{
    namespace ob = ompl::base;
    namespace og = ompl::geometric;

    namespace
    {
        constexpr double kDefaultRange = 3.0;  // [m]: a few cells of cost structure per tree edge
        constexpr double kGoalBias = 0.05;

        double rangeOf(const PlannerHints &hints)
        {
            return hints.range > 0.0 ? hints.range : kDefaultRange;
        }

        template <typename RRTStarType>
        ob::PlannerPtr makeRRTStarLike(const ob::SpaceInformationPtr &si, const PlannerHints &hints)
        {
            auto planner = std::make_shared<RRTStarType>(si);
            planner->setRange(rangeOf(hints));
            planner->setGoalBias(kGoalBias);
            planner->setDelayCC(true);
            planner->setKNearest(true);
            return planner;
        }
    }  // namespace

    PlannerRegistry::PlannerRegistry()
    {
        add("hybrid_astar", [](const ob::SpaceInformationPtr &si, const PlannerHints &hints) {
            auto planner = std::make_shared<HybridAStar>(si);
            if (hints.cell_size > 0.0)
                planner->setCellSize(hints.cell_size);
            const ob::StateSpace *space = si->getStateSpace().get();
            const bool curved = dynamic_cast<const ob::DubinsStateSpace *>(space) != nullptr ||
                                dynamic_cast<const ob::ReedsSheppStateSpace *>(space) != nullptr;
            if (hints.turning_radius > 0.0 && !curved)
                planner->setTurningRadius(hints.turning_radius);
            return ob::PlannerPtr(planner);
        });
        add("rrtstar", [](const ob::SpaceInformationPtr &si, const PlannerHints &hints) {
            return makeRRTStarLike<og::RRTstar>(si, hints);
        });
        add("informed_rrtstar", [](const ob::SpaceInformationPtr &si, const PlannerHints &hints) {
            return makeRRTStarLike<og::InformedRRTstar>(si, hints);
        });
        add("bitstar", [](const ob::SpaceInformationPtr &si, const PlannerHints &) {
            auto planner = std::make_shared<og::BITstar>(si);
            planner->setSamplesPerBatch(200);
            planner->setPruning(true);
            planner->setUseKNearest(true);
            return ob::PlannerPtr(planner);
        });
        add("prmstar", [](const ob::SpaceInformationPtr &si, const PlannerHints &) {
            return ob::PlannerPtr(std::make_shared<og::PRMstar>(si));
        });
        add("fmtstar", [](const ob::SpaceInformationPtr &si, const PlannerHints &) {
            auto planner = std::make_shared<og::FMT>(si);
            planner->setNumSamples(2000);
            planner->setHeuristics(true);
            planner->setExtendedFMT(true);
            planner->setCacheCC(true);
            return ob::PlannerPtr(planner);
        });
        add("lbtrrt", [](const ob::SpaceInformationPtr &si, const PlannerHints &hints) {
            auto planner = std::make_shared<og::LBTRRT>(si);
            planner->setRange(rangeOf(hints));
            planner->setGoalBias(kGoalBias);
            planner->setApproximationFactor(0.4);
            return ob::PlannerPtr(planner);
        });
    }

    void PlannerRegistry::add(const std::string &name, PlannerFactory factory)
    {
        if (name.empty())
            throw std::invalid_argument("PlannerRegistry::add: empty planner name");
        if (!factory)
            throw std::invalid_argument("PlannerRegistry::add: no factory for planner '" + name + "'");
        factories_[name] = std::move(factory);
    }

    bool PlannerRegistry::contains(const std::string &name) const
    {
        return factories_.count(name) != 0;
    }

    std::vector<std::string> PlannerRegistry::names() const
    {
        std::vector<std::string> out;
        out.reserve(factories_.size());
        for (const auto &entry : factories_)
            out.push_back(entry.first);
        return out;
    }

    ob::PlannerPtr PlannerRegistry::make(const std::string &name, const ob::SpaceInformationPtr &si,
                                         const PlannerHints &hints) const
    {
        const auto it = factories_.find(name);
        if (it == factories_.end())
        {
            std::string known;
            for (const auto &entry : factories_)
                known += (known.empty() ? "" : ", ") + entry.first;
            throw std::invalid_argument("unknown planner '" + name + "'; known planners: " + known);
        }
        if (!si)
            throw std::invalid_argument("planner '" + name + "': no space information given");
        return it->second(si, hints);
    }

    ob::PlannerPtr makePlanner(const std::string &name, const ob::SpaceInformationPtr &si, const PlannerHints &hints)
    {
        return PlannerRegistry().make(name, si, hints);
    }

    std::vector<std::string> plannerNames()
    {
        return PlannerRegistry().names();
    }
}  // namespace trav::planners
