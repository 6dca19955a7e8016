#pragma once
/// \file
/// \brief Planners by name: trav's HybridAStar and OMPL 1.5.2's asymptotically optimal planners,
/// configured for cost-aware planning on SE(2) spaces.

#include <ompl/base/Planner.h>
#include <ompl/base/SpaceInformation.h>

#include <functional>
#include <map>
#include <string>
#include <vector>

namespace trav::planners
{
    /// \brief What the caller knows about the problem, to configure planners; 0 = the planner's default.
    struct PlannerHints
    {
        double cell_size = 0.0;       ///< map cell [m]: HybridAStar's cell_size
        double turning_radius = 0.0;  ///< [m]: HybridAStar's turning_radius on SE2 (Dubins / RS carry theirs)
        double range = 0.0;           ///< longest tree edge [m] (in the space's distance()) for RRT*-type planners
    };

    /// \brief Makes a planner for a space information and hints.
    using PlannerFactory =
        std::function<ompl::base::PlannerPtr(const ompl::base::SpaceInformationPtr &, const PlannerHints &)>;

    /// \brief A name -> factory table. The default-constructed registry holds the built-in planners:
    ///
    /// | name | planner | configuration |
    /// |---|---|---|
    /// | hybrid_astar | trav::planners::HybridAStar | cell_size, turning_radius (SE2 only) from the hints |
    /// | rrtstar | ompl::geometric::RRTstar | range = hints.range or 3 m, goal bias 0.05, delayed collision checks, k-nearest |
    /// | informed_rrtstar | ompl::geometric::InformedRRTstar | as rrtstar |
    /// | bitstar | ompl::geometric::BITstar | k-nearest (the r-disc variant found no path on SE(2) maps in 10 s), 200 samples per batch, pruning |
    /// | prmstar | ompl::geometric::PRMstar | OMPL defaults |
    /// | fmtstar | ompl::geometric::FMT | 2000 samples, cost-to-go heuristics, extended FMT*, cached collision checks |
    /// | lbtrrt | ompl::geometric::LBTRRT | range as rrtstar, goal bias 0.05, approximation factor 0.4 |
    ///
    /// Instances are independent; nothing is global.
    class PlannerRegistry
    {
    public:
        /// \brief A registry with the built-in planners.
        PlannerRegistry();

        /// \brief Adds (or replaces) a factory. \throws std::invalid_argument for an empty name or factory.
        void add(const std::string &name, PlannerFactory factory);
        bool contains(const std::string &name) const;
        /// \brief The names, sorted.
        std::vector<std::string> names() const;
        /// \brief A new planner `name` for `si`.
        /// \throws std::invalid_argument for an unknown name (the message lists the known ones).
        ompl::base::PlannerPtr make(const std::string &name, const ompl::base::SpaceInformationPtr &si,
                                    const PlannerHints &hints = {}) const;

    private:
        std::map<std::string, PlannerFactory> factories_;
    };

    /// \brief PlannerRegistry().make(name, si, hints).
    /// \throws std::invalid_argument for an unknown name (the message lists the known ones).
    ompl::base::PlannerPtr makePlanner(const std::string &name, const ompl::base::SpaceInformationPtr &si,
                                       const PlannerHints &hints = {});

    /// \brief The built-in names: hybrid_astar, rrtstar, informed_rrtstar, bitstar, prmstar, fmtstar, lbtrrt.
    std::vector<std::string> plannerNames();
}  // namespace trav::planners
