// Precision and recall per label class on hand-made images, and ground truth from labelled points.
#include "trav/core/Error.h"
#include "trav/labels/LabelPrecision.h"

#include <gtest/gtest.h>

#include <limits>

namespace trav::labels
{
    namespace
    {
        constexpr std::uint8_t T = kLabelTraversable, N = kLabelNonTraversable, U = kLabelUnlabelled;

        cv::Mat image(std::initializer_list<std::initializer_list<std::uint8_t>> rows)
        {
            cv::Mat result(static_cast<int>(rows.size()), static_cast<int>(rows.begin()->size()), CV_8UC1);
            int r = 0;
            for (const auto &row : rows)
            {
                int c = 0;
                for (const std::uint8_t value : row)
                    result.at<std::uint8_t>(r, c++) = value;
                ++r;
            }
            return result;
        }

        TEST(LabelPrecision, CountsPerClassByHand)
        {
            const cv::Mat labels = image({{T, T, N, U}, {N, T, U, U}, {T, N, N, T}});
            const cv::Mat truth = image({{T, N, N, T}, {N, T, N, U}, {U, N, T, T}});
            const LabelScores scores = scoreLabels(labels, truth);
            // traversable labels at (0,0) T ok, (0,1) N wrong, (1,1) T ok, (2,0) unscored, (2,3) T ok.
            EXPECT_EQ(scores.traversable.labelled, 4u);
            EXPECT_EQ(scores.traversable.correct, 3u);
            EXPECT_EQ(scores.traversable.truth, 5u);  // (0,0) (0,3) (1,1) (2,2) (2,3)
            EXPECT_DOUBLE_EQ(scores.traversable.precision(), 0.75);
            EXPECT_DOUBLE_EQ(scores.traversable.recall(), 0.6);
            // non-traversable labels at (0,2) ok, (1,0) ok, (2,1) ok, (2,2) wrong.
            EXPECT_EQ(scores.non_traversable.labelled, 4u);
            EXPECT_EQ(scores.non_traversable.correct, 3u);
            EXPECT_EQ(scores.non_traversable.truth, 5u);  // (0,1) (0,2) (1,0) (1,2) (2,1)
            EXPECT_DOUBLE_EQ(scores.non_traversable.precision(), 0.75);
            EXPECT_DOUBLE_EQ(scores.non_traversable.recall(), 0.6);
            EXPECT_EQ(scores.scored_cells, 10u);
            EXPECT_EQ(scores.unscored_labelled, 1u);
            EXPECT_NE(scores.summary().find("traversable: precision 0.750 (4 labelled, 3 correct), recall 0.600"),
                      std::string::npos)
                << scores.summary();
        }

        TEST(LabelPrecision, EmptySetsAreDefined)
        {
            // Nothing labelled: no label was wrong, precision 1 (check `labelled`); no truth: recall 1.
            const LabelScores nothing = scoreLabels(image({{U, U}, {U, U}}), image({{T, N}, {T, U}}));
            EXPECT_EQ(nothing.traversable.labelled, 0u);
            EXPECT_DOUBLE_EQ(nothing.traversable.precision(), 1.0);
            EXPECT_DOUBLE_EQ(nothing.traversable.recall(), 0.0);
            EXPECT_DOUBLE_EQ(nothing.non_traversable.precision(), 1.0);
            const LabelScores no_truth = scoreLabels(image({{T, N}}), image({{U, U}}));
            EXPECT_EQ(no_truth.scored_cells, 0u);
            EXPECT_EQ(no_truth.unscored_labelled, 2u);
            EXPECT_DOUBLE_EQ(no_truth.traversable.recall(), 1.0);
            EXPECT_DOUBLE_EQ(no_truth.non_traversable.precision(), 1.0);
            EXPECT_DOUBLE_EQ(ClassScore().precision(), 1.0);
            EXPECT_DOUBLE_EQ(ClassScore().recall(), 1.0);
        }

        TEST(LabelPrecision, ScoresAddUp)
        {
            LabelScores total = scoreLabels(image({{T, N}}), image({{T, T}}));
            total += scoreLabels(image({{N, T}}), image({{N, N}}));
            EXPECT_EQ(total.traversable.labelled, 2u);
            EXPECT_EQ(total.traversable.correct, 1u);
            EXPECT_EQ(total.non_traversable.labelled, 2u);
            EXPECT_EQ(total.non_traversable.correct, 1u);
            EXPECT_EQ(total.scored_cells, 4u);
        }

