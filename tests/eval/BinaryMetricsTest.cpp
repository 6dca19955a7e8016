// Binary scoring against hand-computed values: AUROC (Mann-Whitney, ties 1/2), AP (step-wise, as
// scikit-learn), the F1-maximising threshold and its rates, degenerate inputs.
#include "trav/core/Error.h"
#include "trav/eval/BinaryMetrics.h"

#include <gtest/gtest.h>

#include <cmath>

namespace trav::eval
{
    namespace
    {
        constexpr double kTol = 1e-12;

        // Scores and labels (1 = traversable = positive):
        //   0.9 P, 0.8 N, 0.7 P, 0.7 N (a tie), 0.3 P, 0.1 N      P = 3, N = 3
        // Groups (decreasing): 0.9 (1,0), 0.8 (0,1), 0.7 (1,1), 0.3 (1,0), 0.1 (0,1).
        // Cumulative TP = 1,1,2,3,3; FP = 0,1,2,2,3.
        // AUROC (Mann-Whitney): pos 0.9 beats 3 negatives -> 3; pos 0.7 ties 0.7 (1/2), beats 0.1 -> 1.5;
        //   pos 0.3 beats 0.1 -> 1. (3 + 1.5 + 1) / 9 = 11/18. Trapezoid over the ROC points
        //   (0,0) (0,1/3) (1/3,1/3) (2/3,2/3) (2/3,1) (1,1): 1/9 + 1/6 + 1/3 = 11/18. Same.
        // AP = sum (R_j - R_{j-1}) P_j: precisions 1, 1/2, 2/4, 3/5, 3/6; recall steps 1/3 at j = 1, 3, 4:
        //   1/3 (1 + 1/2 + 3/5) = 0.7.
        // F1_j = 2 TP / (2 TP + FP + FN): 2/4, 2/5, 4/7, 6/8, 6/9 -> best j = 4 (tau* = 0.3): F1 0.75,
        //   precision 3/5, recall 1, FPR 2/3, FNR 0; TP 3, FP 2, TN 1, FN 0.
        TEST(BinaryMetricsTest, HandComputedExampleWithATie)
        {
            const std::vector<float> scores{0.9F, 0.8F, 0.7F, 0.7F, 0.3F, 0.1F};
            const std::vector<std::uint8_t> labels{1, 0, 1, 0, 1, 0};
            const BinaryMetrics m = scoreBinary(scores, labels);
            EXPECT_EQ(m.positives, 3U);
            EXPECT_EQ(m.negatives, 3U);
            EXPECT_NEAR(m.auroc, 11.0 / 18.0, kTol);
            EXPECT_NEAR(m.average_precision, 0.7, kTol);
            EXPECT_NEAR(m.best_f1.threshold, 0.3, 1e-7);
            EXPECT_NEAR(m.best_f1.f1, 0.75, kTol);
            EXPECT_NEAR(m.best_f1.precision, 0.6, kTol);
            EXPECT_NEAR(m.best_f1.recall, 1.0, kTol);
            EXPECT_NEAR(m.best_f1.fpr, 2.0 / 3.0, kTol);
            EXPECT_NEAR(m.best_f1.fnr, 0.0, kTol);
            EXPECT_EQ(m.best_f1.true_positives, 3U);
            EXPECT_EQ(m.best_f1.false_positives, 2U);
            EXPECT_EQ(m.best_f1.true_negatives, 1U);
            EXPECT_EQ(m.best_f1.false_negatives, 0U);
            ASSERT_EQ(m.roc.size(), 6U);  // (0,0) + 5 groups
            EXPECT_TRUE(std::isinf(m.roc[0].threshold));
            EXPECT_NEAR(m.roc[3].fpr, 2.0 / 3.0, kTol);  // after the tied group 0.7
            EXPECT_NEAR(m.roc[3].tpr, 2.0 / 3.0, kTol);
            ASSERT_EQ(m.pr.size(), 6U);
            EXPECT_EQ(m.pr[0].recall, 0.0);
            EXPECT_EQ(m.pr[0].precision, 1.0);
            EXPECT_NEAR(m.pr[2].precision, 0.5, kTol);
            EXPECT_TRUE(m.notes().empty());
        }

        // A tied group of one positive and one negative contributes 1/2: scores {0.5 P, 0.5 N} -> AUROC 0.5.
        // With an extra positive above and negative below: 0.9 P, 0.5 P, 0.5 N, 0.1 N: pairs (4):
        //   0.9 beats both -> 2; 0.5 P ties 0.5 N (1/2), beats 0.1 -> 1.5; AUROC = 3.5 / 4 = 0.875.
        //   AP: groups 0.9 (1,0), 0.5 (1,1), 0.1 (0,1): precisions 1, 2/3; recall steps 1/2, 1/2 -> 5/6.
        TEST(BinaryMetricsTest, TiedGroupCountsHalf)
        {
            EXPECT_NEAR(scoreBinary({0.5F, 0.5F}, {1, 0}).auroc, 0.5, kTol);
            const BinaryMetrics m = scoreBinary({0.9F, 0.5F, 0.5F, 0.1F}, {1, 1, 0, 0});
            EXPECT_NEAR(m.auroc, 0.875, kTol);
            EXPECT_NEAR(m.average_precision, 5.0 / 6.0, kTol);
            // F1: j=1: 2/(2+0+1) = 2/3; j=2: 4/(4+1+0) = 0.8; j=3: 4/6. Best tau* = 0.5.
            EXPECT_NEAR(m.best_f1.threshold, 0.5, 1e-7);
            EXPECT_NEAR(m.best_f1.f1, 0.8, kTol);
        }

