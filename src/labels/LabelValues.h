#pragma once
/// \file
/// \brief The check that an image holds label values only (0, 128, 255), shared by scoring and writing.

#include <opencv2/core.hpp>

#include <string>

namespace trav::labels::detail
{
    /// \brief Empty when every cell of the CV_8UC1 `image` is 0, 128 or 255, else the first that is not, e.g.
    /// "cell (3, 7) has value 17 (allowed: 0, 128, 255)".
    std::string firstInvalidLabel(const cv::Mat &image);
}  // namespace trav::labels::detail
