#pragma once
/// \file
/// \brief The prediction and ground-truth images of trav-drive/1 (docs/DRIVE_FORMAT.md):
/// `traversability/<stem>.png` (0..254 = round(254 p), 255 = unobserved) and `gt/<stem>.png`
/// (255 traversable, 0 non-traversable, 128 unknown), 8-bit single channel in the standard BEV.

#include <opencv2/core.hpp>

#include <cstdint>
#include <string>

namespace trav::eval
{
    /// \brief Prediction code of a cell without an observation.
    constexpr std::uint8_t kUnobservedCode = 255;
    /// \brief Ground-truth values.
    constexpr std::uint8_t kGtTraversable = 255;
    constexpr std::uint8_t kGtNonTraversable = 0;
    constexpr std::uint8_t kGtUnknown = 128;
    /// \brief Rows and columns of the standard BEV (0.2 m cells).
    constexpr int kStandardBevCells = 300;

    /// \brief A decoded prediction: probability (CV_32FC1, 0 where unobserved) and observed mask (CV_8UC1,
    /// 255 observed, 0 not).
    struct TraversabilityImage
    {
        cv::Mat probability;
        cv::Mat observed;
    };

    /// \brief Encodes a probability image (CV_32FC1, values in [0, 1] where observed) and an observed mask
    /// (CV_8UC1, non-zero = observed, same size) as prediction codes: round(254 p), 255 where unobserved.
    /// \throws InputError on a type / size mismatch or an observed probability outside [0, 1] or NaN.
    cv::Mat encodeTraversability(const cv::Mat &probability, const cv::Mat &observed);

    /// \brief Decodes prediction codes (CV_8UC1): p = code / 254, unobserved where 255.
    TraversabilityImage decodeTraversability(const cv::Mat &codes);

    /// \brief Writes `traversability/<stem>.png` content atomically: encodeTraversability() as an 8-bit PNG.
    /// \throws InputError as encodeTraversability(), or naming the path when it cannot be written.
    void writeTraversabilityPng(const std::string &path, const cv::Mat &probability, const cv::Mat &observed);

    /// \brief Reads a prediction image's codes: 8-bit, single channel, `cells` x `cells` (any size when
    /// `cells` is 0). \throws InputError naming the path when it is missing, unreadable or of another
    /// type or size.
    cv::Mat readPredictionCodes(const std::string &path, int cells = kStandardBevCells);

    /// \brief readPredictionCodes() + decodeTraversability().
    TraversabilityImage readTraversabilityPng(const std::string &path, int cells = kStandardBevCells);

    /// \brief Reads a ground-truth image: 8-bit, single channel, `cells` x `cells` (any size when 0),
    /// values 0, 128, 255 only. \throws InputError naming the path (and the first bad cell).
    cv::Mat readGroundTruthPng(const std::string &path, int cells = kStandardBevCells);
}  // namespace trav::eval
