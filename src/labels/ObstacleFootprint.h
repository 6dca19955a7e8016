#pragma once
/// \file
/// \brief Where confirmed obstacle returns become labelled cells (ObstacleOptions: the interior and surface
/// rules), so that labelled cell centres lie inside obstacles.

#include "trav/labels/LabelGrid.h"
#include "trav/labels/ObstacleDetector.h"

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include <vector>

namespace trav::labels::detail
{
    /// \brief The feet of a scan's confirmed returns, grouped by cell.
    struct ConfirmedFeet
    {
        std::vector<Eigen::Vector2f> feet;  ///< vehicle frame (x, y) [m]
        std::vector<int> cells;             ///< the cell of each foot (row-major index)
        std::vector<bool> confirmed;        ///< per cell of the grid
    };

    /// \brief The labelled cells: grid-sized CV_8UC1, 255 where a rule labels the cell.
    cv::Mat placeObstacleLabels(const ConfirmedFeet &confirmed, const Eigen::Vector2d &sensor_xy,
                                const ObstacleOptions &options, const LabelGrid &grid);
}  // namespace trav::labels::detail