        TEST(LabelPrecision, RejectsMismatchedOrInvalidImages)
        {
            EXPECT_THROW(scoreLabels(cv::Mat(2, 2, CV_8UC1, cv::Scalar(T)), cv::Mat(2, 3, CV_8UC1, cv::Scalar(T))),
                         InputError);
            EXPECT_THROW(scoreLabels(cv::Mat(2, 2, CV_8UC3), cv::Mat(2, 2, CV_8UC3)), InputError);
            EXPECT_THROW(scoreLabels(cv::Mat(), cv::Mat()), InputError);
            try
            {
                scoreLabels(image({{T, 7}}), image({{T, T}}));
                FAIL() << "expected an InputError";
            }
            catch (const InputError &error)
            {
                EXPECT_NE(std::string(error.what()).find("labels: cell (0, 1) has value 7"), std::string::npos)
                    << error.what();
            }
        }

        drive::PointLabelSpec rellisMapping()
        {
            drive::PointLabelSpec mapping;
            mapping.traversable = {1, 3, 10, 23, 33};
            mapping.non_traversable = {4, 5, 8, 9, 17, 18, 27, 34, 19};
            return mapping;
        }

        TEST(PointTruth, MajorityOfMappedClassesDecides)
        {
            const LabelGrid grid(4, 1.0);  // cells 1 m, x in (-2, 2]
            std::vector<Eigen::Vector3f> points;
            std::vector<std::uint16_t> ids;
            const auto add = [&](float x, float y, std::uint16_t id, int count) {
                for (int i = 0; i < count; ++i)
                {
                    points.emplace_back(x, y, 0.0f);
                    ids.push_back(id);
                }
            };
            add(1.5f, 1.5f, 4, 3);   // cell (0, 0): 3 tree, 2 grass -> non-traversable
            add(1.5f, 1.5f, 3, 2);
            add(1.5f, 0.5f, 3, 3);   // cell (0, 1): 3 grass, 1 tree, 20 void -> traversable
            add(1.5f, 0.5f, 4, 1);
            add(1.5f, 0.5f, 0, 20);
            add(0.5f, 1.5f, 4, 2);   // cell (1, 0): only 2 mapped points -> unknown
            add(0.5f, 1.5f, 7, 9);
            add(0.5f, 0.5f, 19, 2);  // cell (1, 1): a tie -> unknown
            add(0.5f, 0.5f, 23, 2);
            add(std::numeric_limits<float>::quiet_NaN(), 0.0f, 4, 5);  // skipped
            add(9.0f, 0.0f, 4, 5);                                      // off the grid
            const cv::Mat truth = groundTruthFromPointLabels(points, ids, rellisMapping(), PointTruthOptions(), grid);
            EXPECT_EQ(truth.at<std::uint8_t>(0, 0), N);
            EXPECT_EQ(truth.at<std::uint8_t>(0, 1), T);
            EXPECT_EQ(truth.at<std::uint8_t>(1, 0), U);
            EXPECT_EQ(truth.at<std::uint8_t>(1, 1), U);
            EXPECT_EQ(truth.at<std::uint8_t>(3, 3), U);  // no points

            PointTruthOptions strict;
            strict.majority = 0.7;  // 3 of 5 is not enough any more
            EXPECT_EQ(groundTruthFromPointLabels(points, ids, rellisMapping(), strict, grid).at<std::uint8_t>(0, 0), U);
        }

        TEST(PointTruth, RejectsBadInput)
        {
            EXPECT_THROW(groundTruthFromPointLabels({Eigen::Vector3f::Zero()}, {}, rellisMapping()), InputError);
            PointTruthOptions options;
            options.majority = 0.4;
            EXPECT_NE(options.validate().find("majority"), std::string::npos);
            EXPECT_THROW(groundTruthFromPointLabels({}, {}, rellisMapping(), options), InputError);
            options = PointTruthOptions();
            options.min_points = 0;
            EXPECT_NE(options.validate().find("min_points"), std::string::npos);
        }
    }  // namespace
}  // namespace trav::labels
