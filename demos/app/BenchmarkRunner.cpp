#include "BenchmarkRunner.h"

#include "CliSupport.h"
#include "PlanningJob.h"

#include "trav/core/Error.h"
#include "trav/io/AtomicFile.h"
#include "trav/planners/PlannerRegistry.h"

#include <ompl/base/ScopedState.h>
#include <ompl/base/spaces/SE2StateSpace.h>
#include <ompl/tools/benchmark/Benchmark.h>
#include <ompl/util/RandomNumbers.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iomanip>
#include <limits>
#include <map>
#include <random>
#include <sstream>

namespace trav::app
{
    namespace ob = ompl::base;
    namespace ot = ompl::tools;

    namespace
    {
        constexpr double kInfinity = std::numeric_limits<double>::infinity();

        double toNumber(const std::string &text)
        {
            try
            {
                return std::stod(text);
            }
            catch (const std::exception &)
            {
                return kInfinity;
            }
        }

        std::string mapStem(const std::string &path)
        {
            return std::filesystem::path(path).stem().string();
        }

        double median(std::vector<double> values)
        {
            if (values.empty())
                return std::nan("");
            std::sort(values.begin(), values.end());
            const std::size_t n = values.size();
            return n % 2 == 1 ? values[n / 2] : 0.5 * (values[n / 2 - 1] + values[n / 2]);
        }

        // Runs every planner on one query through ompl::tools::Benchmark.
        std::vector<BenchmarkRun> benchmarkQuery(const BenchmarkSpec &spec, PlanningJob &job, const std::string &map_path,
                                                 std::size_t query_index, const BenchmarkQuery &query)
        {
            ompl::geometric::SimpleSetup &ss = *job.planning().setup;
            ss.clear();
            ss.setStartAndGoalStates(toState(ss.getStateSpace(), query.start), toState(ss.getStateSpace(), query.goal),
                                     spec.goal_tolerance);
            const std::string experiment = mapStem(map_path) + "_q" + std::to_string(query_index);
            ot::Benchmark benchmark(ss, experiment);
            planners::PlannerHints hints;
            hints.cell_size = job.cellSize();
            hints.turning_radius = spec.options.turning_radius;
            for (const std::string &name : spec.planners)
            {
                ob::PlannerPtr planner = planners::makePlanner(name, ss.getSpaceInformation(), hints);
                planner->setName(name);
                applyPlannerParams(*planner, name, spec.planner_params);
                benchmark.addPlanner(planner);
            }
            // Log what OMPL's Benchmark does not: the path's objective cost, its curve length and an
            // independent collision re-check of the densified footprint.
            benchmark.setPostRunEvent([&job](const ob::PlannerPtr &planner, ot::Benchmark::RunProperties &run) {
                const auto &pdef = planner->getProblemDefinition();
                if (!pdef->hasSolution())
                    return;
                const auto path = std::static_pointer_cast<ompl::geometric::PathGeometric>(pdef->getSolutionPath());
                std::vector<curves::Pose2D> states;
                double length = 0.0;
                const auto &curve = job.planning().objective->curveModel();
                for (std::size_t i = 0; i < path->getStateCount(); ++i)
                {
                    states.push_back(curves::PlanarCurveModel::pose(path->getState(i)));
                    if (i > 0)
                        length += curve.length(path->getState(i - 1), path->getState(i));
                }
                const bool collision_free = job.collisionFree(job.densify(states, job.cellSize() / 2.0));
                std::ostringstream cost;
                cost << std::setprecision(12) << path->cost(job.planning().objective).value();
                run["solution cost REAL"] = cost.str();
                run["solution curve length REAL"] = std::to_string(length);
                run["collision free BOOLEAN"] = collision_free ? "1" : "0";
            });
            ot::Benchmark::Request request(spec.time_limit, 4096.0, spec.runs, 0.01, false, false, false);
            benchmark.benchmark(request);
            const std::string log_path = spec.out + "/" + experiment + ".log";
            io::writeFileAtomically(log_path, [&](const std::string &temp) {
                if (!benchmark.saveResultsToFile(temp.c_str()))
                    throw InputError("cannot write the benchmark log '" + log_path + "'");
            });

            std::vector<BenchmarkRun> runs;
            const ot::Benchmark::CompleteExperiment &data = benchmark.getRecordedExperimentData();
            for (const auto &planner : data.planners)
                for (std::size_t r = 0; r < planner.runs.size(); ++r)
                {
                    const auto &props = planner.runs[r];
                    const auto get = [&props](const std::string &key) {
                        const auto it = props.find(key);
                        return it == props.end() ? std::string() : it->second;
                    };
                    BenchmarkRun run;
                    run.map = map_path;
                    run.query = query_index;
                    // Benchmark prefixes planner names with "geometric_".
                    const std::string prefix = "geometric_";
                    run.planner = planner.name.rfind(prefix, 0) == 0 ? planner.name.substr(prefix.size()) : planner.name;
                    run.run = static_cast<unsigned int>(r);
                    run.solved = get("solved BOOLEAN") == "1" && !get("solution cost REAL").empty();
                    run.exact = run.solved && get("approximate solution BOOLEAN") != "1";
                    run.time_s = toNumber(get("time REAL"));
                    run.cost = run.solved ? toNumber(get("solution cost REAL")) : kInfinity;
                    run.length_m = run.solved ? toNumber(get("solution curve length REAL")) : 0.0;
                    run.collision_free = get("collision free BOOLEAN") == "1";
                    if (r < planner.runsProgressData.size())
                        for (const auto &sample : planner.runsProgressData[r])
                        {
                            const auto time = sample.find("time REAL");
                            const auto best = sample.find("best cost REAL");
                            if (time != sample.end() && best != sample.end())
                                run.cost_progress.emplace_back(toNumber(time->second), toNumber(best->second));
                        }
                    runs.push_back(run);
                }
            // The reference: the best exact cost any planner reached on this query.
            double best = kInfinity;
            for (const auto &run : runs)
                if (run.exact && run.collision_free)
                    best = std::min(best, run.cost);
            const double target = best * (1.0 + spec.within_fraction);
            for (auto &run : runs)
            {
                if (!run.exact || !std::isfinite(best))
                    continue;
                for (const auto &[time, cost] : run.cost_progress)
                    if (cost <= target)
                    {
                        run.time_to_within_s = time;
                        break;
                    }
                // Planners without (finite) progress data, like Hybrid-A* and FMT*: the final answer
                // counts at the time it was returned.
                if (run.time_to_within_s < 0.0 && run.cost <= target)
                    run.time_to_within_s = run.time_s;
            }
            return runs;
        }

