// Plans with trav's Hybrid-A* on a map made in memory, through the installed package.
#include <trav/planners/HybridAStar.h>
#include <trav/plugin/TraversabilitySetup.h>

#include <ompl/base/ScopedState.h>
#include <ompl/base/spaces/SE2StateSpace.h>

#include <iostream>

int main()
{
    auto map = std::make_shared<trav::TraversabilityMap>(trav::GridGeometry(0.2, {0.0, 0.0}, 150, 150));
    for (int y = 0; y < 150; ++y)
        for (int x = 0; x < 150; ++x)
            map->setObserved({x, y}, 1.0F);
    trav::plugin::CostLayer layer(map);
    auto planning = trav::plugin::makeTraversabilityPlanning(layer, trav::plugin::PlanningOptions{});
    auto &ss = *planning.setup;
    ompl::base::ScopedState<ompl::base::SE2StateSpace> start(ss.getStateSpace()), goal(ss.getStateSpace());
    start->setXY(5, 5);
    start->setYaw(0);
    goal->setXY(25, 20);
    goal->setYaw(1.0);
    ss.setStartAndGoalStates(start, goal);
    ss.setPlanner(std::make_shared<trav::planners::HybridAStar>(ss.getSpaceInformation()));
    if (ss.solve(2.0) != ompl::base::PlannerStatus::EXACT_SOLUTION)
        return 1;
    std::cout << "consumer: path of " << ss.getSolutionPath().getStateCount() << " states, cost "
              << ss.getSolutionPath().cost(planning.objective).value() << "\n";
    return 0;
}
