// The trav command line, end to end: a plan on a small map, and every bad input -> exit code 2, a
// message naming what is wrong, and no output files.
#include "CliRunner.h"
#include "trav/core/TraversabilityMap.h"
#if defined(TRAV_HAVE_PERCEPTION) && defined(TRAV_HAVE_LEARNING)
#include "trav/drive/Drive.h"
#endif
#include "trav/io/RecordedMapIO.h"

#include <nlohmann/json.hpp>

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace trav
{
    namespace fs = std::filesystem;

    namespace
    {
        using Outcome = trav::test::CliOutcome;

        Outcome runCommand(const std::string &arguments)
        {
            return trav::test::runTrav(arguments);
        }

        // A 40 m x 30 m map (0.2 m cells) with a wall that leaves a gap at the top.
        class CliTest : public ::testing::Test
        {
        protected:
            void SetUp() override
            {
                dir_ = fs::temp_directory_path() / ("trav_cli_test_" + std::to_string(::getpid()) + "_" +
                                                   ::testing::UnitTest::GetInstance()->current_test_info()->name());
                fs::remove_all(dir_);
                fs::create_directories(dir_);
                TraversabilityMap map(GridGeometry(0.2, {0.0, 0.0}, 200, 150));
                for (int y = 0; y < 150; ++y)
                    for (int x = 0; x < 200; ++x)
                    {
                        const bool wall = x >= 95 && x < 105 && y < 100;
                        map.setObserved({x, y}, wall ? 0.0F : (y < 40 ? 0.6F : 1.0F), wall);
                    }
                map_ = (dir_ / "map.yaml").string();
                io::saveRecordedMap(map, map_);
            }
            void TearDown() override
            {
                fs::remove_all(dir_);
            }
            std::string out() const
            {
                return (dir_ / "out").string();
            }
            bool outputWritten() const
            {
                return fs::exists(dir_ / "out");
            }

            fs::path dir_;
            std::string map_;
        };
    }  // namespace

    TEST_F(CliTest, HelpListsTheCommandsAndTheirOptions)
    {
        const Outcome top = runCommand("--help");
        EXPECT_EQ(top.exit_code, 0);
        EXPECT_NE(top.output.find("plan"), std::string::npos);
        EXPECT_NE(top.output.find("bench"), std::string::npos);
        const Outcome plan = runCommand("plan --help");
        EXPECT_EQ(plan.exit_code, 0);
        for (const char *option : {"--map", "--start", "--goal", "--planner", "--space", "--time", "--footprint",
                                   "--turning-radius", "--out"})
            EXPECT_NE(plan.output.find(option), std::string::npos) << option;
    }

    TEST_F(CliTest, PlansAroundTheWallAndWritesPathPictureAndSummary)
    {
        const Outcome outcome = runCommand("plan --map " + map_ + " --start 5,10,0 --goal 35,10,0 --planner hybrid_astar "
                                           "--space reeds_shepp --turning-radius 4 --time 5 --out " + out());
        ASSERT_EQ(outcome.exit_code, 0) << outcome.output;
        std::ifstream summary_file(out() + "/summary.json");
        const nlohmann::json summary = nlohmann::json::parse(summary_file);
        EXPECT_EQ(summary["planner"], "hybrid_astar");
        EXPECT_TRUE(summary["solved"].get<bool>());
        EXPECT_TRUE(summary["exact"].get<bool>());
        EXPECT_TRUE(summary["collision_free"].get<bool>());
        // Around the top end of the wall (y = 20 m): two legs of about 18 m, not the 30 m straight line.
        EXPECT_GT(summary["length_m"].get<double>(), 36.0);
        // State costs are >= 1 per metre, so the cost is at least the length (equal on free cells, up to rounding).
        EXPECT_GE(summary["cost"].get<double>(), summary["length_m"].get<double>() * (1.0 - 1e-12));
        EXPECT_TRUE(fs::exists(out() + "/plan.png"));

        std::ifstream csv(out() + "/path.csv");
        std::string line;
        std::getline(csv, line);
        EXPECT_EQ(line, "x,y,yaw");
        double px = 0, py = 0, highest = 0;
        int rows = 0;
        while (std::getline(csv, line))
        {
            double x = 0, y = 0, yaw = 0;
            ASSERT_EQ(std::sscanf(line.c_str(), "%lf,%lf,%lf", &x, &y, &yaw), 3) << line;
            if (rows++ > 0)
            {
                ASSERT_LE(std::hypot(x - px, y - py), 0.1 + 1e-6) << "states more than half a cell apart";
            }
            px = x;
            py = y;
            highest = std::max(highest, y);
        }
        EXPECT_GT(highest, 20.0);
        EXPECT_NEAR(px, 35.0, 1e-6);
    }

    // A yaw just outside OMPL's [-pi, pi) (pi rounded to 9 digits, or 3.15) is the same heading: it plans.
    TEST_F(CliTest, YawsOutsideOmplsRangeAreWrappedAndPlan)
    {
        const Outcome outcome = runCommand("plan --map " + map_ + " --start 5,10,-3.141592654 --goal 35,10,3.15 "
                                           "--planner hybrid_astar --space reeds_shepp --turning-radius 4 --time 5 --out " + out());
        ASSERT_EQ(outcome.exit_code, 0) << outcome.output;
        std::ifstream summary_file(out() + "/summary.json");
        EXPECT_TRUE(nlohmann::json::parse(summary_file)["solved"].get<bool>());
        std::ifstream csv(out() + "/path.csv");
        std::string line;
        std::getline(csv, line);
        while (std::getline(csv, line))
        {
            double x = 0, y = 0, yaw = 0;
            ASSERT_EQ(std::sscanf(line.c_str(), "%lf,%lf,%lf", &x, &y, &yaw), 3) << line;
            EXPECT_GE(yaw, -M_PI) << line;
            EXPECT_LT(yaw, M_PI) << line;
        }
    }

    TEST_F(CliTest, BadInputsExitWithTwoNameTheProblemAndWriteNothing)
    {
        fs::create_directories(dir_ / "broken");
        std::ofstream(dir_ / "broken" / "no_resolution.yaml") << "image: x.pgm\norigin: [0, 0, 0]\nnegate: 0\n"
                                                                  "occupied_thresh: 0.65\nfree_thresh: 0.196\n";
        std::ofstream(dir_ / "broken" / "bad.map") << "type octile\nheight 2\nwidth 3\nmap\n...\n.X.\n";
        const std::string base = " --out " + out();
        const struct
        {
            std::string arguments;
            std::string expected;
        } cases[] = {
            {"plan --map " + (dir_ / "missing.yaml").string() + " --start 5,10,0 --goal 35,10,0", "missing.yaml"},
            {"plan --map " + (dir_ / "broken" / "no_resolution.yaml").string() + " --start 5,10,0 --goal 35,10,0", "resolution"},
            {"plan --map " + (dir_ / "broken" / "bad.map").string() + " --start 1,1,0 --goal 2,1,0", "bad.map"},
            {"plan --map " + map_ + " --start 5,10 --goal 35,10,0", "--start"},
            {"plan --map " + map_ + " --start nan,10,0 --goal 35,10,0", "--start"},
            {"plan --map " + map_ + " --start 5,10,0 --goal 99,10,0", "outside the map"},
            {"plan --map " + map_ + " --start 20,10,0 --goal 35,10,0", "cell"},  // in the wall
            {"plan --map " + map_ + " --start 5,10,0 --goal 35,10,0 --planner astar", "unknown planner"},
            {"plan --map " + map_ + " --start 5,10,0 --goal 35,10,0 --space se3", "se3"},
            {"plan --map " + map_ + " --start 5,10,0 --goal 35,10,0 --footprint 4,-2,1", "width"},
            {"plan --map " + map_ + " --start 5,10,0 --goal 35,10,0 --turning-radius 0", "turning_radius"},
            {"plan --map " + map_ + " --start 5,10,0 --goal 35,10,0 --turning-radius 1e12", "diagonal"},
            {"plan --map " + map_ + " --start 5,10,0", "--goal"},
            {"plan --map " + map_ + " --start 5,10,0 --goal 35,10,0 --time inf", "--time"},
            {"plan --map " + map_ + " --start 5,10,0 --goal 35,10,0 --time 1e9", "--time"},
            {"plan --map " + map_ + " --start 5,10,0 --goal 35,10,0 --goal-tolerance nan", "--goal-tolerance"},
            {"plan --map " + map_ + " --start 5,10,0 --goal 35,10,0 --goal-tolerance -1", "--goal-tolerance"},
        };
        for (const auto &c : cases)
        {
            const Outcome outcome = runCommand(c.arguments + base);
            EXPECT_EQ(outcome.exit_code, 2) << c.arguments << "\n" << outcome.output;
            EXPECT_NE(outcome.output.find(c.expected), std::string::npos) << c.arguments << "\n" << outcome.output;
            EXPECT_FALSE(outputWritten()) << c.arguments;
        }
    }

    TEST_F(CliTest, BenchSetsPlannerParametersThroughTheirParamSet)
    {
        const std::string bench = "bench --map " + map_ + " --planners hybrid_astar --query '5,25,0;35,25,0' "
                                  "--space reeds_shepp --turning-radius 4 --time 5 --out " + out();
        const Outcome outcome = runCommand(bench + " --planner-param heuristic_weight=2.5 "
                                                   "--planner-param hybrid_astar.acceptance_factor=1.1");
        ASSERT_EQ(outcome.exit_code, 0) << outcome.output;
        // OMPL's Benchmark logs each planner's parameters: the overrides must be what it ran with.
        std::ifstream log_file(out() + "/map_q0.log");
        const std::string log((std::istreambuf_iterator<char>(log_file)), std::istreambuf_iterator<char>());
        EXPECT_NE(log.find("heuristic_weight = 2.5"), std::string::npos) << log.substr(0, 2000);
        EXPECT_NE(log.find("acceptance_factor = 1.1"), std::string::npos) << log.substr(0, 2000);
        fs::remove_all(out());

        const struct
        {
            std::string arguments;
            std::string expected;
        } cases[] = {
            {" --planner-param no_such_param=1", "no_such_param"},
            {" --planner-param no_such_param=1", "heuristic_weight"},  // lists the planner's parameters
            {" --planner-param heuristic_weight", "NAME=VALUE"},
            {" --planner-param heuristic_weight=0.5", "rejects"},    // the setter keeps the old value
            {" --planner-param heuristic_weight=abc", "heuristic_weight"},
            {" --planner-param rrtstar.range=1", "not benchmarked"},
        };
        for (const auto &c : cases)
        {
            const Outcome bad = runCommand(bench + c.arguments);
            EXPECT_EQ(bad.exit_code, 2) << c.arguments << "\n" << bad.output;
            EXPECT_NE(bad.output.find(c.expected), std::string::npos) << c.arguments << "\n" << bad.output;
            EXPECT_FALSE(outputWritten()) << c.arguments;
        }
    }

    TEST_F(CliTest, EmbeddingExampleRunsOnARecordedMap)
    {
        const std::string command = std::string(TRAV_EMBED_EXAMPLE) + " " + map_ + " 5 25 0 35 25 0 > " +
                                    (dir_ / "embed.txt").string() + " 2>&1";
        ASSERT_EQ(std::system(command.c_str()), 0);
        std::ifstream text(dir_ / "embed.txt");
        const std::string all((std::istreambuf_iterator<char>(text)), std::istreambuf_iterator<char>());
        EXPECT_NE(all.find("cost "), std::string::npos) << all;
    }

    TEST_F(CliTest, ExportsANav2Costmap)
    {
        const std::string yaml = (dir_ / "cost.yaml").string();
        const Outcome outcome = runCommand("export-costmap --map " + map_ + " --out " + yaml + " --inscribed-radius 0.5");
        ASSERT_EQ(outcome.exit_code, 0) << outcome.output;
        EXPECT_TRUE(fs::exists(yaml));
        EXPECT_TRUE(fs::exists(dir_ / "cost.png"));
    }
}  // namespace trav