        std::string runsCsv(const std::vector<BenchmarkRun> &runs)
        {
            std::ostringstream csv;
            csv << "map,query,planner,run,solved,exact,time_s,cost,length_m,collision_free,time_to_within_s\n";
            csv << std::setprecision(10);
            for (const auto &r : runs)
                csv << r.map << "," << r.query << "," << r.planner << "," << r.run << "," << r.solved << "," << r.exact << ","
                    << r.time_s << "," << (r.solved ? r.cost : std::nan("")) << "," << r.length_m << "," << r.collision_free
                    << "," << r.time_to_within_s << "\n";
            return csv.str();
        }

        std::string summaryMarkdown(const BenchmarkSpec &spec, const std::vector<BenchmarkRun> &runs,
                                    const std::vector<std::vector<BenchmarkQuery>> &queries)
        {
            // Best cost per (map, query), to express every cost as a ratio to it.
            std::map<std::pair<std::string, std::size_t>, double> best;
            for (const auto &r : runs)
                if (r.exact && r.collision_free)
                {
                    auto [it, inserted] = best.emplace(std::make_pair(r.map, r.query), r.cost);
                    if (!inserted)
                        it->second = std::min(it->second, r.cost);
                }
            std::ostringstream md;
            md << std::fixed;
            md << "# trav bench\n\n";
            md << "Maps: ";
            for (const auto &m : spec.maps)
                md << "`" << m << "` ";
            md << "\n\nSpace " << plugin::toString(spec.options.space) << ", turning radius " << spec.options.turning_radius
               << " m, footprint " << spec.options.footprint.length << " x " << spec.options.footprint.width
               << " m, cost " << plugin::toString(spec.options.cost.model) << " (w = " << spec.options.cost.weight
               << "), " << spec.time_limit << " s per run, " << spec.runs << " run(s) per planner and query.\n\n";
            md << "| planner | runs | exact | collision-free | median time to solution [s] | median cost / best | "
                  "reached best +" << std::setprecision(0) << 100.0 * spec.within_fraction
               << " % | median time to best +" << 100.0 * spec.within_fraction << " % [s] |\n";
            md << "| --- | --- | --- | --- | --- | --- | --- | --- |\n";
            for (const auto &name : spec.planners)
            {
                std::size_t count = 0, exact = 0, clean = 0, within = 0;
                std::vector<double> times, ratios, within_times;
                for (const auto &r : runs)
                {
                    if (r.planner != name)
                        continue;
                    ++count;
                    if (r.exact)
                    {
                        ++exact;
                        times.push_back(r.time_s);
                        const auto it = best.find({r.map, r.query});
                        if (it != best.end())
                            ratios.push_back(r.cost / it->second);
                    }
                    if (r.solved && r.collision_free)
                        ++clean;
                    if (r.time_to_within_s >= 0.0)
                    {
                        ++within;
                        within_times.push_back(r.time_to_within_s);
                    }
                }
                md << "| " << name << " | " << count << " | " << exact << " | " << clean << " | " << std::setprecision(4)
                   << median(times) << " | " << std::setprecision(3) << median(ratios) << " | " << within << "/" << count
                   << " | " << std::setprecision(3) << median(within_times) << " |\n";
            }
            md << "\n## Queries (start -> goal: x, y [m], yaw [rad])\n\n| map | query | start | goal |\n| --- | --- | --- | --- |\n";
            md << std::setprecision(3);
            for (std::size_t m = 0; m < queries.size(); ++m)
                for (std::size_t q = 0; q < queries[m].size(); ++q)
                {
                    const auto &a = queries[m][q].start;
                    const auto &b = queries[m][q].goal;
                    md << "| " << mapStem(spec.maps[m]) << " | " << q << " | " << a.x << "," << a.y << "," << a.yaw << " | "
                       << b.x << "," << b.y << "," << b.yaw << " |\n";
                }
            md << "\nPer-run data: `runs.csv`; OMPL logs: `*.log` (ompl_benchmark_statistics.py, Planner Arena).\n";
            return md.str();
        }
    }  // namespace

