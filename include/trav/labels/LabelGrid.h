#pragma once
/// \file
/// \brief The geometry of the label images: the standard BEV of trav-drive/1 (docs/DRIVE_FORMAT.md)
/// or a smaller / coarser square grid with the same conventions.

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include <cstdint>
#include <optional>
#include <string>

namespace trav::labels
{
    /// \brief Label value of a traversable cell (as in gt/).
    constexpr std::uint8_t kLabelTraversable = 255;
    /// \brief Label value of a non-traversable cell (as in gt/).
    constexpr std::uint8_t kLabelNonTraversable = 0;
    /// \brief Label value of an unlabelled cell (as gt/'s "unknown").
    constexpr std::uint8_t kLabelUnlabelled = 128;

    /// \brief A cell of a label image: `row` and `col` as in a cv::Mat.
    struct BevCell
    {
        int row = 0;
        int col = 0;
    };

    /// \brief A square, vehicle-centred grid in the vehicle frame (x forward, y left), image up = forward.
    ///
    /// With n = cells() and s = resolution(): row r grows backwards (-x), column c to the right (-y), and
    /// cell (r, c) covers x in ((n/2 - r - 1) s, (n/2 - r) s], y in ((n/2 - c - 1) s, (n/2 - c) s]; its centre
    /// is x = (n/2 - r - 0.5) s, y = (n/2 - c - 0.5) s. For the default (n = 300, s = 0.2 m) that is exactly
    /// the standard BEV of trav-drive/1. In continuous cell coordinates u = n/2 - x / s (rows) and
    /// v = n/2 - y / s (columns), cell (r, c) is the unit square [r, r + 1) x [c, c + 1).
    class LabelGrid
    {
    public:
        /// \brief The standard BEV: 300 x 300 cells of 0.2 m.
        LabelGrid() = default;
        /// \param cells cells per side, > 0 \param resolution cell edge [m], finite and > 0
        /// \throws InputError naming the bad value.
        LabelGrid(int cells, double resolution);

        /// \brief Cells per side.
        int cells() const
        {
            return cells_;
        }
        /// \brief Cell edge [m].
        double resolution() const
        {
            return resolution_;
        }
        /// \brief Half the grid's side [m]: the grid covers |x|, |y| <= halfExtent().
        double halfExtent() const
        {
            return 0.5 * cells_ * resolution_;
        }
        /// \brief True when the cell lies on the grid.
        bool contains(const BevCell &cell) const
        {
            return cell.row >= 0 && cell.col >= 0 && cell.row < cells_ && cell.col < cells_;
        }
        /// \brief Continuous cell coordinates (u = row, v = column) of a vehicle-frame point (x, y) [m].
        Eigen::Vector2d cellCoordinates(double x, double y) const;
        /// \brief The cell containing the vehicle-frame point (x, y) [m]; std::nullopt when it is off the grid
        /// or not finite.
        std::optional<BevCell> cellOf(double x, double y) const;
        /// \brief The vehicle-frame (x, y) [m] of a cell's centre (defined on and off the grid).
        Eigen::Vector2d cellCentre(const BevCell &cell) const;

        /// \brief A cells() x cells() CV_8UC1 image filled with `value`.
        cv::Mat makeImage(std::uint8_t value) const;
        /// \brief Empty when `image` is a cells() x cells() CV_8UC1 image, else what is wrong, e.g.
        /// "observed mask: must be 300 x 300 CV_8UC1, got 200 x 300 CV_8UC3".
        std::string checkImage(const cv::Mat &image, const std::string &what) const;
        /// \brief checkImage() as an InputError. \throws InputError when the image does not fit the grid.
        void requireImage(const cv::Mat &image, const std::string &what) const;

    private:
        int cells_ = 300;
        double resolution_ = 0.2;
    };
}  // namespace trav::labels
