#pragma once
/// \file
/// \brief Binary scoring of traversability predictions: AUROC, average precision, ROC and PR curves, and
/// the operating point at the F1-maximising threshold.
///
/// Conventions (the scoring contract of docs/ARCHITECTURE.md):
/// - The positive class is *traversable* (ground truth 255); the score of a cell is its predicted
///   traversability probability p. Non-traversable (ground truth 0) is the negative class.
/// - Threshold rule: a cell is predicted traversable when `score >= tau`.
/// - Tied scores form one group: every curve moves through a tied group in one step, so AUROC is the
///   trapezoid over tied groups (= the Mann-Whitney statistic with ties counted 1/2) and AP is
///   scikit-learn's step-wise `average_precision_score`: AP = sum_j (R_j - R_{j-1}) P_j over the distinct
///   thresholds in decreasing order.
/// - Undefined values are NaN (written as null in JSON): AUROC with one class only; AP and recall / FNR
///   without positives; FPR without negatives; everything threshold-based without any sample.

#include <cstdint>
#include <limits>
#include <string>
#include <vector>

namespace trav::eval
{
    /// \brief All samples that share one score: how many are positive (traversable), how many negative.
    struct ScoreGroup
    {
        double score = 0.0;
        std::uint64_t positives = 0;
        std::uint64_t negatives = 0;
    };

    /// \brief A point of the ROC curve: predicting traversable at `score >= threshold` gives this
    /// false-positive rate and true-positive rate. The first point (0, 0) has threshold +infinity.
    struct RocPoint
    {
        double threshold = std::numeric_limits<double>::infinity();
        double fpr = 0.0;
        double tpr = 0.0;
    };

    /// \brief A point of the precision-recall curve at `score >= threshold`. The first point is
    /// (recall 0, precision 1) at threshold +infinity, as scikit-learn's last point.
    struct PrPoint
    {
        double threshold = std::numeric_limits<double>::infinity();
        double recall = 0.0;
        double precision = 1.0;
    };

    /// \brief The confusion counts and rates of one threshold (traversable when `score >= threshold`).
    struct OperatingPoint
    {
        double threshold = std::numeric_limits<double>::quiet_NaN();
        std::uint64_t true_positives = 0;
        std::uint64_t false_positives = 0;
        std::uint64_t true_negatives = 0;
        std::uint64_t false_negatives = 0;
        double f1 = std::numeric_limits<double>::quiet_NaN();         ///< 2 TP / (2 TP + FP + FN)
        double precision = std::numeric_limits<double>::quiet_NaN();  ///< TP / (TP + FP)
        double recall = std::numeric_limits<double>::quiet_NaN();     ///< TP / P (= TPR)
        double fpr = std::numeric_limits<double>::quiet_NaN();        ///< FP / N
        double fnr = std::numeric_limits<double>::quiet_NaN();        ///< FN / P
    };

    /// \brief The scores of a set of (score, label) samples.
    struct BinaryMetrics
    {
        std::uint64_t positives = 0;  ///< traversable samples (P)
        std::uint64_t negatives = 0;  ///< non-traversable samples (N)
        double auroc = std::numeric_limits<double>::quiet_NaN();              ///< NaN unless P > 0 and N > 0
        double average_precision = std::numeric_limits<double>::quiet_NaN();  ///< NaN unless P > 0
        /// \brief At tau*, the threshold (one of the distinct scores) that maximises F1; among equal F1 the
        /// highest threshold. NaN threshold when there are no samples.
        OperatingPoint best_f1;
        std::vector<RocPoint> roc;  ///< (0, 0), then one point per distinct score, decreasing threshold
        std::vector<PrPoint> pr;    ///< (0, 1), then one point per distinct score, decreasing threshold

        /// \brief Human-readable notes on undefined values (one class only, no samples); empty when all
        /// values are defined.
        std::vector<std::string> notes() const;
    };

    /// \brief The metrics of score groups with distinct scores sorted in strictly decreasing order (what
    /// ScoreHistogram::groups() and sortIntoGroups() produce). Groups with no samples are skipped.
    /// \throws InputError when the scores are not strictly decreasing or not finite.
    BinaryMetrics metricsFromGroups(const std::vector<ScoreGroup> &groups);

    /// \brief The operating point of threshold index `j` of decreasing groups: traversable = groups [0, j].
    OperatingPoint operatingPointAt(const std::vector<ScoreGroup> &groups, std::size_t j);

    /// \brief Sorts (score, label) samples into groups of equal score, decreasing. `traversable[i]` != 0
    /// marks sample i positive. O(n log n).
    /// \throws InputError when the sizes differ or a score is not finite (naming its index).
    std::vector<ScoreGroup> sortIntoGroups(const std::vector<float> &scores, const std::vector<std::uint8_t> &traversable);

    /// \brief metricsFromGroups(sortIntoGroups(scores, traversable)): the general path for float scores.
    BinaryMetrics scoreBinary(const std::vector<float> &scores, const std::vector<std::uint8_t> &traversable);
}  // namespace trav::eval