    PlannerParamOverride parsePlannerParam(const std::string &text)
    {
        const std::size_t equals = text.find('=');
        PlannerParamOverride o;
        if (equals != std::string::npos)
        {
            const std::string key = text.substr(0, equals);
            o.value = text.substr(equals + 1);
            const std::size_t dot = key.find('.');
            o.planner = dot == std::string::npos ? std::string() : key.substr(0, dot);
            o.name = dot == std::string::npos ? key : key.substr(dot + 1);
        }
        if (equals == std::string::npos || o.name.empty() || o.value.empty() ||
            (o.planner.empty() && text.find('.') < equals))
            throw InputError("--planner-param '" + text + "': expected NAME=VALUE or PLANNER.NAME=VALUE");
        return o;
    }

    void applyPlannerParams(ob::Planner &planner, const std::string &planner_name,
                            const std::vector<PlannerParamOverride> &overrides)
    {
        ob::ParamSet &params = planner.params();
        for (const PlannerParamOverride &o : overrides)
        {
            if (!o.planner.empty() && o.planner != planner_name)
                continue;
            if (!params.hasParam(o.name))
            {
                std::vector<std::string> names;
                params.getParamNames(names);
                std::ostringstream why;
                why << "--planner-param: planner '" << planner_name << "' has no parameter '" << o.name
                    << "' (its parameters:";
                for (std::size_t i = 0; i < names.size(); ++i)
                    why << (i == 0 ? " " : ", ") << names[i];
                why << ")";
                throw InputError(why.str());
            }
            // The setters of trav's planners reject bad values by keeping the old one: read it back.
            bool accepted = false;
            try
            {
                accepted = params.setParam(o.name, o.value);
            }
            catch (const std::exception &e)  // OMPL's lexical casts throw ompl::Exception on text like "abc"
            {
                throw InputError("--planner-param: planner '" + planner_name + "' rejects " + o.name + " = '" +
                                 o.value + "': " + e.what());
            }
            std::string now;
            if (accepted && params.getParam(o.name, now))
            {
                const double wanted = toNumber(o.value);
                const double got = toNumber(now);
                if (std::isfinite(wanted) && std::isfinite(got))
                    accepted = std::abs(wanted - got) <= 1e-9 * std::max(1.0, std::abs(wanted));
            }
            if (!accepted)
                throw InputError("--planner-param: planner '" + planner_name + "' rejects " + o.name + " = '" +
                                 o.value + "'" + (now.empty() ? std::string() : " (it keeps " + now + ")"));
        }
    }

    std::string BenchmarkSpec::validate() const
    {
        std::ostringstream why;
        if (maps.empty())
            why << "no maps given";
        else if (planners.empty())
            why << "no planners given";
        else if (!(time_limit > 0.0))
            why << "the time limit must be > 0 [s], got " << time_limit;
        else if (runs == 0)
            why << "runs must be >= 1";
        else if (queries.empty() && (queries_per_map == 0 || !(query_distance > 0.0)))
            why << "random queries need a count >= 1 and a distance > 0 [m]";
        else if (!(within_fraction >= 0.0))
            why << "the within fraction must be >= 0";
        else if (out.empty())
            why << "no output folder given";
        return why.str();
    }

