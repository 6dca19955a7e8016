#pragma once
/// \file
/// \brief Drawing wheel strips into a grid-sized mask, in continuous cell coordinates (u = row, v = column;
/// cell (r, c) is the unit square [r, r + 1) x [c, c + 1)).

#include <Eigen/Core>
#include <opencv2/core.hpp>

namespace trav::labels::detail
{
    /// \brief Distance from `p` to the segment a-b (a point when a == b).
    double distanceToSegment(const Eigen::Vector2d &p, const Eigen::Vector2d &a, const Eigen::Vector2d &b);

    /// \brief True when the segment a-b passes through the inside of cell (row, col) (touching its border
    /// only does not count).
    bool segmentCrossesCell(const Eigen::Vector2d &a, const Eigen::Vector2d &b, int row, int col);

    /// \brief Sets to 255 every cell of the CV_8UC1 `mask` whose centre lies within `half_width` (cells) of
    /// the segment a-b, or that the segment crosses. Cells off the mask are ignored.
    void drawStrip(cv::Mat &mask, const Eigen::Vector2d &a, const Eigen::Vector2d &b, double half_width);
}  // namespace trav::labels::detail
