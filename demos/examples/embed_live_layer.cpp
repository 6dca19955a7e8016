// Embedding trav's live traversability cost layer in a vehicle planner: a perception thread turns each
// sensor frame into a traversability map (BEV -> network -> prototype queue -> T, the method paper's
// section III) and publishes it; the planner thread replans with Hybrid-A* on the newest map while the next
// one is being made. A recorded drive's frames stand in for the vehicle's sensors and localisation here.
// Usage: trav_embed_live_example DRIVE_FOLDER MODEL_FOLDER GOAL_X GOAL_Y   (goal in the odom frame [m])
#include <trav/drive/Drive.h>
#include <trav/learning/TraversabilityModel.h>
#include <trav/online/AllocatorTuning.h>
#include <trav/online/TraversabilityCostLayer.h>
#include <trav/planners/HybridAStar.h>
#include <trav/plugin/TraversabilitySetup.h>

#include <ompl/base/ScopedState.h>
#include <ompl/base/spaces/SE2StateSpace.h>
#include <ompl/util/Console.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <iostream>
#include <optional>
#include <thread>

int main(int argc, char **argv)
{
    if (argc != 5)
        return std::cerr << "usage: trav_embed_live_example DRIVE_FOLDER MODEL_FOLDER GOAL_X GOAL_Y\n", 2;
    const Eigen::Vector2d goal(std::atof(argv[3]), std::atof(argv[4]));
    ompl::msg::setLogLevel(ompl::msg::LOG_NONE);  // this program reports every replan itself
    trav::online::keepFreedMemoryForReuse();       // the network's buffers, every frame: no page faults
    try
    {
        const trav::drive::Drive drive = trav::drive::Drive::open(argv[1]);
        trav::learning::TraversabilityModel model = trav::learning::TraversabilityModel::load(argv[2]);
        const int feature_dim = model.config().feature_dim;

        // Perception: the cost layer publishes into a plugin::CostLayer, the planners' hand-over point.
        trav::plugin::CostLayer maps;
        trav::online::TraversabilityCostLayer perception(
            drive.spec(), std::move(model), trav::online::CostLayerOptions{}, trav::online::PrototypeBank(feature_dim),
            [&maps](std::shared_ptr<const trav::TraversabilityMap> map, double stamp) { maps.publish(std::move(map), stamp); });
        std::atomic<bool> driving{true};
        std::thread perception_thread([&] {
            for (const trav::drive::Frame &frame : drive.frames())
                perception.update(trav::online::liveFrameFromDrive(drive, frame));
            driving = false;
        });

        // Planning: on each new map, from the vehicle's pose at the map's stamp towards the goal (clamped into
        // the local map, 3 m inside its edge: the map covers only what the vehicle sees).
        std::uint64_t planned_version = 0;
        int solved = 0, tried = 0;
        while (driving || (maps.latest() && maps.latest()->version != planned_version))
        {
            const auto snapshot = maps.latest();
            if (!snapshot || snapshot->version == planned_version)
            {
                std::this_thread::sleep_for(std::chrono::milliseconds(5));
                continue;
            }
            planned_version = snapshot->version;
            const std::optional<Eigen::Isometry3d> pose = drive.poses().poseAt(snapshot->stamp);
            if (!pose)
                continue;
            const trav::GridGeometry &grid = snapshot->map->geometry();
            const Eigen::Vector2d inset(3.0, 3.0);
            const Eigen::Vector2d target = goal.cwiseMax(grid.origin() + inset).cwiseMin(grid.origin() + grid.extent() - inset);
            const Eigen::Vector2d position = pose->translation().head<2>();

            trav::plugin::CostLayer pinned(snapshot->map, snapshot->stamp);  // plan on exactly this snapshot
            trav::plugin::PlanningOptions options;  // a Dubins car, 4.5 m x 2 m, turning radius 5 m
            auto planning = trav::plugin::makeTraversabilityPlanning(pinned, options);
            ompl::geometric::SimpleSetup &ss = *planning.setup;
            ompl::base::ScopedState<ompl::base::SE2StateSpace> start(ss.getStateSpace()), end(ss.getStateSpace());
            start->setXY(position.x(), position.y());
            start->setYaw(std::atan2((*pose)(1, 0), (*pose)(0, 0)));
            end->setXY(target.x(), target.y());
            end->setYaw(std::atan2(target.y() - position.y(), target.x() - position.x()));
            ss.setStartAndGoalStates(start, end);
            ss.setPlanner(std::make_shared<trav::planners::HybridAStar>(ss.getSpaceInformation()));
            ++tried;
            std::cout << "map " << snapshot->version << " (t = " << snapshot->stamp << " s): ";
            if (ss.solve(0.2) == ompl::base::PlannerStatus::EXACT_SOLUTION)
            {
                ++solved;
                std::cout << "path of cost " << ss.getSolutionPath().cost(planning.objective).value() << "\n";
            }
            else
                std::cout << "no path (start or goal blocked or unseen)\n";
        }
        perception_thread.join();
        std::cout << solved << " of " << tried << " replans solved\n";
        return 0;
    }
    catch (const std::exception &e)
    {
        std::cerr << "trav_embed_live_example: " << e.what() << "\n";
        return 2;
    }
}
