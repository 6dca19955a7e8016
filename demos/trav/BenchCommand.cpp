// trav bench: ompl::tools::Benchmark over maps x queries x planners, with path costs and collision re-checks.
#include "../app/BenchmarkRunner.h"
#include "../app/CliSupport.h"
#include "Commands.h"
#include "PlanningOptionsCli.h"

#include "trav/core/Error.h"

#include <iostream>
#include <memory>
#include <sstream>

namespace trav::app
{
    namespace
    {
        struct BenchOptions
        {
            std::vector<std::string> maps;
            std::string planners = "hybrid_astar,rrtstar,bitstar,prmstar";
            std::size_t queries = BenchmarkSpec{}.queries_per_map;
            double distance = BenchmarkSpec{}.query_distance;
            std::vector<std::string> query_list;  // "x,y,yaw;x,y,yaw"
            double time = BenchmarkSpec{}.time_limit;
            unsigned int runs = BenchmarkSpec{}.runs;
            unsigned int seed = BenchmarkSpec{}.seed;
            std::string out;
            std::vector<std::string> planner_params;  // "NAME=VALUE" / "PLANNER.NAME=VALUE"
            PlanningOptionsCli planning;
        };

        std::vector<std::string> splitList(const std::string &text, char separator)
        {
            std::vector<std::string> items;
            std::stringstream stream(text);
            std::string item;
            while (std::getline(stream, item, separator))
                if (!item.empty())
                    items.push_back(item);
            return items;
        }

        int runBench(const BenchOptions &cli)
        {
            BenchmarkSpec spec;
            spec.maps = cli.maps;
            spec.planners = splitList(cli.planners, ',');
            spec.options = cli.planning.resolve();
            spec.queries_per_map = cli.queries;
            spec.query_distance = cli.distance;
            for (const std::string &query : cli.query_list)
            {
                const auto poses = splitList(query, ';');
                if (poses.size() != 2)
                    throw InputError("--query '" + query + "': expected START;GOAL, each x,y,yaw");
                spec.queries.push_back({parsePose(poses[0], "--query start"), parsePose(poses[1], "--query goal")});
            }
            spec.time_limit = cli.time;
            spec.runs = cli.runs;
            spec.seed = cli.seed;
            spec.out = cli.out;
            for (const std::string &text : cli.planner_params)
                spec.planner_params.push_back(parsePlannerParam(text));
            const auto runs = runBenchmark(spec);
            std::cerr << "trav bench: " << runs.size() << " runs; wrote " << cli.out << "/{summary.md,runs.csv,*.log}\n";
            return kExitSuccess;
        }
    }  // namespace

    void addBenchCommand(CLI::App &app, CommandRunner &run)
    {
        auto options = std::make_shared<BenchOptions>();
        CLI::App *command = app.add_subcommand("bench", "benchmark planners on maps x queries with ompl::tools::Benchmark "
                                                        "(logs path cost and a collision re-check)");
        command->add_option("--map", options->maps, "map file(s) (.yaml or .map); repeat for several")->required();
        command->add_option("--planners", options->planners, "comma-separated planners: " + joinedPlannerNames())
            ->capture_default_str();
        command->add_option("--queries", options->queries, "random queries per map")->capture_default_str();
        command->add_option("--distance", options->distance, "start-goal distance of random queries [m]")->capture_default_str();
        command->add_option("--query", options->query_list,
                            "explicit query 'x,y,yaw;x,y,yaw' (repeatable; replaces the random ones)");
        command->add_option("--time", options->time, "time limit per run [s]")->capture_default_str();
        command->add_option("--runs", options->runs, "runs per planner and query")->capture_default_str();
        command->add_option("--seed", options->seed, "seed of the queries and of sampling planners")->capture_default_str();
        command->add_option("--out", options->out, "output folder")->required();
        command->add_option("--planner-param", options->planner_params,
                            "NAME=VALUE (or PLANNER.NAME=VALUE): set a planner parameter through its OMPL ParamSet, "
                            "e.g. heuristic_weight=2.5 (repeatable; an unknown name lists the planner's parameters)");
        options->planning.addTo(*command);
        command->callback([options, &run] { run = [options] { return runBench(*options); }; });
    }
}  // namespace trav::app