        // Every score equal: one group (P, N) -> ROC (0,0)-(1,1): AUROC 0.5; AP = P / (P + N);
        // tau* = that score, predicting everything traversable: F1 = 2P / (2P + N), recall 1, FPR 1.
        TEST(BinaryMetricsTest, AllScoresEqual)
        {
            const BinaryMetrics m = scoreBinary({0.4F, 0.4F, 0.4F, 0.4F, 0.4F}, {1, 0, 1, 1, 0});
            EXPECT_NEAR(m.auroc, 0.5, kTol);
            EXPECT_NEAR(m.average_precision, 0.6, kTol);
            EXPECT_NEAR(m.best_f1.threshold, 0.4, 1e-7);
            EXPECT_NEAR(m.best_f1.f1, 6.0 / 8.0, kTol);
            EXPECT_NEAR(m.best_f1.recall, 1.0, kTol);
            EXPECT_NEAR(m.best_f1.fpr, 1.0, kTol);
            EXPECT_EQ(m.roc.size(), 2U);
        }

        TEST(BinaryMetricsTest, PerfectRanking)
        {
            const BinaryMetrics m = scoreBinary({0.9F, 0.8F, 0.2F, 0.1F}, {1, 1, 0, 0});
            EXPECT_NEAR(m.auroc, 1.0, kTol);
            EXPECT_NEAR(m.average_precision, 1.0, kTol);
            EXPECT_NEAR(m.best_f1.f1, 1.0, kTol);
            EXPECT_NEAR(m.best_f1.threshold, 0.8, 1e-7);
            EXPECT_NEAR(m.best_f1.fpr, 0.0, kTol);
            EXPECT_NEAR(m.best_f1.fnr, 0.0, kTol);
        }

        // Inverted: positives 0.1, 0.2 below negatives 0.8, 0.9. AUROC 0.
        // Groups 0.9 N, 0.8 N, 0.2 P, 0.1 P: precision at the positive steps 1/3, 2/4:
        //   AP = 1/2 * 1/3 + 1/2 * 1/2 = 5/12.
        // F1: j=1,2: 0; j=3: 2/(2+2+1) = 0.4; j=4: 4/(4+2) = 2/3 -> tau* = 0.1.
        TEST(BinaryMetricsTest, InvertedRanking)
        {
            const BinaryMetrics m = scoreBinary({0.1F, 0.2F, 0.8F, 0.9F}, {1, 1, 0, 0});
            EXPECT_NEAR(m.auroc, 0.0, kTol);
            EXPECT_NEAR(m.average_precision, 5.0 / 12.0, kTol);
            EXPECT_NEAR(m.best_f1.f1, 2.0 / 3.0, kTol);
            EXPECT_NEAR(m.best_f1.threshold, 0.1, 1e-7);
        }

        TEST(BinaryMetricsTest, OnlyPositivesLeaveAurocUndefined)
        {
            const BinaryMetrics m = scoreBinary({0.9F, 0.3F}, {1, 1});
            EXPECT_TRUE(std::isnan(m.auroc));
            EXPECT_NEAR(m.average_precision, 1.0, kTol);  // precision is 1 at every step
            EXPECT_TRUE(std::isnan(m.best_f1.fpr));
            EXPECT_NEAR(m.best_f1.recall, 1.0, kTol);
            EXPECT_NEAR(m.best_f1.threshold, 0.3, 1e-7);
            ASSERT_EQ(m.notes().size(), 1U);
            EXPECT_NE(m.notes()[0].find("AUROC"), std::string::npos);
        }

        TEST(BinaryMetricsTest, OnlyNegativesLeaveAurocApAndRecallUndefined)
        {
            const BinaryMetrics m = scoreBinary({0.9F, 0.3F}, {0, 0});
            EXPECT_TRUE(std::isnan(m.auroc));
            EXPECT_TRUE(std::isnan(m.average_precision));
            EXPECT_TRUE(std::isnan(m.best_f1.recall));
            EXPECT_TRUE(std::isnan(m.best_f1.fnr));
            EXPECT_NEAR(m.best_f1.f1, 0.0, kTol);
            EXPECT_NEAR(m.best_f1.threshold, 0.9, 1e-7);  // equal F1 everywhere: highest threshold
            EXPECT_EQ(m.notes().size(), 1U);
        }

        TEST(BinaryMetricsTest, NoSamplesIsAllUndefined)
        {
            const BinaryMetrics m = scoreBinary({}, {});
            EXPECT_TRUE(std::isnan(m.auroc));
            EXPECT_TRUE(std::isnan(m.average_precision));
            EXPECT_TRUE(std::isnan(m.best_f1.threshold));
            EXPECT_TRUE(std::isnan(m.best_f1.f1));
            EXPECT_EQ(m.roc.size(), 1U);
            EXPECT_EQ(m.notes().size(), 1U);
        }

        TEST(BinaryMetricsTest, BadInputsThrow)
        {
            EXPECT_THROW(scoreBinary({0.5F}, {1, 0}), InputError);
            EXPECT_THROW(scoreBinary({std::nanf("")}, {1}), InputError);
            EXPECT_THROW(metricsFromGroups({{0.2, 1, 0}, {0.5, 0, 1}}), InputError);
        }
    }  // namespace
}  // namespace trav::eval
