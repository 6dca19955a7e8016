#pragma once
/// \file
/// \brief Calibration of a traversability score against ground truth: the reliability diagram (per score bin,
/// the fraction of cells that are truly traversable) and the expected / maximum calibration error. A
/// calibrated T reads as a probability: of the cells scored 0.7, 70 % are traversable.

#include "trav/eval/ScoreHistogram.h"

#include <opencv2/core.hpp>

#include <cstdint>
#include <string>
#include <vector>

namespace trav::eval
{
    /// \brief One bin of the diagram: the scores in [lower, upper) (the last bin includes 1).
    struct ReliabilityBin
    {
        double lower = 0.0;
        double upper = 0.0;
        std::uint64_t samples = 0;           ///< scored cells in the bin
        double mean_score = 0.0;             ///< their mean score (NaN when empty)
        double traversable_fraction = 0.0;   ///< of them, truly traversable (NaN when empty)
    };

    /// \brief The diagram and its summary numbers.
    struct Reliability
    {
        std::vector<ReliabilityBin> bins;
        std::uint64_t samples = 0;
        /// \brief sum over bins of samples / total x |traversable_fraction - mean_score| (ECE; 0 = calibrated;
        /// NaN without samples).
        double expected_calibration_error = 0.0;
        /// \brief max over non-empty bins of |traversable_fraction - mean_score| (MCE).
        double max_calibration_error = 0.0;
    };

    /// \brief The diagram of a histogram's scores (code / 254) in `bins` equal-width bins over [0, 1].
    /// \throws InputError unless 1 <= bins <= 255.
    Reliability reliabilityOf(const ScoreHistogram &histogram, int bins = 10);

    /// \brief The diagram as a picture: observed traversable fraction per bin (bars) against the diagonal of
    /// perfect calibration, the bins' sample shares beneath, ECE / MCE in the legend.
    cv::Mat drawReliability(const Reliability &reliability, const std::string &title);
}  // namespace trav::eval
