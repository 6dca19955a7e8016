// Micro-benchmarks of the planning layer on the bundled 300 x 300, 0.2 m map (maps/offroad_300.yaml):
// state validity, motion cost and validation along curves, and Hybrid-A* queries of about 40 m.
//   build/release/tests/benchmarks/trav_planning_benchmarks [--benchmark_filter=...]
#include "trav/io/RecordedMapIO.h"
#include "trav/planners/HybridAStar.h"
#include "trav/plugin/TraversabilitySetup.h"

#include <ompl/base/ScopedState.h>
#include <ompl/base/spaces/SE2StateSpace.h>
#include <ompl/util/Console.h>

#include <benchmark/benchmark.h>

#include <cmath>
#include <random>
#include <vector>

namespace
{
    namespace ob = ompl::base;
    using trav::plugin::PlanningOptions;
    using trav::plugin::SpaceType;

    struct Bench
    {
        trav::plugin::CostLayer layer;
        trav::plugin::TraversabilityPlanning planning;
        std::vector<ob::ScopedState<ob::SE2StateSpace>> states;

        explicit Bench(SpaceType space)
        {
            ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
            layer.publish(std::make_shared<trav::TraversabilityMap>(
                trav::io::loadMap(std::string(TRAV_SOURCE_DIR) + "/maps/offroad_300.yaml")));
            PlanningOptions options;
            options.space = space;
            options.turning_radius = 5.0;
            planning = trav::plugin::makeTraversabilityPlanning(layer, options);
            planning.setup->getSpaceInformation()->setup();
            std::mt19937 rng(1);
            std::uniform_real_distribution<double> xy(2.0, 58.0);
            std::uniform_real_distribution<double> yaw(-M_PI, M_PI);
            while (states.size() < 1000)
            {
                ob::ScopedState<ob::SE2StateSpace> s(planning.setup->getStateSpace());
                s->setXY(xy(rng), xy(rng));
                s->setYaw(yaw(rng));
                states.push_back(s);
            }
        }
    };

    void BM_StateValidity(benchmark::State &state)
    {
        Bench bench(SpaceType::Dubins);
        std::size_t i = 0;
        for (auto _ : state)
            benchmark::DoNotOptimize(bench.planning.checker->isValid(bench.states[i++ % bench.states.size()].get()));
    }
    BENCHMARK(BM_StateValidity);

    void BM_MotionCost(benchmark::State &state)
    {
        Bench bench(static_cast<SpaceType>(state.range(0)));
        std::size_t i = 0;
        for (auto _ : state)
        {
            const auto &a = bench.states[i % bench.states.size()];
            const auto &b = bench.states[(i + 1) % bench.states.size()];
            ++i;
            benchmark::DoNotOptimize(bench.planning.objective->motionCost(a.get(), b.get()));
        }
    }
    BENCHMARK(BM_MotionCost)->Arg(0)->Arg(1)->Arg(2)->ArgName("space");

    // One planner answers the 20 queries in turn (as a vehicle's planner replans): its curve-length table
    // (arg "table") persists between them. Args: space (1 Dubins, 2 Reeds-Shepp), table (0 / 1).
    void BM_HybridAStarQuery(benchmark::State &state)
    {
        Bench bench(state.range(0) == 2 ? SpaceType::ReedsShepp : SpaceType::Dubins);
        ompl::geometric::SimpleSetup &ss = *bench.planning.setup;
        auto planner = std::make_shared<trav::planners::HybridAStar>(ss.getSpaceInformation());
        planner->params().setParam("use_curve_length_table", state.range(1) != 0 ? "1" : "0");
        ss.setPlanner(planner);
        // Valid ~40 m queries from the random states.
        std::vector<std::pair<std::size_t, std::size_t>> queries;
        for (std::size_t a = 0; a < bench.states.size() && queries.size() < 20; ++a)
            for (std::size_t b = a + 1; b < bench.states.size(); ++b)
            {
                const double d = std::hypot(bench.states[a]->getX() - bench.states[b]->getX(),
                                            bench.states[a]->getY() - bench.states[b]->getY());
                if (d > 40.0 && d < 44.0 && bench.planning.checker->isValid(bench.states[a].get()) &&
                    bench.planning.checker->isValid(bench.states[b].get()))
                {
                    queries.emplace_back(a, b);
                    break;
                }
            }
        std::size_t q = 0;
        std::size_t solved = 0;
        for (auto _ : state)
        {
            const auto &[a, b] = queries[q++ % queries.size()];
            ss.clear();
            ss.setStartAndGoalStates(bench.states[a], bench.states[b]);
            solved += ss.solve(1.0) == ob::PlannerStatus::EXACT_SOLUTION ? 1 : 0;
        }
        state.counters["solved_fraction"] = static_cast<double>(solved) / static_cast<double>(state.iterations());
    }
    BENCHMARK(BM_HybridAStarQuery)
        ->ArgsProduct({{1, 2}, {0, 1}})
        ->ArgNames({"space", "table"})
        ->Unit(benchmark::kMillisecond);
}  // namespace

BENCHMARK_MAIN();