#ifdef TRAV_HAVE_PERCEPTION
namespace trav
{
    // trav simulate -> trav bev: a drive, then its dataset with labels, precision and a preview.
    TEST(CliPerception, SimulatesADriveAndBuildsItsDataset)
    {
        const fs::path dir = fs::temp_directory_path() / ("trav_cli_perception_" + std::to_string(::getpid()));
        fs::remove_all(dir);
        fs::create_directories(dir);
        const std::string drive = (dir / "drive").string(), data = (dir / "data").string();

        Outcome outcome = runCommand("simulate --scenario offroad-winter --seed 2 --frames 4 --lidar-beams 32 --out " + drive);
        ASSERT_EQ(outcome.exit_code, 0) << outcome.output;
        EXPECT_TRUE(fs::exists(dir / "drive" / "drive.yaml"));

        outcome = runCommand("bev --drive " + drive + " --out " + data + " --preview-frames 2");
        ASSERT_EQ(outcome.exit_code, 0) << outcome.output;
        EXPECT_NE(outcome.output.find("non-traversable  precision"), std::string::npos) << outcome.output;
        for (const char *file : {"index.csv", "dataset.json", "preview.png", "bev_rgb/000003.png",
                                 "bev_geom/000003.png", "labels/000003.png"})
            EXPECT_TRUE(fs::exists(dir / "data" / file)) << file;

        outcome = runCommand("bev --drive " + drive + " --out " + data);  // in use: refused, nothing touched
        EXPECT_EQ(outcome.exit_code, 2) << outcome.output;
        EXPECT_NE(outcome.output.find("not empty"), std::string::npos) << outcome.output;
        outcome = runCommand("bev --drive " + drive + " --out " + data + " --overwrite");
        EXPECT_EQ(outcome.exit_code, 0) << outcome.output;

        const std::string fresh = (dir / "fresh").string();
        const struct
        {
            std::string arguments, expected;
        } cases[] = {
            {"simulate --scenario moon --out " + fresh, "moon"},
            {"simulate --frames 0 --out " + fresh, "frames"},
            {"simulate --time-of-day noon --out " + fresh, "'noon'"},
            {"bev --drive " + (dir / "missing").string() + " --out " + fresh, "missing"},
            {"bev --drive " + drive + " --out " + fresh + " --camera rear", "rear"},
        };
        for (const auto &c : cases)
        {
            outcome = runCommand(c.arguments);
            EXPECT_EQ(outcome.exit_code, 2) << c.arguments << "\n" << outcome.output;
            EXPECT_NE(outcome.output.find(c.expected), std::string::npos) << c.arguments << "\n" << outcome.output;
            EXPECT_FALSE(fs::exists(fresh)) << c.arguments;
        }

        // All or nothing: a frame that fails half-way leaves no dataset and no staging folder behind.
        const auto leftovers = [&] {
            std::vector<std::string> names;
            for (const auto &entry : fs::directory_iterator(dir))
                if (entry.path().filename().string().rfind(".fresh.partial-", 0) == 0)
                    names.push_back(entry.path().filename().string());
            return names;
        };
        fs::copy(dir / "drive", dir / "broken_drive", fs::copy_options::recursive);
        fs::resize_file(dir / "broken_drive" / "lidar" / "000002.bin", 5);
        outcome = runCommand("bev --drive " + (dir / "broken_drive").string() + " --out " + fresh);
        EXPECT_EQ(outcome.exit_code, 2) << outcome.output;
        EXPECT_NE(outcome.output.find("000002"), std::string::npos) << outcome.output;
        EXPECT_FALSE(fs::exists(fresh));
        EXPECT_TRUE(leftovers().empty());
        fs::remove_all(dir);
    }
}  // namespace trav
#endif

