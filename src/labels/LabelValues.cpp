#include "LabelValues.h"

#include "trav/labels/LabelGrid.h"

namespace trav::labels::detail
{
    std::string firstInvalidLabel(const cv::Mat &image)
    {
        for (int row = 0; row < image.rows; ++row)
        {
            const auto *cells = image.ptr<std::uint8_t>(row);
            for (int col = 0; col < image.cols; ++col)
                if (cells[col] != kLabelTraversable && cells[col] != kLabelNonTraversable &&
                    cells[col] != kLabelUnlabelled)
                    return "cell (" + std::to_string(row) + ", " + std::to_string(col) + ") has value " +
                           std::to_string(cells[col]) + " (allowed: 0, 128, 255)";
        }
        return "";
    }
}  // namespace trav::labels::detail
