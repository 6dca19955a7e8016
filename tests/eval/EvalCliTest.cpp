// `trav eval` end to end: success writes metrics.json / curves.csv / curves.png and a table; every bad
// input exits with 2, names the file and writes nothing.
#include "CliRunner.h"
#include "EvalTestDrive.h"

#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>

#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <unistd.h>
#include <fstream>

namespace trav::eval
{
    namespace
    {
        namespace fs = std::filesystem;

        using Outcome = trav::test::CliOutcome;

        Outcome runCommand(const std::string &arguments)
        {
            return trav::test::runTrav(arguments);
        }

        class EvalCliTest : public ::testing::Test
        {
        protected:
            void SetUp() override
            {
                tiny_ = test::makeTinyDrive(std::string("cli_") +
                                            ::testing::UnitTest::GetInstance()->current_test_info()->name());
            }
            void TearDown() override
            {
                fs::remove_all(tiny_.root);
            }
            std::string arguments() const
            {
                return "eval --drive " + tiny_.drive.string() + " --pred " + tiny_.pred.string();
            }
            void expectBadInputWritesNothing(const std::string &needle) const
            {
                const Outcome outcome = runCommand(arguments());
                EXPECT_EQ(outcome.exit_code, 2) << outcome.output;
                EXPECT_NE(outcome.output.find(needle), std::string::npos) << outcome.output;
                EXPECT_FALSE(fs::exists(tiny_.pred / "eval"));
            }

            test::TinyDrive tiny_;
        };

        TEST_F(EvalCliTest, WritesMetricsAndPrintsATable)
        {
            const Outcome outcome = runCommand(arguments());
            ASSERT_EQ(outcome.exit_code, 0) << outcome.output;
            EXPECT_NE(outcome.output.find("AUROC      0.7500"), std::string::npos) << outcome.output;
            EXPECT_NE(outcome.output.find("coverage   0.6000"), std::string::npos) << outcome.output;
            const fs::path out = tiny_.pred / "eval";
            EXPECT_TRUE(fs::exists(out / "curves.png"));
            EXPECT_TRUE(fs::exists(out / "curves.csv"));
            std::ifstream in(out / "metrics.json");
            const nlohmann::json json = nlohmann::json::parse(in);
            EXPECT_NEAR(json["auroc"].get<double>(), 0.75, 1e-12);
            EXPECT_NEAR(json["f1"].get<double>(), 2.0 / 3.0, 1e-12);
            EXPECT_EQ(json["method"], "toy");
        }

        TEST_F(EvalCliTest, OutAndMethodOptions)
        {
            const fs::path out = tiny_.root / "elsewhere";
            const Outcome outcome = runCommand(arguments() + " --out " + out.string() + " --method named");
            ASSERT_EQ(outcome.exit_code, 0) << outcome.output;
            std::ifstream in(out / "metrics.json");
            EXPECT_EQ(nlohmann::json::parse(in)["method"], "named");
            EXPECT_FALSE(fs::exists(tiny_.pred / "eval"));
        }

        TEST_F(EvalCliTest, MissingGroundTruthExitsTwo)
        {
            fs::remove(tiny_.drive / "gt" / "000000.png");
            expectBadInputWritesNothing("000000.png");
        }

        TEST_F(EvalCliTest, WrongSizeExitsTwo)
        {
            test::writeImage(tiny_.pred / "traversability" / "000000.png", 100, 100, CV_8UC1, 3);
            expectBadInputWritesNothing("000000.png");
        }

        TEST_F(EvalCliTest, WrongTypeExitsTwo)
        {
            test::writeImage(tiny_.pred / "traversability" / "000000.png", 300, 300, CV_16UC1, 3);
            expectBadInputWritesNothing("16-bit");
        }

        TEST_F(EvalCliTest, MissingTraversabilityFolderExitsTwo)
        {
            fs::remove_all(tiny_.pred / "traversability");
            expectBadInputWritesNothing("traversability");
        }

        TEST_F(EvalCliTest, MissingOptionsExitTwo)
        {
            const Outcome outcome = runCommand("eval --drive " + tiny_.drive.string());
            EXPECT_EQ(outcome.exit_code, 2) << outcome.output;
            EXPECT_FALSE(fs::exists(tiny_.pred / "eval"));
        }

#ifdef TRAV_TEST_POINT_LABEL_TRUTH
        // RELLIS-3D's frame has per-point labels and no gt/: trav eval rasterises them to the BEV, as trav bev
        // does for its label precision. A constant prediction ranks nothing: AUROC exactly 0.5.
        TEST(EvalCliRealData, ScoresARellisFrameAgainstItsPointLabels)
        {
            const fs::path drive = fs::path(TRAV_SHARED_DATA_DIR) / "rellis3d-frame";
            if (!fs::exists(drive / "drive.yaml"))
                GTEST_SKIP() << "shared data not found at " << drive;
            const fs::path pred = fs::temp_directory_path() / ("trav_eval_rellis_" + std::to_string(::getpid()));
            fs::remove_all(pred);
            fs::create_directories(pred / "traversability");
            test::writeImage(pred / "traversability" / "000104.png", 300, 300, CV_8UC1, 200);
            const Outcome outcome = runCommand("eval --drive " + drive.string() + " --pred " + pred.string());
            ASSERT_EQ(outcome.exit_code, 0) << outcome.output;
            std::ifstream in(pred / "eval" / "metrics.json");
            const nlohmann::json json = nlohmann::json::parse(in);
            EXPECT_EQ(json["frames"]["scored"].get<int>(), 1);
            EXPECT_GT(json["cells"]["positives"].get<long>(), 1000);
            EXPECT_GT(json["cells"]["negatives"].get<long>(), 100);
            EXPECT_DOUBLE_EQ(json["auroc"].get<double>(), 0.5);
            EXPECT_DOUBLE_EQ(json["coverage"].get<double>(), 1.0);
            fs::remove_all(pred);
        }
#endif
    }  // namespace
}  // namespace trav::eval
