#pragma once
/// \file
/// \brief A calibration of traversability scores: the monotone (isotonic) map from a score T to the
/// probability of being traversable, fitted by pool-adjacent-violators on labelled cells. trav fits it on the
/// self-supervised labels only (wheel tracks traversable, sure obstacles not; `trav calibrate`), never on
/// ground truth; the ground truth then shows whether it helped (`trav eval`'s reliability diagram).

#include "trav/eval/ScoreHistogram.h"

#include <array>
#include <cstdint>
#include <string>

namespace trav::eval
{
    constexpr const char *kCalibrationFormat = "trav-calibration/1";  ///< calibration.json's `format`

    /// \brief Calibrated traversability per 8-bit prediction code (score T -> code round(254 T)).
    struct IsotonicCalibration
    {
        /// \brief P(traversable | code) for codes 0..254, non-decreasing in the code.
        std::array<float, 255> probability{};
        std::uint64_t positives = 0;  ///< traversable labelled cells it was fitted on
        std::uint64_t negatives = 0;  ///< non-traversable labelled cells it was fitted on

        /// \brief The calibrated value of a score T in [0, 1] (clamped; NaN stays NaN).
        float operator()(float traversability) const;
    };

    /// \brief Fits the isotonic map to the histogram's cells (pool-adjacent-violators, weighted by the cells
    /// per code); a code without cells takes the value of the next code with cells above it (above the
    /// last one, the highest fitted value), which keeps the map monotone. \throws InputError unless there are both traversable and
    /// non-traversable cells.
    IsotonicCalibration fitIsotonicCalibration(const ScoreHistogram &labelled);

    /// \brief The histogram with every code moved to its calibrated code round(254 p(code)).
    ScoreHistogram applyCalibration(const IsotonicCalibration &calibration, const ScoreHistogram &histogram);

    /// \brief calibration.json: `format`, `fitted_on` (a free text, e.g. the label source), positives,
    /// negatives, `probability` (255 numbers).
    std::string calibrationJson(const IsotonicCalibration &calibration, const std::string &fitted_on);

    /// \brief Reads calibration.json. \throws InputError naming the file and the field when it is missing,
    /// malformed, of another format, has other than 255 values, values outside [0, 1] or a decreasing map.
    IsotonicCalibration loadCalibration(const std::string &path);
}  // namespace trav::eval