    std::vector<BenchmarkQuery> randomQueries(const PlanningJob &job, std::size_t count, double distance, unsigned int seed)
    {
        std::mt19937 rng(seed);
        const GridGeometry &g = job.map().geometry();
        std::uniform_real_distribution<double> x(g.origin().x(), g.upperCorner().x());
        std::uniform_real_distribution<double> y(g.origin().y(), g.upperCorner().y());
        std::uniform_real_distribution<double> yaw(-M_PI, M_PI);
        std::uniform_real_distribution<double> stretch(1.0, 1.1);
        const auto valid = [&job](const curves::Pose2D &pose) {
            try
            {
                job.requireValidEndpoint(pose, "query");
                return true;
            }
            catch (const InputError &)
            {
                return false;
            }
        };
        std::vector<BenchmarkQuery> queries;
        for (std::size_t attempt = 0; queries.size() < count && attempt < 200000; ++attempt)
        {
            const curves::Pose2D start{x(rng), y(rng), yaw(rng)};
            if (!valid(start))
                continue;
            const double heading = yaw(rng);
            const double d = distance * stretch(rng);
            const curves::Pose2D goal{start.x + d * std::cos(heading), start.y + d * std::sin(heading), yaw(rng)};
            if (valid(goal))
                queries.push_back({start, goal});
        }
        if (queries.size() < count)
        {
            std::ostringstream why;
            why << "found only " << queries.size() << " of " << count << " valid random queries of " << distance
                << " m on the map";
            throw InputError(why.str());
        }
        return queries;
    }

    std::vector<BenchmarkRun> runBenchmark(const BenchmarkSpec &spec)
    {
        throwIfInvalid(spec, "trav bench");
        for (const auto &name : spec.planners)
            requireKnownPlanner(name);
        // Load everything and choose the queries first: bad input fails before anything is written.
        std::vector<std::unique_ptr<PlanningJob>> jobs;
        std::vector<std::vector<BenchmarkQuery>> queries;
        for (std::size_t m = 0; m < spec.maps.size(); ++m)
        {
            jobs.push_back(std::make_unique<PlanningJob>(spec.maps[m], spec.options));
            if (spec.queries.empty())
                queries.push_back(randomQueries(*jobs.back(), spec.queries_per_map, spec.query_distance,
                                                spec.seed + static_cast<unsigned int>(m)));
            else
            {
                for (const auto &q : spec.queries)
                {
                    jobs.back()->requireValidEndpoint(q.start, "query start on " + spec.maps[m]);
                    jobs.back()->requireValidEndpoint(q.goal, "query goal on " + spec.maps[m]);
                }
                queries.push_back(spec.queries);
            }
        }
        // Planner parameters: set them once on throw-away planners, so that a bad one fails here too.
        {
            ompl::geometric::SimpleSetup &ss = *jobs.front()->planning().setup;
            planners::PlannerHints hints;
            hints.cell_size = jobs.front()->cellSize();
            hints.turning_radius = spec.options.turning_radius;
            for (const PlannerParamOverride &o : spec.planner_params)
                if (!o.planner.empty() &&
                    std::find(spec.planners.begin(), spec.planners.end(), o.planner) == spec.planners.end())
                    throw InputError("--planner-param: planner '" + o.planner + "' is not benchmarked");
            for (const std::string &name : spec.planners)
                applyPlannerParams(*planners::makePlanner(name, ss.getSpaceInformation(), hints), name,
                                   spec.planner_params);
        }
        createDirectories(spec.out);
        std::size_t total = 0;
        for (const auto &q : queries)
            total += q.size();
        ProgressBar progress("trav bench", total);
        std::vector<BenchmarkRun> runs;
        // OMPL takes one seed per process, before its first random number (later calls only warn).
        ompl::RNG::setSeed(spec.seed);
        for (std::size_t m = 0; m < jobs.size(); ++m)
            for (std::size_t q = 0; q < queries[m].size(); ++q)
            {
                const auto query_runs = benchmarkQuery(spec, *jobs[m], spec.maps[m], q, queries[m][q]);
                runs.insert(runs.end(), query_runs.begin(), query_runs.end());
                progress.advance(1, mapStem(spec.maps[m]) + " q" + std::to_string(q));
            }
        progress.finish();
        io::writeTextFileAtomically(spec.out + "/runs.csv", runsCsv(runs));
        io::writeTextFileAtomically(spec.out + "/summary.md", summaryMarkdown(spec, runs, queries));
        return runs;
    }
}  // namespace trav::app
