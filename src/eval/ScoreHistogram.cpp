#include "trav/eval/ScoreHistogram.h"

#include "trav/core/Error.h"
#include "trav/eval/PredictionImage.h"

#include <sstream>

namespace trav::eval
{
    namespace
    {
        std::string describe(const cv::Mat &image)
        {
            std::ostringstream text;
            text << image.cols << " x " << image.rows << " (type " << image.type() << ")";
            return text.str();
        }
    }  // namespace

    void ScoreHistogram::add(std::uint8_t code, bool traversable, std::uint64_t count)
    {
        if (code == kUnobservedCode)
            throw InputError("prediction code 255 (unobserved) cannot be scored");
        (traversable ? positives_ : negatives_)[code] += count;
    }

    ScoreHistogram::FrameCounts ScoreHistogram::addFrame(const cv::Mat &ground_truth, const cv::Mat &prediction)
    {
        if (ground_truth.type() != CV_8UC1 || prediction.type() != CV_8UC1)
            throw InputError("ground truth and prediction must be 8-bit single-channel images");
        if (ground_truth.size() != prediction.size())
            throw InputError("ground truth is " + describe(ground_truth) + " but the prediction is " +
                             describe(prediction));
        // Counted into a local histogram first: a bad cell leaves this histogram unchanged.
        ScoreHistogram frame;
        FrameCounts counts;
        for (int row = 0; row < ground_truth.rows; ++row)
        {
            const std::uint8_t *gt = ground_truth.ptr<std::uint8_t>(row);
            const std::uint8_t *code = prediction.ptr<std::uint8_t>(row);
            for (int col = 0; col < ground_truth.cols; ++col)
            {
                if (gt[col] == kGtUnknown)
                    continue;
                if (gt[col] != kGtTraversable && gt[col] != kGtNonTraversable)
                    throw InputError("ground truth value " + std::to_string(gt[col]) + " at row " + std::to_string(row) +
                                     ", column " + std::to_string(col) + " is not 0, 128 or 255");
                ++counts.labelled;
                if (code[col] == kUnobservedCode)
                    continue;
                ++counts.scored;
                ++(gt[col] == kGtTraversable ? frame.positives_ : frame.negatives_)[code[col]];
            }
        }
        merge(frame);
        return counts;
    }

    void ScoreHistogram::merge(const ScoreHistogram &other)
    {
        for (std::size_t v = 0; v < positives_.size(); ++v)
        {
            positives_[v] += other.positives_[v];
            negatives_[v] += other.negatives_[v];
        }
    }

    std::uint64_t ScoreHistogram::total() const
    {
        std::uint64_t total = 0;
        for (std::size_t v = 0; v < positives_.size(); ++v)
            total += positives_[v] + negatives_[v];
        return total;
    }

    std::vector<ScoreGroup> ScoreHistogram::groups() const
    {
        std::vector<ScoreGroup> groups;
        for (int v = static_cast<int>(positives_.size()) - 1; v >= 0; --v)
            if (positives_[v] + negatives_[v] > 0)
                groups.push_back(ScoreGroup{static_cast<double>(v) / 254.0, positives_[v], negatives_[v]});
        return groups;
    }

    BinaryMetrics ScoreHistogram::metrics() const
    {
        return metricsFromGroups(groups());
    }
}  // namespace trav::eval
