#pragma once
/// \file
/// \brief (private) A camera's depth buffer at reduced resolution: the nearest depth per cell of
/// cell_px x cell_px pixels, and that minimum spread over the cells `dilation` to the left and right and
/// `dilation` above (smaller v), not below: in an upright camera the cells below a point hold nearer
/// ground, which must not hide the farther ground above it.

#include <cstddef>
#include <vector>

namespace trav::bev::detail
{
    class DepthBuffer
    {
    public:
        /// \brief Cells of `cell_px` pixels (>= 1) over a width x height image; `dilation` cells (>= 0) of
        /// spread in nearestAround().
        DepthBuffer(int width, int height, int cell_px, int dilation);

        /// \brief Forgets every depth (all cells +infinity).
        void clear();

        /// \brief Records a depth [m] at pixel (u, v) in the image's bounds [-0.5, size - 0.5).
        void insert(float u, float v, float depth)
        {
            float &cell = nearest_[cellIndex(u, v)];
            cell = depth < cell ? depth : cell;
        }

        /// \brief Computes the spread minimum; call after the last insert(), before nearestAround().
        void finish();

        /// \brief The nearest depth [m] recorded in the cell of pixel (u, v), the `dilation` cells left and
        /// right of it and the `dilation` rows of cells above.
        float nearestAround(float u, float v) const
        {
            return spread_[cellIndex(u, v)];
        }

        int cellPixels() const
        {
            return cell_px_;
        }

    private:
        std::size_t cellIndex(float u, float v) const
        {
            const int col = clampedCell(u, cols_);
            const int row = clampedCell(v, rows_);
            return static_cast<std::size_t>(row) * static_cast<std::size_t>(cols_) + static_cast<std::size_t>(col);
        }
        int clampedCell(float pixel, int cells) const
        {
            const int cell = static_cast<int>((pixel + 0.5f) * inv_cell_px_);
            return cell < 0 ? 0 : (cell >= cells ? cells - 1 : cell);
        }

        int cell_px_;
        float inv_cell_px_;
        int cols_;
        int rows_;
        int dilation_;
        std::vector<float> nearest_;
        std::vector<float> spread_;
        std::vector<float> row_pass_;  ///< scratch of the separable spread
    };
}  // namespace trav::bev::detail