#if defined(TRAV_HAVE_PERCEPTION) && defined(TRAV_HAVE_LEARNING)
namespace trav
{
    // The whole pipeline from the command line: simulate -> bev -> train (a tiny network) -> run (live cost
    // layer, fixed and adaptive prototypes, replanning) -> eval. Checks the files of each step.
    TEST(CliPipeline, SimulateBevTrainRunEval)
    {
        const fs::path dir = fs::temp_directory_path() / ("trav_cli_pipeline_" + std::to_string(::getpid()));
        fs::remove_all(dir);
        fs::create_directories(dir);
        const auto path = [&](const std::string &name) { return (dir / name).string(); };
        std::ofstream(path("tiny.yaml"))
            << "network: {backbone: resnet18, input_channels: rgb, feature_dim: 8, base_width: 4, bev_rows: 300,"
               " bev_cols: 300, resolution: 0.2}\n"
               "loss: {cluster_counts: [4, 8], queue_capacity: 512, pixels_per_class: 64, recluster_every_steps: 2,"
               " warmup_epochs: 1}\n"
               "training: {epochs: 1, batch_size: 2, learning_rate: 1.0e-3, max_steps_per_epoch: 3, seed: 3}\n";

        Outcome outcome = runCommand("simulate --scenario offroad-summer --seed 4 --frames 12 --lidar-beams 32 --out " + path("drive"));
        ASSERT_EQ(outcome.exit_code, 0) << outcome.output;
        outcome = runCommand("bev --drive " + path("drive") + " --out " + path("data"));
        ASSERT_EQ(outcome.exit_code, 0) << outcome.output;
        outcome = runCommand("train --data " + path("data") + " --config " + path("tiny.yaml") + " --out " + path("model"));
        ASSERT_EQ(outcome.exit_code, 0) << outcome.output;
        for (const char *file : {"model.yaml", "weights.pt", "prototypes.json"})
            EXPECT_TRUE(fs::exists(dir / "model" / file)) << file;


        outcome = runCommand("run --drive " + path("drive") + " --model " + path("model") + " --out " + path("adaptive") +
                             " --plan 30,0 --plan-time 0.2");
        ASSERT_EQ(outcome.exit_code, 0) << outcome.output;
        EXPECT_NE(outcome.output.find("end_to_end"), std::string::npos) << outcome.output;
        for (const char *file : {"run.json", "preview.png", "prototypes.json", "plans.csv", "traversability/000011.png",
                                 "cost/000011.png"})
            EXPECT_TRUE(fs::exists(dir / "adaptive" / file)) << file;
        std::ifstream run_file(dir / "adaptive" / "run.json");
        const nlohmann::json run = nlohmann::json::parse(run_file);
        EXPECT_EQ(run.at("frames"), 12);
        EXPECT_EQ(run.at("method"), "trav-adaptive");
        EXPECT_TRUE(run.at("timings").contains("end_to_end"));
        EXPECT_GT(run.at("coverage").at("mean").get<double>(), 0.0);
        EXPECT_LE(run.at("coverage").at("mean").get<double>(), 1.0);
        EXPECT_EQ(run.at("similarity_mapping").at("kind"), "linear");  // the default
        // The replans are for the drive's vehicle (its body + the 0.3 m safety margin per side, 1.25 x its
        // smallest turning radius), not for the default car.
        const drive::VehicleGeometry vehicle = drive::Drive::open(path("drive")).spec().vehicle;
        ASSERT_TRUE(vehicle.min_turning_radius.has_value());
        const nlohmann::json &plans = run.at("plans");
        EXPECT_NEAR(plans.at("footprint").at("length").get<double>(), vehicle.length + 0.6, 1e-9);
        EXPECT_NEAR(plans.at("footprint").at("width").get<double>(), vehicle.width + 0.6, 1e-9);
        EXPECT_NEAR(plans.at("footprint").at("rear_overhang").get<double>(), vehicle.rearOverhang() + 0.3, 1e-9);
        EXPECT_NEAR(plans.at("turning_radius").get<double>(), 1.25 * *vehicle.min_turning_radius, 1e-9);
        outcome = runCommand("run --drive " + path("drive") + " --model " + path("model") + " --out " +
                             path("bad_mapping") + " --similarity-mapping " + path("missing.json"));
        EXPECT_EQ(outcome.exit_code, 2) << outcome.output;
        EXPECT_NE(outcome.output.find("missing.json"), std::string::npos) << outcome.output;
        EXPECT_FALSE(fs::exists(dir / "bad_mapping"));
        outcome = runCommand("run --drive " + path("drive") + " --model " + path("model") + " --out " +
                             path("many_threads") + " --threads 100000");  // a limit, not 100,000 threads
        EXPECT_EQ(outcome.exit_code, 2) << outcome.output;
        EXPECT_NE(outcome.output.find("threads"), std::string::npos) << outcome.output;
        EXPECT_FALSE(fs::exists(dir / "many_threads"));

        outcome = runCommand("run --drive " + path("drive") + " --model " + path("model") + " --out " + path("fixed") +
                             " --prototypes fixed");
        ASSERT_EQ(outcome.exit_code, 0) << outcome.output;
        std::ifstream fixed_file(dir / "fixed" / "run.json");
        const nlohmann::json fixed = nlohmann::json::parse(fixed_file);
        EXPECT_EQ(fixed.at("prototypes").front(), fixed.at("prototypes").back());  // never updated

        outcome = runCommand("eval --drive " + path("drive") + " --pred " + path("adaptive"));
        ASSERT_EQ(outcome.exit_code, 0) << outcome.output;
        for (const char *file : {"metrics.json", "curves.png", "reliability.png"})
            EXPECT_TRUE(fs::exists(dir / "adaptive" / "eval" / file)) << file;
        std::ifstream metrics_file(dir / "adaptive" / "eval" / "metrics.json");
        const nlohmann::json metrics = nlohmann::json::parse(metrics_file);
        EXPECT_EQ(metrics.at("calibration").at("bins").size(), 10u);
        EXPECT_TRUE(run.at("memory").contains("rss_mib_at_end"));
        EXPECT_EQ(run.at("memory").at("warm_up_frames"), 1);  // a tenth of the frames, at least one
        // frame_timings.csv: a header, then one row per frame with every stage, the queue, the resident set and the
        // heap (in use, kept free).
        std::ifstream timings_file(dir / "adaptive" / "frame_timings.csv");
        std::string header;
        std::getline(timings_file, header);
        EXPECT_EQ(header, "stem,bev_ms,inference_ms,prototypes_ms,traversability_ms,obstacles_ms,obstacles_wait_ms,"
                          "publish_ms,end_to_end_ms,prototypes,coverage,rss_mib,heap_in_use_mib,heap_kept_free_mib");
        std::size_t rows = 0;
        for (std::string row; std::getline(timings_file, row);)
            rows += std::count(row.begin(), row.end(), ',') == 13 ? 1 : 0;
        EXPECT_EQ(rows, run.at("frames").get<std::size_t>());

        // Calibration from the self-supervised labels, then a run that applies it.
        outcome = runCommand("calibrate --data " + path("data") + " --pred " + path("adaptive"));
        ASSERT_EQ(outcome.exit_code, 0) << outcome.output;
        ASSERT_TRUE(fs::exists(dir / "adaptive" / "calibration.json"));
        outcome = runCommand("run --drive " + path("drive") + " --model " + path("model") + " --out " +
                             path("calibrated") + " --calibration " + path("adaptive/calibration.json"));
        ASSERT_EQ(outcome.exit_code, 0) << outcome.output;
        std::ifstream calibrated_file(dir / "calibrated" / "run.json");
        EXPECT_EQ(nlohmann::json::parse(calibrated_file).at("calibration"), path("adaptive/calibration.json"));
        outcome = runCommand("calibrate --data " + path("missing") + " --pred " + path("adaptive"));
        EXPECT_EQ(outcome.exit_code, 2) << outcome.output;

        // The baselines of Table I: trained by `trav train` (training.method), run by `trav predict`, scored by eval.
        for (const char *method : {"schmid-autoencoder", "jung-mask-contrast"})
        {
            const std::string name(method);
            std::ofstream(path(name + ".yaml"))
                << "network: {backbone: resnet18, input_channels: rgb+geometry, feature_dim: 8, base_width: 4}\n"
                   "loss: {use_cluster: "
                << (name == "jung-mask-contrast" ? "false" : "true") << ", use_unlabel: "
                << (name == "jung-mask-contrast" ? "false" : "true")
                << ", pixels_per_class: 64}\ntraining: {method: " << name
                << ", epochs: 1, batch_size: 2, learning_rate: 1.0e-3, max_steps_per_epoch: 2}\n";
            outcome = runCommand("train --data " + path("data") + " --config " + path(name + ".yaml") + " --out " +
                                 path(name));
            ASSERT_EQ(outcome.exit_code, 0) << outcome.output;
            EXPECT_EQ(fs::exists(dir / name / "prototypes.json"), name == "jung-mask-contrast");
            outcome = runCommand("predict --data " + path("data") + " --model " + path(name) + " --out " +
                                 path(name + "-pred"));
            ASSERT_EQ(outcome.exit_code, 0) << outcome.output;
            EXPECT_TRUE(fs::exists(dir / (name + "-pred") / "traversability" / "000011.png"));
            outcome = runCommand("eval --drive " + path("drive") + " --pred " + path(name + "-pred"));
            ASSERT_EQ(outcome.exit_code, 0) << outcome.output;
            std::ifstream scored(dir / (name + "-pred") / "eval" / "metrics.json");
            const nlohmann::json m = nlohmann::json::parse(scored);
            EXPECT_EQ(m.at("frames").at("scored"), 12) << m.dump();
            EXPECT_EQ(m.at("method"), name == "jung-mask-contrast" ? "jung-mask-contrast-offline" : name);
        }
        outcome = runCommand("predict --data " + path("data") + " --model " + path("data") + " --out " + path("bad"));
        EXPECT_EQ(outcome.exit_code, 2) << outcome.output;  // not a model folder
        outcome = runCommand("run --drive " + path("drive") + " --model " + path("model") + " --out " +
                             path("network-only") + " --no-obstacle-override");
        ASSERT_EQ(outcome.exit_code, 0) << outcome.output;

        // The live embedding example: perception on one thread, replanning on the other, on the same drive.
        const std::string embed = std::string(TRAV_EMBED_LIVE_EXAMPLE) + " " + path("drive") + " " + path("model") +
                                  " 30 0 > " + path("embed.txt") + " 2>&1";
        EXPECT_EQ(std::system(embed.c_str()), 0);
        std::ifstream embed_file(path("embed.txt"));
        const std::string embed_output((std::istreambuf_iterator<char>(embed_file)), std::istreambuf_iterator<char>());
        EXPECT_NE(embed_output.find("replans solved"), std::string::npos) << embed_output;

        // Bad input: a model folder that is not one, an unknown prototype mode; nothing written.
        outcome = runCommand("run --drive " + path("drive") + " --model " + path("data") + " --out " + path("bad"));
        EXPECT_EQ(outcome.exit_code, 2) << outcome.output;
        outcome = runCommand("run --drive " + path("drive") + " --model " + path("model") + " --out " + path("bad") +
                             " --prototypes sometimes");
        EXPECT_EQ(outcome.exit_code, 2) << outcome.output;
        EXPECT_FALSE(fs::exists(dir / "bad"));
        fs::remove_all(dir);
    }
}  // namespace trav
#endif

