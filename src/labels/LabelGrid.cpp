#include "trav/labels/LabelGrid.h"

#include "trav/core/Error.h"

#include <cmath>
#include <sstream>

namespace trav::labels
{
    namespace
    {
        std::string describeImage(const cv::Mat &image)
        {
            if (image.empty())
                return "an empty image";
            std::ostringstream text;
            text << image.rows << " x " << image.cols << " (rows x cols) of type " << cv::typeToString(image.type());
            return text.str();
        }
    }  // namespace

    LabelGrid::LabelGrid(int cells, double resolution) : cells_(cells), resolution_(resolution)
    {
        if (cells <= 0)
            throw InputError("label grid: cells must be > 0, got " + std::to_string(cells));
        if (!std::isfinite(resolution) || resolution <= 0.0)
            throw InputError("label grid: resolution must be a finite number > 0, got " + std::to_string(resolution));
    }

    Eigen::Vector2d LabelGrid::cellCoordinates(double x, double y) const
    {
        const double half = 0.5 * cells_;
        return {half - x / resolution_, half - y / resolution_};
    }

    std::optional<BevCell> LabelGrid::cellOf(double x, double y) const
    {
        const Eigen::Vector2d uv = cellCoordinates(x, y);
        if (!uv.allFinite() || uv.x() < 0.0 || uv.y() < 0.0 || uv.x() >= cells_ || uv.y() >= cells_)
            return std::nullopt;
        const BevCell cell{static_cast<int>(std::floor(uv.x())), static_cast<int>(std::floor(uv.y()))};
        return contains(cell) ? std::optional<BevCell>(cell) : std::nullopt;
    }

    Eigen::Vector2d LabelGrid::cellCentre(const BevCell &cell) const
    {
        const double half = 0.5 * cells_;
        return {(half - cell.row - 0.5) * resolution_, (half - cell.col - 0.5) * resolution_};
    }

    cv::Mat LabelGrid::makeImage(std::uint8_t value) const
    {
        return cv::Mat(cells_, cells_, CV_8UC1, cv::Scalar(value));
    }

    std::string LabelGrid::checkImage(const cv::Mat &image, const std::string &what) const
    {
        if (image.rows == cells_ && image.cols == cells_ && image.type() == CV_8UC1)
            return "";
        return what + ": must be " + std::to_string(cells_) + " x " + std::to_string(cells_) + " CV_8UC1, got " +
               describeImage(image);
    }

    void LabelGrid::requireImage(const cv::Mat &image, const std::string &what) const
    {
        if (std::string problem = checkImage(image, what); !problem.empty())
            throw InputError(problem);
    }
}  // namespace trav::labels
