// trav bench's engine: OMPL Benchmark logs with path cost and collision re-check, CSV and summary.
#include "app/BenchmarkRunner.h"

#include "trav/io/RecordedMapIO.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

namespace trav::app
{
    namespace fs = std::filesystem;

    TEST(BenchmarkRunner, LogsCostAndCollisionRecheckForEveryRun)
    {
        const fs::path dir = fs::temp_directory_path() / ("trav_bench_test_" + std::to_string(::getpid()));
        fs::remove_all(dir);
        fs::create_directories(dir);
        TraversabilityMap map(GridGeometry(0.2, {0.0, 0.0}, 150, 150));
        for (int y = 0; y < 150; ++y)
            for (int x = 0; x < 150; ++x)
            {
                const bool rock = std::hypot(x - 75, y - 75) < 15;
                map.setObserved({x, y}, rock ? 0.0F : 0.8F, rock);
            }
        const std::string map_path = (dir / "rock.yaml").string();
        io::saveRecordedMap(map, map_path);

        BenchmarkSpec spec;
        spec.maps = {map_path};
        spec.planners = {"hybrid_astar", "rrtstar"};
        spec.options.space = plugin::SpaceType::Dubins;
        spec.options.turning_radius = 3.0;
        spec.queries = {{{4.0, 15.0, 0.0}, {26.0, 15.0, 0.0}}};
        spec.time_limit = 2.0;
        spec.out = (dir / "bench").string();
        const std::vector<BenchmarkRun> runs = runBenchmark(spec);

        ASSERT_EQ(runs.size(), 2U);
        EXPECT_EQ(runs[0].planner, "hybrid_astar");
        EXPECT_TRUE(runs[0].exact);
        EXPECT_EQ(runs[1].planner, "rrtstar");
        for (const BenchmarkRun &run : runs)
        {
            if (!run.solved)
                continue;  // RRT* within its time limit: likely, not certain
            EXPECT_TRUE(run.collision_free) << run.planner;
            // Around a 6 m rock: longer than the 22 m straight line, costed at >= 1.8 per metre.
            EXPECT_GT(run.length_m, 22.0) << run.planner;
            EXPECT_GE(run.cost, 1.8 * run.length_m - 1e-6) << run.planner;
        }
        // The best run is within 5 % of the best cost by definition.
        const double best = std::min(runs[0].cost, runs[1].cost);
        for (const BenchmarkRun &run : runs)
        {
            if (run.cost == best)
            {
                EXPECT_GE(run.time_to_within_s, 0.0) << run.planner;
            }
        }

        std::ifstream log(spec.out + "/rock_q0.log");
        std::stringstream text;
        text << log.rdbuf();
        EXPECT_NE(text.str().find("solution cost REAL"), std::string::npos);
        EXPECT_NE(text.str().find("collision free BOOLEAN"), std::string::npos);
        EXPECT_TRUE(fs::exists(spec.out + "/runs.csv"));
        EXPECT_TRUE(fs::exists(spec.out + "/summary.md"));
        fs::remove_all(dir);
    }
}  // namespace trav::app
