// The 8-bit histogram path equals the sort path on quantised data; frames add the right cells; the
// prediction writer / reader round-trips.
#include "trav/core/Error.h"
#include "trav/eval/PredictionImage.h"
#include "trav/eval/ScoreHistogram.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <random>

namespace trav::eval
{
    namespace
    {
        void expectSame(double a, double b, double tolerance = 1e-9)
        {
            if (std::isnan(a) || std::isnan(b))
                EXPECT_TRUE(std::isnan(a) && std::isnan(b));
            else
                EXPECT_NEAR(a, b, tolerance);
        }

        TEST(ScoreHistogramTest, EqualsTheSortPathOnRandomQuantisedData)
        {
            std::mt19937 random(7);
            for (int trial = 0; trial < 5; ++trial)
            {
                // Few distinct codes in some trials (many ties), all 255 in others.
                const int codes = trial % 2 == 0 ? 6 : 255;
                std::uniform_int_distribution<int> code(0, codes - 1);
                std::bernoulli_distribution positive(0.3 + 0.1 * trial);
                ScoreHistogram histogram;
                std::vector<float> scores;
                std::vector<std::uint8_t> labels;
                for (int i = 0; i < 20000; ++i)
                {
                    const auto v = static_cast<std::uint8_t>(code(random) * (254 / (codes - 1)));
                    // Positives drawn a bit higher so that AUROC is not 0.5.
                    const bool traversable = positive(random);
                    const std::uint8_t shifted =
                        traversable ? static_cast<std::uint8_t>(std::min(254, v + 254 / (codes - 1))) : v;
                    histogram.add(shifted, traversable);
                    scores.push_back(static_cast<float>(shifted / 254.0));
                    labels.push_back(traversable ? 1 : 0);
                }
                const BinaryMetrics a = histogram.metrics();
                const BinaryMetrics b = scoreBinary(scores, labels);
                EXPECT_EQ(a.positives, b.positives);
                EXPECT_EQ(a.negatives, b.negatives);
                expectSame(a.auroc, b.auroc);
                expectSame(a.average_precision, b.average_precision);
                expectSame(a.best_f1.threshold, b.best_f1.threshold, 1e-6);  // float vs double code / 254
                expectSame(a.best_f1.f1, b.best_f1.f1);
                expectSame(a.best_f1.precision, b.best_f1.precision);
                expectSame(a.best_f1.recall, b.best_f1.recall);
                expectSame(a.best_f1.fpr, b.best_f1.fpr);
                expectSame(a.best_f1.fnr, b.best_f1.fnr);
                ASSERT_EQ(a.roc.size(), b.roc.size());
                for (std::size_t i = 0; i < a.roc.size(); ++i)
                {
                    expectSame(a.roc[i].fpr, b.roc[i].fpr);
                    expectSame(a.pr[i].precision, b.pr[i].precision);
                }
                EXPECT_GT(a.auroc, 0.5);
            }
        }

        TEST(ScoreHistogramTest, AddFrameScoresLabelledObservedCells)
        {
            // gt: row 0 = 255 255 128; row 1 = 0 0 255. prediction: row 0 = 254 255 10; row 1 = 0 127 255.
            // Labelled: 5 (the 128 is not). Scored: (0,0) P code 254, (1,0) N code 0, (1,1) N code 127 -> 3.
            const cv::Mat gt = (cv::Mat_<std::uint8_t>(2, 3) << 255, 255, 128, 0, 0, 255);
            const cv::Mat pred = (cv::Mat_<std::uint8_t>(2, 3) << 254, 255, 10, 0, 127, 255);
            ScoreHistogram histogram;
            const ScoreHistogram::FrameCounts counts = histogram.addFrame(gt, pred);
            EXPECT_EQ(counts.labelled, 5U);
            EXPECT_EQ(counts.scored, 3U);
            EXPECT_EQ(histogram.positives(254), 1U);
            EXPECT_EQ(histogram.negatives(0), 1U);
            EXPECT_EQ(histogram.negatives(127), 1U);
            EXPECT_EQ(histogram.total(), 3U);
            EXPECT_NEAR(histogram.metrics().auroc, 1.0, 1e-12);

            EXPECT_THROW(histogram.addFrame(gt, cv::Mat(3, 2, CV_8UC1, cv::Scalar(0))), InputError);
            EXPECT_THROW(histogram.addFrame(gt, cv::Mat(2, 3, CV_16UC1, cv::Scalar(0))), InputError);
            const cv::Mat bad_gt = (cv::Mat_<std::uint8_t>(2, 3) << 255, 7, 128, 0, 0, 255);
            EXPECT_THROW(histogram.addFrame(bad_gt, pred), InputError);
            EXPECT_EQ(histogram.total(), 3U);  // unchanged by the failed frame
            EXPECT_THROW(histogram.add(255, true), InputError);

            ScoreHistogram other;
            other.merge(histogram);
            EXPECT_EQ(other.total(), 3U);
        }

        TEST(PredictionImageTest, WriteAndReadRoundTrip)
        {
            const std::filesystem::path dir =
                std::filesystem::temp_directory_path() / ("trav_eval_png_" + std::to_string(::getpid()));
            std::filesystem::create_directories(dir);
            cv::Mat p(300, 300, CV_32FC1, cv::Scalar(0.5F));
            cv::Mat observed(300, 300, CV_8UC1, cv::Scalar(255));
            p.at<float>(0, 0) = 1.0F;
            p.at<float>(0, 1) = 0.0F;
            p.at<float>(0, 2) = 0.3F;  // round(76.2) = 76
            observed.at<std::uint8_t>(1, 0) = 0;
            const std::string path = (dir / "000001.png").string();
            writeTraversabilityPng(path, p, observed);
            const cv::Mat codes = readPredictionCodes(path);
            EXPECT_EQ(codes.at<std::uint8_t>(0, 0), 254);
            EXPECT_EQ(codes.at<std::uint8_t>(0, 1), 0);
            EXPECT_EQ(codes.at<std::uint8_t>(0, 2), 76);
            EXPECT_EQ(codes.at<std::uint8_t>(0, 3), 127);  // round(127.0)
            EXPECT_EQ(codes.at<std::uint8_t>(1, 0), 255);
            const TraversabilityImage image = readTraversabilityPng(path);
            EXPECT_NEAR(image.probability.at<float>(0, 2), 76.0 / 254.0, 1e-6);
            EXPECT_EQ(image.observed.at<std::uint8_t>(1, 0), 0);
            EXPECT_EQ(image.observed.at<std::uint8_t>(0, 2), 255);

            p.at<float>(5, 5) = 1.5F;
            EXPECT_THROW(writeTraversabilityPng(path, p, observed), InputError);
            EXPECT_THROW(readPredictionCodes(path, 100), InputError);  // wrong size
            std::filesystem::remove_all(dir);
        }
    }  // namespace
}  // namespace trav::eval
