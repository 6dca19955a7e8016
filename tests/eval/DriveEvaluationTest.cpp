// Scoring a prediction folder against a drive's gt/ (counts and coverage hand-checked in EvalTestDrive.h),
// writing the results, and bad inputs -> InputError naming the file.
#include "EvalTestDrive.h"

#include "trav/core/Error.h"
#include "trav/eval/DriveEvaluation.h"
#include "trav/eval/EvaluationReport.h"

#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

namespace trav::eval
{
    namespace
    {
        namespace fs = std::filesystem;

        class DriveEvaluationTest : public ::testing::Test
        {
        protected:
            void SetUp() override
            {
                tiny_ = test::makeTinyDrive(::testing::UnitTest::GetInstance()->current_test_info()->name());
            }
            void TearDown() override
            {
                fs::remove_all(tiny_.root);
            }
            DriveEvaluation score() const
            {
                return scoreDrive(tiny_.drive.string(), tiny_.pred.string());
            }
            /// Expects scoring to throw an InputError whose message contains `needle`.
            void expectErrorNaming(const std::string &needle) const
            {
                try
                {
                    score();
                    ADD_FAILURE() << "no InputError; expected one naming " << needle;
                }
                catch (const InputError &e)
                {
                    EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
                }
            }
            fs::path predPng(const std::string &stem) const
            {
                return tiny_.pred / "traversability" / (stem + ".png");
            }

            test::TinyDrive tiny_;
        };

        TEST_F(DriveEvaluationTest, CountsCoverageAndScoresAreAsHandChecked)
        {
            const DriveEvaluation e = score();
            EXPECT_EQ(e.frames_in_drive, 3U);
            EXPECT_EQ(e.frames_scored, 1U);
            EXPECT_EQ(e.frames_missing, 1U);
            EXPECT_EQ(e.frames_without_gt, 1U);
            EXPECT_EQ(e.labelled_cells, 250U);
            EXPECT_EQ(e.scored_cells, 150U);
            EXPECT_NEAR(e.coverage, 0.6, 1e-12);
            EXPECT_EQ(e.metrics.positives, 50U);
            EXPECT_EQ(e.metrics.negatives, 100U);
            EXPECT_NEAR(e.metrics.auroc, 0.75, 1e-12);
            EXPECT_NEAR(e.metrics.average_precision, 0.5, 1e-12);
            EXPECT_NEAR(e.metrics.best_f1.threshold, 200.0 / 254.0, 1e-12);
            EXPECT_NEAR(e.metrics.best_f1.f1, 2.0 / 3.0, 1e-12);
            EXPECT_NEAR(e.metrics.best_f1.precision, 0.5, 1e-12);
            EXPECT_NEAR(e.metrics.best_f1.recall, 1.0, 1e-12);
            EXPECT_NEAR(e.metrics.best_f1.fpr, 0.5, 1e-12);
            EXPECT_NEAR(e.metrics.best_f1.fnr, 0.0, 1e-12);
            EXPECT_EQ(e.method, "toy");
            EXPECT_EQ(e.run_drive, "tiny");
            EXPECT_EQ(e.drive_name, "tiny");
        }

        TEST_F(DriveEvaluationTest, MethodOptionOverridesRunJsonAndProgressIsReported)
        {
            DriveScoringOptions options;
            options.method = "mine";
            std::size_t calls = 0;
            const DriveEvaluation e = scoreDrive(tiny_.drive.string(), tiny_.pred.string(), options,
                                                 [&](std::size_t done, std::size_t total) {
                                                     ++calls;
                                                     EXPECT_EQ(done, calls);
                                                     EXPECT_EQ(total, 3U);
                                                 });
            EXPECT_EQ(e.method, "mine");
            EXPECT_EQ(calls, 3U);
        }

        TEST_F(DriveEvaluationTest, WritesMetricsCurvesAndPicture)
        {
            const DriveEvaluation e = score();
            const fs::path out = tiny_.root / "out" / "eval";
            writeEvaluation(e, out.string());
            std::ifstream in(out / "metrics.json");
            const nlohmann::json json = nlohmann::json::parse(in);
            EXPECT_EQ(json["format"], "trav-eval/1");
            EXPECT_NEAR(json["auroc"].get<double>(), 0.75, 1e-12);
            EXPECT_NEAR(json["ap"].get<double>(), 0.5, 1e-12);
            EXPECT_NEAR(json["coverage"].get<double>(), 0.6, 1e-12);
            EXPECT_EQ(json["frames"]["missing_prediction"], 1);
            EXPECT_EQ(json["cells"]["scored"], 150);
            EXPECT_EQ(json["method"], "toy");
            const cv::Mat picture = cv::imread((out / "curves.png").string());
            EXPECT_FALSE(picture.empty());
            std::ifstream csv(out / "curves.csv");
            std::string header;
            std::getline(csv, header);
            EXPECT_EQ(header, "curve,threshold,x,y");
            std::string first;
            std::getline(csv, first);
            EXPECT_EQ(first, "roc,inf,0,0");
            for (const auto &entry : fs::directory_iterator(out))  // no temporaries left
                EXPECT_NE(entry.path().filename().string().front(), '.');
        }

