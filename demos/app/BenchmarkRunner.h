#pragma once
/// \file
/// \brief Cost-aware path benchmarks: ompl::tools::Benchmark over maps x queries x planners, with the
/// path cost and an independent collision re-check logged for every run.

#include "PlanningJob.h"

#include <ompl/base/Planner.h>

#include <string>
#include <vector>

namespace trav::app
{
    /// \brief A start / goal pair.
    struct BenchmarkQuery
    {
        curves::Pose2D start;
        curves::Pose2D goal;
    };

    /// \brief A planner parameter override, set through the planner's ompl::base::ParamSet (declareParam).
    struct PlannerParamOverride
    {
        std::string planner;  ///< planner name it applies to; empty = every benchmarked planner
        std::string name;     ///< parameter name, e.g. "heuristic_weight"
        std::string value;    ///< its value as text, e.g. "2.5"
    };

    /// \brief Parses "NAME=VALUE" or "PLANNER.NAME=VALUE" (the form of `trav bench --planner-param`).
    /// \throws InputError naming the text when it is not of that form.
    PlannerParamOverride parsePlannerParam(const std::string &text);

    /// \brief Sets every override that applies to `planner_name` on `planner` through its ParamSet.
    /// \throws InputError for a parameter the planner does not declare (listing those it does) or a value
    /// its setter rejects.
    void applyPlannerParams(ompl::base::Planner &planner, const std::string &planner_name,
                            const std::vector<PlannerParamOverride> &overrides);

    /// \brief What to run.
    struct BenchmarkSpec
    {
        std::vector<std::string> maps;
        std::vector<std::string> planners;
        plugin::PlanningOptions options;
        std::size_t queries_per_map = 5;  ///< random queries when `queries` is empty
        double query_distance = 40.0;     ///< straight-line start-goal distance of random queries [m]
        std::vector<BenchmarkQuery> queries;  ///< explicit queries (used on every map) instead
        double time_limit = 10.0;         ///< per run [s]
        unsigned int runs = 1;            ///< runs per planner and query
        double goal_tolerance = PlanRequest{}.goal_tolerance;
        double within_fraction = 0.05;    ///< "within 5 % of the best cost"
        unsigned int seed = 1;
        std::string out;                  ///< output folder
        std::vector<PlannerParamOverride> planner_params;  ///< applied to each planner before it runs

        std::string validate() const;
    };

    /// \brief One run of one planner on one query.
    struct BenchmarkRun
    {
        std::string map;
        std::size_t query = 0;
        std::string planner;
        unsigned int run = 0;
        bool solved = false;
        bool exact = false;
        double time_s = 0.0;       ///< time to the (final) solution [s]
        double cost = 0.0;         ///< objective cost of the returned path
        double length_m = 0.0;     ///< curve length of the returned path [m]
        bool collision_free = false;  ///< densified footprint re-check against the map
        /// \brief First time [s] the planner's best cost came within within_fraction of the best cost any
        /// planner reached on the query; < 0 when it never did.
        double time_to_within_s = -1.0;
        std::vector<std::pair<double, double>> cost_progress;  ///< (time [s], best cost) samples
    };

    /// \brief Random valid queries on a job's map: valid start and goal poses whose distance lies in
    /// [distance, 1.1 distance], deterministic for a seed. \throws InputError when none can be found.
    std::vector<BenchmarkQuery> randomQueries(const PlanningJob &job, std::size_t count, double distance, unsigned int seed);

    /// \brief Runs the benchmark, writes `out/<map>_q<k>.log` (OMPL's benchmark log, readable by
    /// ompl_benchmark_statistics.py / Planner Arena), `out/runs.csv` and `out/summary.md`; returns all runs.
    std::vector<BenchmarkRun> runBenchmark(const BenchmarkSpec &spec);
}  // namespace trav::app
