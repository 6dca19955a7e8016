#include "trav/eval/BinaryMetrics.h"

#include "trav/core/Error.h"

#include <algorithm>
#include <cmath>
#include <numeric>

namespace trav::eval
{
    namespace
    {
        constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

        double ratio(std::uint64_t numerator, std::uint64_t denominator)
        {
            return denominator == 0 ? kNaN : static_cast<double>(numerator) / static_cast<double>(denominator);
        }

        void requireDecreasing(const std::vector<ScoreGroup> &groups)
        {
            for (std::size_t i = 0; i < groups.size(); ++i)
            {
                if (!std::isfinite(groups[i].score))
                    throw InputError("score group " + std::to_string(i) + ": score is not finite");
                if (i > 0 && !(groups[i].score < groups[i - 1].score))
                    throw InputError("score group " + std::to_string(i) + ": scores must be strictly decreasing");
            }
        }
    }  // namespace

    std::vector<std::string> BinaryMetrics::notes() const
    {
        std::vector<std::string> notes;
        if (positives == 0 && negatives == 0)
            notes.emplace_back("no scored cells: every metric is undefined (null)");
        else if (positives == 0)
            notes.emplace_back("no traversable cells scored: AUROC, AP, recall and FNR are undefined (null)");
        else if (negatives == 0)
            notes.emplace_back("no non-traversable cells scored: AUROC and FPR are undefined (null)");
        return notes;
    }

    OperatingPoint operatingPointAt(const std::vector<ScoreGroup> &groups, std::size_t j)
    {
        std::uint64_t positives = 0;
        std::uint64_t negatives = 0;
        std::uint64_t tp = 0;
        std::uint64_t fp = 0;
        for (std::size_t i = 0; i < groups.size(); ++i)
        {
            positives += groups[i].positives;
            negatives += groups[i].negatives;
            if (i <= j)
            {
                tp += groups[i].positives;
                fp += groups[i].negatives;
            }
        }
        OperatingPoint point;
        point.threshold = j < groups.size() ? groups[j].score : kNaN;
        point.true_positives = tp;
        point.false_positives = fp;
        point.false_negatives = positives - tp;
        point.true_negatives = negatives - fp;
        point.f1 = ratio(2 * tp, 2 * tp + fp + point.false_negatives);
        point.precision = ratio(tp, tp + fp);
        point.recall = ratio(tp, positives);
        point.fpr = ratio(fp, negatives);
        point.fnr = ratio(point.false_negatives, positives);
        return point;
    }

    BinaryMetrics metricsFromGroups(const std::vector<ScoreGroup> &all_groups)
    {
        requireDecreasing(all_groups);
        std::vector<ScoreGroup> groups;
        groups.reserve(all_groups.size());
        for (const ScoreGroup &group : all_groups)
            if (group.positives + group.negatives > 0)
                groups.push_back(group);

        BinaryMetrics metrics;
        for (const ScoreGroup &group : groups)
        {
            metrics.positives += group.positives;
            metrics.negatives += group.negatives;
        }
        const std::uint64_t p = metrics.positives;
        const std::uint64_t n = metrics.negatives;

        metrics.roc.push_back(RocPoint{});
        metrics.pr.push_back(PrPoint{});
        // Mann-Whitney with ties 1/2: sum over groups of N_j (TP_{j-1} + P_j / 2), in exact integers
        // (2 TP_{j-1} + P_j) N_j, summed in long double.
        long double mann_whitney_twice = 0.0L;
        long double ap = 0.0L;
        std::uint64_t tp = 0;
        std::uint64_t fp = 0;
        std::size_t best = 0;
        double best_f1 = -1.0;
        for (std::size_t j = 0; j < groups.size(); ++j)
        {
            const ScoreGroup &group = groups[j];
            mann_whitney_twice += static_cast<long double>(2 * tp + group.positives) *
                                  static_cast<long double>(group.negatives);
            tp += group.positives;
            fp += group.negatives;
            const double precision = static_cast<double>(tp) / static_cast<double>(tp + fp);
            if (p > 0)
                ap += static_cast<long double>(group.positives) / static_cast<long double>(p) * precision;
            metrics.roc.push_back(RocPoint{group.score, ratio(fp, n), ratio(tp, p)});
            metrics.pr.push_back(PrPoint{group.score, ratio(tp, p), precision});
            // F1 = 2 TP / (2 TP + FP + FN) = 2 TP / (TP + FP + P); the first (highest) threshold wins ties.
            const double f1 = static_cast<double>(2 * tp) / static_cast<double>(tp + fp + p);
            if (f1 > best_f1)
            {
                best_f1 = f1;
                best = j;
            }
        }
        if (p > 0 && n > 0)
            metrics.auroc = static_cast<double>(mann_whitney_twice / (2.0L * static_cast<long double>(p) *
                                                                      static_cast<long double>(n)));
        if (p > 0)
            metrics.average_precision = static_cast<double>(ap);
        if (!groups.empty())
            metrics.best_f1 = operatingPointAt(groups, best);
        return metrics;
    }

    std::vector<ScoreGroup> sortIntoGroups(const std::vector<float> &scores, const std::vector<std::uint8_t> &traversable)
    {
        if (scores.size() != traversable.size())
            throw InputError("scores and labels differ in size: " + std::to_string(scores.size()) + " scores, " +
                             std::to_string(traversable.size()) + " labels");
        for (std::size_t i = 0; i < scores.size(); ++i)
            if (!std::isfinite(scores[i]))
                throw InputError("score " + std::to_string(i) + " is not finite");
        std::vector<std::size_t> order(scores.size());
        std::iota(order.begin(), order.end(), std::size_t{0});
        std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return scores[a] > scores[b]; });
        std::vector<ScoreGroup> groups;
        for (const std::size_t i : order)
        {
            const double score = scores[i];
            if (groups.empty() || groups.back().score != score)
                groups.push_back(ScoreGroup{score, 0, 0});
            if (traversable[i] != 0)
                ++groups.back().positives;
            else
                ++groups.back().negatives;
        }
        return groups;
    }

    BinaryMetrics scoreBinary(const std::vector<float> &scores, const std::vector<std::uint8_t> &traversable)
    {
        return metricsFromGroups(sortIntoGroups(scores, traversable));
    }
}  // namespace trav::eval
