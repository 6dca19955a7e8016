// trav plan: one query on a recorded map; writes path.csv, plan.png and summary.json.
#include "../app/CliSupport.h"
#include "../app/MapRendering.h"
#include "../app/PlanningJob.h"
#include "Commands.h"
#include "PlanningOptionsCli.h"

#include "trav/core/Error.h"

#include "trav/io/AtomicFile.h"
#include "trav/planners/PlannerRegistry.h"

#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <memory>
#include <sstream>

namespace trav::app
{
    namespace
    {
        /// The longest time limit trav plan accepts [s]: a bound, not a default (--time).
        constexpr double kMaxPlanningTime = 3600.0;

        struct PlanCommandOptions
        {
            std::string map;
            std::string start;
            std::string goal;
            std::string planner = "hybrid_astar";
            double time = 1.0;
            double goal_tolerance = PlanRequest{}.goal_tolerance;
            unsigned int seed = 1;
            std::string out;
            PlanningOptionsCli planning;
        };

        std::string pathCsv(const std::vector<curves::Pose2D> &poses)
        {
            std::ostringstream csv;
            csv << "x,y,yaw\n" << std::setprecision(9);
            for (const auto &p : poses)
                csv << p.x << "," << p.y << "," << p.yaw << "\n";
            return csv.str();
        }

        nlohmann::json summaryJson(const PlanCommandOptions &cli, const PlanRequest &request, const PlanResult &result,
                                   const PlanningJob &job)
        {
            const auto pose = [](const curves::Pose2D &p) { return nlohmann::json::array({p.x, p.y, p.yaw}); };
            const plugin::PlanningOptions &options = job.options();
            return {{"planner", result.planner},
                    {"solved", result.solved},
                    {"exact", result.exact},
                    {"cost", result.solved ? nlohmann::json(result.cost) : nlohmann::json()},
                    {"length_m", result.solved ? nlohmann::json(result.length_m) : nlohmann::json()},
                    {"time_s", result.time_s},
                    {"map", cli.map},
                    {"start", pose(request.start)},
                    {"goal", pose(request.goal)},
                    {"space", plugin::toString(options.space)},
                    {"turning_radius_m", options.turning_radius},
                    {"footprint_m",
                     {options.footprint.length, options.footprint.width, options.footprint.rear_overhang}},
                    {"cost_model", plugin::toString(options.cost.model)},
                    {"cost_weight", options.cost.weight},
                    {"unknown", plugin::toString(options.unknown_policy)},
                    {"time_limit_s", request.time_limit},
                    {"states", result.states.size()},
                    {"densified_states", result.densified.size()},
                    {"collision_free", result.collision_free},
                    {"map_resolution_m", job.map().geometry().resolution()}};
        }

        void renderPlan(const PlanningJob &job, const PlanRequest &request, const PlanResult &result, const std::string &path)
        {
            MapCanvas canvas(job.map(), 900);
            const cv::Scalar path_colour(255, 80, 0);
            if (result.solved)
            {
                canvas.drawFootprints(result.densified, job.options().footprint, 3.0, cv::Scalar(255, 255, 255));
                canvas.drawPath(result.densified, path_colour, 2);
            }
            canvas.drawPose(request.start, cv::Scalar(255, 0, 255), "start");
            canvas.drawPose(request.goal, cv::Scalar(255, 255, 0), "goal");
            std::ostringstream title;
            title << result.planner << (result.solved ? (result.exact ? "" : " (approximate)") : " (no path)");
            if (result.solved)
                title << std::fixed << std::setprecision(1) << "  cost " << result.cost << "  " << result.length_m
                      << " m  " << std::setprecision(3) << result.time_s << " s";
            canvas.drawLegend({{title.str(), path_colour},
                               {"traversable", traversabilityColour(1.0)},
                               {"rough", traversabilityColour(0.5)},
                               {"untraversable", traversabilityColour(0.0)},
                               {"lethal", cv::Scalar(0, 0, 0)},
                               {"unknown", cv::Scalar(128, 128, 128)}});
            canvas.save(path);
        }

        int runPlan(const PlanCommandOptions &cli)
        {
            PlanRequest request;
            request.map_path = cli.map;
            request.start = parsePose(cli.start, "--start");
            request.goal = parsePose(cli.goal, "--goal");
            request.planner = cli.planner;
            request.time_limit = cli.time;
            request.goal_tolerance = cli.goal_tolerance;
            request.seed = cli.seed;
            if (!(std::isfinite(cli.time) && cli.time > 0.0 && cli.time <= kMaxPlanningTime))
                throw InputError("--time: must be finite, > 0 and <= " + std::to_string(kMaxPlanningTime) +
                                 " [s], got " + std::to_string(cli.time));
            if (!(std::isfinite(cli.goal_tolerance) && cli.goal_tolerance >= 0.0))
                throw InputError("--goal-tolerance: must be finite and >= 0, got " + std::to_string(cli.goal_tolerance));
            requireKnownPlanner(cli.planner);

            PlanningJob job(cli.map, cli.planning.resolve());
            job.requireValidEndpoint(request.start, "start");
            job.requireValidEndpoint(request.goal, "goal");
            createDirectories(cli.out);

            std::cerr << "trav plan: " << cli.planner << " on " << cli.map << " for up to " << cli.time << " s\n";
            const PlanResult result = job.solve(request);
            if (result.solved)
                io::writeTextFileAtomically(cli.out + "/path.csv", pathCsv(result.densified));
            else
                std::filesystem::remove(cli.out + "/path.csv");  // an earlier plan's path is not this one's
            renderPlan(job, request, result, cli.out + "/plan.png");
            io::writeTextFileAtomically(cli.out + "/summary.json", summaryJson(cli, request, result, job).dump(2) + "\n");

            if (!result.solved)
            {
                std::cerr << "trav plan: no path found in " << result.time_s << " s; wrote " << cli.out << "/plan.png and summary.json\n";
                return kExitNoSolution;
            }
            std::cerr << "trav plan: " << (result.exact ? "solved" : "approximate solution") << ", cost " << result.cost
                      << ", " << result.length_m << " m, " << result.time_s << " s, "
                      << (result.collision_free ? "collision-free" : "IN COLLISION") << "; wrote " << cli.out
                      << "/{path.csv,plan.png,summary.json}\n";
            return result.exact ? kExitSuccess : kExitNoSolution;
        }
    }  // namespace

    void addPlanCommand(CLI::App &app, CommandRunner &run)
    {
        auto options = std::make_shared<PlanCommandOptions>();
        CLI::App *command = app.add_subcommand("plan", "plan a path on a recorded map (nav2 map_server YAML, trav "
                                                       "recorded map or MovingAI .map)");
        command->add_option("--map", options->map, "map file (.yaml or .map)")->required();
        command->add_option("--start", options->start, "start pose x,y,yaw [m, m, rad]")->required();
        command->add_option("--goal", options->goal, "goal pose x,y,yaw [m, m, rad]")->required();
        command->add_option("--planner", options->planner, "planner: " + joinedPlannerNames())
            ->capture_default_str();
        command->add_option("--time", options->time, "time limit [s]")->capture_default_str();
        command->add_option("--goal-tolerance", options->goal_tolerance,
                            "goal region radius in the space's distance (sampling planners)")
            ->capture_default_str();
        command->add_option("--seed", options->seed, "random seed of sampling planners")->capture_default_str();
        command->add_option("--out", options->out, "output folder for path.csv, plan.png, summary.json")->required();
        options->planning.addTo(*command);
        command->callback([options, &run] { run = [options] { return runPlan(*options); }; });
    }
}  // namespace trav::app
