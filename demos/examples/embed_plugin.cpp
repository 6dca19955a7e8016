// Embedding trav in your own OMPL code: plan on a recorded traversability map with Hybrid-A*.
// Usage: trav_embed_example MAP.yaml [x0 y0 yaw0 x1 y1 yaw1]
#include <trav/io/RecordedMapIO.h>
#include <trav/planners/HybridAStar.h>
#include <trav/plugin/TraversabilitySetup.h>

#include <ompl/base/ScopedState.h>
#include <ompl/base/spaces/SE2StateSpace.h>

#include <cstdlib>
#include <iostream>

int main(int argc, char **argv)
{
    if (argc != 2 && argc != 8)
        return std::cerr << "usage: trav_embed_example MAP.yaml [x0 y0 yaw0 x1 y1 yaw1]\n", 2;
    const auto arg = [&](int i, double fallback) { return argc == 8 ? std::atof(argv[i]) : fallback; };
    auto map = std::make_shared<trav::TraversabilityMap>(trav::io::loadMap(argv[1]));
    trav::plugin::CostLayer layer(map);                // publish new maps here, from any thread
    trav::plugin::PlanningOptions options;             // a Dubins car, 4.5 m x 2 m, turning radius 5 m
    auto planning = trav::plugin::makeTraversabilityPlanning(layer, options);
    ompl::geometric::SimpleSetup &ss = *planning.setup;

    ompl::base::ScopedState<ompl::base::SE2StateSpace> start(ss.getStateSpace()), goal(ss.getStateSpace());
    start->setXY(arg(2, 8.0), arg(3, 8.0));
    start->setYaw(arg(4, 0.0));
    goal->setXY(arg(5, 52.0), arg(6, 52.0));
    goal->setYaw(arg(7, 1.57));
    ss.setStartAndGoalStates(start, goal);
    ss.setPlanner(std::make_shared<trav::planners::HybridAStar>(ss.getSpaceInformation()));

    if (ss.solve(1.0) != ompl::base::PlannerStatus::EXACT_SOLUTION)
        return std::cerr << "no path\n", 1;
    ss.getSolutionPath().printAsMatrix(std::cout);     // x y yaw per row
    std::cout << "cost " << ss.getSolutionPath().cost(planning.objective).value() << "\n";
    return 0;
}