#if defined(TRAV_HAVE_PERCEPTION) && defined(TRAV_HAVE_LEARNING)
namespace trav
{
    // The closed loop from the command line: a tiny model (simulate -> bev -> train), then trav drive to a
    // goal 25 m ahead along the route of another world; the outputs, drive.json's fields; bad input.
    TEST(CliDrive, DrivesAGeneratedWorldToAGoalAlongTheRoute)
    {
        const fs::path dir = fs::temp_directory_path() / ("trav_cli_drive_" + std::to_string(::getpid()));
        fs::remove_all(dir);
        fs::create_directories(dir);
        const auto path = [&](const std::string &name) { return (dir / name).string(); };
        std::ofstream(path("tiny.yaml"))
            << "network: {backbone: resnet18, input_channels: rgb, feature_dim: 8, base_width: 4, bev_rows: 300,"
               " bev_cols: 300, resolution: 0.2}\n"
               "loss: {cluster_counts: [4, 8], queue_capacity: 512, pixels_per_class: 64, recluster_every_steps: 2,"
               " warmup_epochs: 1}\n"
               "training: {epochs: 1, batch_size: 2, learning_rate: 1.0e-3, max_steps_per_epoch: 3, seed: 3}\n";
        Outcome outcome = runCommand("simulate --scenario offroad-summer --seed 4 --frames 8 --lidar-beams 32 --out " + path("drive"));
        ASSERT_EQ(outcome.exit_code, 0) << outcome.output;
        outcome = runCommand("bev --drive " + path("drive") + " --out " + path("data"));
        ASSERT_EQ(outcome.exit_code, 0) << outcome.output;
        outcome = runCommand("train --data " + path("data") + " --config " + path("tiny.yaml") + " --out " + path("model"));
        ASSERT_EQ(outcome.exit_code, 0) << outcome.output;

        const std::string common = "drive --scenario offroad-summer --seed 5 --model " + path("model");
        outcome = runCommand(common + " --distance 25 --max-time 20 --plan-time 0.2 --out " + path("closed"));
        ASSERT_EQ(outcome.exit_code, 0) << outcome.output;
        EXPECT_NE(outcome.output.find("reached the goal"), std::string::npos) << outcome.output;
        for (const char *file : {"drive.json", "route.csv", "route.png"})
            EXPECT_TRUE(fs::exists(dir / "closed" / file)) << file;
        std::ifstream json_file(dir / "closed" / "drive.json");
        const nlohmann::json drive = nlohmann::json::parse(json_file);
        EXPECT_EQ(drive.at("scenario"), "offroad-summer");
        EXPECT_EQ(drive.at("seed"), 5);
        EXPECT_EQ(drive.at("reached_goal"), true);
        EXPECT_EQ(drive.at("stop_reason"), "goal");
        EXPECT_LE(drive.at("final_distance_to_goal_m").get<double>(), 2.0);
        EXPECT_GT(drive.at("distance_driven_m").get<double>(), 20.0);
        EXPECT_GT(drive.at("average_speed_mps").get<double>(), 0.5);
        EXPECT_NEAR(drive.at("average_speed_kmh").get<double>(), 3.6 * drive.at("average_speed_mps").get<double>(), 1e-9);
        EXPECT_EQ(drive.at("collisions").at("count"), 0) << drive.at("collisions").dump();
        EXPECT_TRUE(drive.at("collisions").at("first").is_null());
        EXPECT_EQ(drive.at("interventions"), 0);
        EXPECT_GT(drive.at("frames").get<int>(), 0);
        EXPECT_GT(drive.at("replans").at("solved").get<int>(), 0);
        EXPECT_LE(drive.at("replans").at("solved").get<int>(), drive.at("replans").at("tried").get<int>());
        for (const char *stage : {"render", "cost_layer", "plan", "follow", "frame"})
            EXPECT_TRUE(drive.at("timings").contains(stage)) << stage;
        std::ifstream route_file(dir / "closed" / "route.csv");
        std::string header;
        std::getline(route_file, header);
        EXPECT_EQ(header, "t,x,y,yaw,speed");

        const std::string fresh = path("fresh");
        const struct
        {
            std::string arguments, expected;
        } cases[] = {
            {"drive --scenario moon --model " + path("model") + " --out " + fresh, "moon"},
            {common + " --goal 1e6,0 --out " + fresh, "outside the world"},
            {common + " --goal 1,2,3 --out " + fresh, "--goal"},
            {"drive --model " + path("missing") + " --out " + fresh, "missing"},
            {common + " --frames-per-second 0 --out " + fresh, "frames_per_second"},
            {common + " --out " + path("closed"), "not empty"},
        };
        for (const auto &c : cases)
        {
            outcome = runCommand(c.arguments);
            EXPECT_EQ(outcome.exit_code, 2) << c.arguments << "\n" << outcome.output;
            EXPECT_NE(outcome.output.find(c.expected), std::string::npos) << c.arguments << "\n" << outcome.output;
            EXPECT_FALSE(fs::exists(fresh)) << c.arguments;
        }
        outcome = runCommand("drive --help");
        for (const char *option : {"--scenario", "--seed", "--model", "--goal", "--distance", "--out", "--max-time",
                                   "--plan-time", "--frames-per-second"})
            EXPECT_NE(outcome.output.find(option), std::string::npos) << option;
        fs::remove_all(dir);
    }
}  // namespace trav
#endif
