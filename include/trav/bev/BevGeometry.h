#pragma once
/// \file
/// \brief The cells of a vehicle-centred bird's-eye view (BEV): image up = vehicle forward (+x), image right
/// = vehicle right (-y), the vehicle frame's origin at the centre of the image.

#include <cmath>
#include <cstddef>

namespace trav::bev
{
    /// \brief A BEV cell: `row` grows backwards (-x), `col` grows to the right (-y). May lie off the grid.
    struct BevCell
    {
        int row = 0;
        int col = 0;
        friend bool operator==(const BevCell &a, const BevCell &b)
        {
            return a.row == b.row && a.col == b.col;
        }
        friend bool operator!=(const BevCell &a, const BevCell &b)
        {
            return !(a == b);
        }
    };

    /// \brief A point of the BEV plane in the vehicle frame [m].
    struct BevPoint
    {
        double x = 0.0;  ///< forward [m]
        double y = 0.0;  ///< left [m]
    };

    /// \brief rows x cols square cells of `resolution` metres, centred on the vehicle frame's origin.
    ///
    /// The centre of cell (r, c) is at x = (rows / 2 - r - 0.5) * resolution, y = (cols / 2 - c - 0.5) *
    /// resolution (vehicle frame, metres). For the standard BEV of trav-drive/1 (300 x 300 cells of 0.2 m)
    /// this is exactly the spec's x = (150 - r - 0.5) * 0.2, y = (150 - c - 0.5) * 0.2, evaluated in the same
    /// order, so the doubles agree bit for bit. Cell (r, c) holds the points with
    /// r <= rows / 2 - x / resolution < r + 1 and c <= cols / 2 - y / resolution < c + 1.
    class BevGeometry
    {
    public:
        /// \brief The standard BEV: 300 x 300 cells of 0.2 m.
        BevGeometry() = default;

        /// \param rows cells along x (> 0, even or odd); \param cols cells along y (> 0);
        /// \param resolution cell edge [m], finite and > 0.
        /// \throws InputError naming the bad value.
        BevGeometry(int rows, int cols, double resolution);

        /// \brief The standard BEV of trav-drive/1 (drive::kBevCells, drive::kBevResolution).
        static BevGeometry standard();

        int rows() const
        {
            return rows_;
        }
        int cols() const
        {
            return cols_;
        }
        /// \brief Cell edge [m].
        double resolution() const
        {
            return resolution_;
        }
        std::size_t cellCount() const
        {
            return static_cast<std::size_t>(rows_) * static_cast<std::size_t>(cols_);
        }

        /// \brief The cell holding the vehicle-frame point (x, y) [m]; may be off the grid (contains()).
        /// Non-finite coordinates give a cell off the grid.
        BevCell cellOf(double x, double y) const
        {
            const double row = std::floor(half_rows_ - x / resolution_);
            const double col = std::floor(half_cols_ - y / resolution_);
            if (!(row >= 0.0 && row < rows_ && col >= 0.0 && col < cols_))
                return {-1, -1};
            return {static_cast<int>(row), static_cast<int>(col)};
        }
        /// \brief The vehicle-frame position [m] of the centre of a cell (on the grid or not).
        BevPoint cellCenter(int row, int col) const
        {
            return {(half_rows_ - row - 0.5) * resolution_, (half_cols_ - col - 0.5) * resolution_};
        }
        BevPoint cellCenter(const BevCell &cell) const
        {
            return cellCenter(cell.row, cell.col);
        }
        bool contains(const BevCell &cell) const
        {
            return cell.row >= 0 && cell.col >= 0 && cell.row < rows_ && cell.col < cols_;
        }
        /// \brief Row-major index row * cols + col of a cell on the grid (the cv::Mat element order).
        std::size_t linearIndex(const BevCell &cell) const
        {
            return static_cast<std::size_t>(cell.row) * static_cast<std::size_t>(cols_) +
                   static_cast<std::size_t>(cell.col);
        }
        /// \brief Half the grid's extent along x [m]: the farthest forward a cell reaches.
        double halfExtentX() const
        {
            return half_rows_ * resolution_;
        }
        /// \brief Half the grid's extent along y [m].
        double halfExtentY() const
        {
            return half_cols_ * resolution_;
        }

        friend bool operator==(const BevGeometry &a, const BevGeometry &b)
        {
            return a.rows_ == b.rows_ && a.cols_ == b.cols_ && a.resolution_ == b.resolution_;
        }
        friend bool operator!=(const BevGeometry &a, const BevGeometry &b)
        {
            return !(a == b);
        }

    private:
        int rows_ = 300;
        int cols_ = 300;
        double resolution_ = 0.2;
        double half_rows_ = 150.0;
        double half_cols_ = 150.0;
    };
}  // namespace trav::bev