        TEST_F(DriveEvaluationTest, OneClassGivesNullAuroc)
        {
            // Only the traversable block scored: make the non-traversable block unobserved.
            cv::Mat pred = cv::imread(predPng("000000").string(), cv::IMREAD_UNCHANGED);
            pred(cv::Rect(0, 10, 10, 10)).setTo(255);
            cv::imwrite(predPng("000000").string(), pred);
            const DriveEvaluation e = score();
            EXPECT_TRUE(std::isnan(e.metrics.auroc));
            EXPECT_NEAR(e.metrics.average_precision, 1.0, 1e-12);
            const nlohmann::json json = nlohmann::json::parse(metricsJson(e));
            EXPECT_TRUE(json["auroc"].is_null());
            EXPECT_TRUE(json["fpr"].is_null());
            EXPECT_FALSE(json["notes"].empty());
            writeEvaluation(e, (tiny_.root / "out").string());  // draws undefined curves without crashing
        }

        TEST_F(DriveEvaluationTest, MissingGroundTruthNamesTheFile)
        {
            fs::remove(tiny_.drive / "gt" / "000000.png");
            expectErrorNaming((tiny_.drive / "gt" / "000000.png").string());
        }

        TEST_F(DriveEvaluationTest, WrongSizeNamesTheFile)
        {
            test::writeImage(predPng("000000"), 200, 300, CV_8UC1, 0);
            expectErrorNaming(predPng("000000").string());
        }

        TEST_F(DriveEvaluationTest, WrongGtSizeNamesTheFile)
        {
            test::writeImage(tiny_.drive / "gt" / "000001.png", 300, 299, CV_8UC1, 255);
            expectErrorNaming((tiny_.drive / "gt" / "000001.png").string());
        }

        TEST_F(DriveEvaluationTest, WrongTypeNamesTheFile)
        {
            test::writeImage(predPng("000000"), 300, 300, CV_16UC1, 0);
            expectErrorNaming(predPng("000000").string());
            test::writeImage(predPng("000000"), 300, 300, CV_8UC3, 0);
            expectErrorNaming(predPng("000000").string());
        }

        TEST_F(DriveEvaluationTest, BadGroundTruthValueNamesTheFile)
        {
            test::writeImage(tiny_.drive / "gt" / "000000.png", 300, 300, CV_8UC1, 7);
            expectErrorNaming("value 7");
            expectErrorNaming((tiny_.drive / "gt" / "000000.png").string());
        }

        TEST_F(DriveEvaluationTest, MissingTraversabilityFolderNamesIt)
        {
            fs::remove_all(tiny_.pred / "traversability");
            expectErrorNaming((tiny_.pred / "traversability").string());
        }

        TEST_F(DriveEvaluationTest, EmptyTraversabilityFolderIsAnError)
        {
            fs::remove(predPng("000000"));
            expectErrorNaming("no <stem>.png");
        }

        TEST_F(DriveEvaluationTest, PredictionOfAnUnknownFrameNamesIt)
        {
            test::writeImage(predPng("999999"), 300, 300, CV_8UC1, 0);
            expectErrorNaming(predPng("999999").string());
        }

        TEST_F(DriveEvaluationTest, MissingFramesFileNamesIt)
        {
            fs::remove(tiny_.drive / "frames.csv");
            expectErrorNaming((tiny_.drive / "frames.csv").string());
        }

        TEST_F(DriveEvaluationTest, MalformedRunJsonNamesIt)
        {
            std::ofstream(tiny_.pred / "run.json") << "{not json";
            expectErrorNaming((tiny_.pred / "run.json").string());
        }

        TEST_F(DriveEvaluationTest, FramesCsvWithoutLidarColumnNamesIt)
        {
            std::ofstream(tiny_.drive / "frames.csv") << "stamp,camera_front\n0.0,a.png\n";
            expectErrorNaming("no 'lidar' column");
        }

        TEST_F(DriveEvaluationTest, DriveWithoutYamlUsesDefaults)
        {
            fs::remove(tiny_.drive / "drive.yaml");
            const DriveEvaluation e = score();
            EXPECT_EQ(e.drive_name, "");
            EXPECT_EQ(e.scored_cells, 150U);
        }
    }  // namespace
}  // namespace trav::eval
