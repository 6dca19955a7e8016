#pragma once
/// \file
/// \brief (private) The local ground under each BEV cell from the cells' floors (BevRasteriser documents it).

#include <opencv2/core.hpp>

namespace trav::bev::detail
{
    /// \brief Floor value of a cell without points: above anything real, so erosion ignores it.
    constexpr float kNoFloor = 1e9f;

    /// \brief The ground z [m] of every cell (CV_32F) from `floor` (CV_32F, kNoFloor where unobserved):
    /// the mean floor of the window's ground candidates (cells within `band` [m] of the window's lowest
    /// floor); the lowest floor where the window has no candidate; kNoFloor where the window has no floor.
    /// \param window odd side of the square window [cells]
    cv::Mat estimateGround(const cv::Mat &floor, int window, float band);
}  // namespace trav::bev::detail
