#pragma once
/// \file
/// \brief A 255-bin histogram of 8-bit predictions (0..254 = round(254 p)) by ground-truth class: the
/// exact, O(1)-memory way to score millions of cells over a drive.

#include "trav/eval/BinaryMetrics.h"

#include <opencv2/core.hpp>

#include <array>
#include <cstdint>
#include <vector>

namespace trav::eval
{
    /// \brief Counts traversable / non-traversable samples per prediction code 0..254; its metrics are exact
    /// for quantised scores (score of code v = v / 254) and equal scoreBinary() on the same samples.
    class ScoreHistogram
    {
    public:
        /// \brief What one frame added.
        struct FrameCounts
        {
            std::uint64_t labelled = 0;  ///< cells with ground truth 0 or 255
            std::uint64_t scored = 0;    ///< of these, cells with a prediction (not 255)
        };

        /// \brief Adds `count` samples: prediction code `code` (0..254) of cells whose class is `traversable`.
        /// \throws InputError when `code` > 254.
        void add(std::uint8_t code, bool traversable, std::uint64_t count = 1);

        /// \brief Adds every cell of a frame where the ground truth is 0 or 255 and the prediction is not
        /// 255. Both images CV_8UC1 of the same size; ground truth values 0, 128, 255 only.
        /// \throws InputError on a type or size mismatch, or another ground-truth value (naming the cell);
        /// the histogram is then unchanged.
        FrameCounts addFrame(const cv::Mat &ground_truth, const cv::Mat &prediction);

        /// \brief Adds another histogram's counts.
        void merge(const ScoreHistogram &other);

        /// \brief Traversable / non-traversable samples with prediction `code` (0..254; std::out_of_range for 255).
        std::uint64_t positives(std::uint8_t code) const
        {
            return positives_.at(code);
        }
        std::uint64_t negatives(std::uint8_t code) const
        {
            return negatives_.at(code);
        }
        std::uint64_t total() const;

        /// \brief The non-empty bins as groups, score = code / 254, decreasing.
        std::vector<ScoreGroup> groups() const;
        /// \brief metricsFromGroups(groups()).
        BinaryMetrics metrics() const;

    private:
        std::array<std::uint64_t, 255> positives_{};
        std::array<std::uint64_t, 255> negatives_{};
    };
}  // namespace trav::eval
