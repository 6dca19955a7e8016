#pragma once
/// \file
/// \brief Geometry of a regular planar grid: resolution, origin and size, and the world <-> cell mapping.

#include <Eigen/Core>

#include <cstddef>

namespace trav
{
    /// \brief Integer index of a grid cell: `x` counts cells along world +x (image columns), `y` along
    /// world +y (image rows counted from the bottom, as in nav2 map_server maps).
    struct CellIndex
    {
        int x = 0;
        int y = 0;
        friend bool operator==(const CellIndex &a, const CellIndex &b)
        {
            return a.x == b.x && a.y == b.y;
        }
        friend bool operator!=(const CellIndex &a, const CellIndex &b)
        {
            return !(a == b);
        }
    };

    /// \brief An axis-aligned grid of square cells in the plane.
    ///
    /// Cell (x, y) covers world points [ox + x r, ox + (x + 1) r) x [oy + y r, oy + (y + 1) r), where
    /// (ox, oy) = origin() is the lower-left corner of cell (0, 0) and r = resolution(). This is nav2
    /// map_server's convention (its `origin` is the lower-left corner of the lower-left pixel).
    class GridGeometry
    {
    public:
        /// \brief A 1 x 1 grid of 1 m cells at the origin.
        GridGeometry() = default;

        /// \param resolution edge length of a cell [m], finite and > 0
        /// \param origin world position of the lower-left corner of cell (0, 0) [m], finite
        /// \param size_x number of cells along x (> 0); \param size_y number of cells along y (> 0)
        /// \throws InputError naming the bad value, also beyond the limits of trav/core/InputLimits.h:
        /// at most limits::kMaxGridCells cells, spanning at most limits::kMaxGridExtent [m] along x and y,
        /// with an origin within limits::kMaxGridCoordinate [m] of 0.
        GridGeometry(double resolution, const Eigen::Vector2d &origin, int size_x, int size_y);

        /// \brief Edge length of a cell [m].
        double resolution() const
        {
            return resolution_;
        }
        /// \brief World position of the lower-left corner of cell (0, 0) [m].
        const Eigen::Vector2d &origin() const
        {
            return origin_;
        }
        /// \brief Number of cells along world x.
        int sizeX() const
        {
            return size_x_;
        }
        /// \brief Number of cells along world y.
        int sizeY() const
        {
            return size_y_;
        }
        /// \brief Number of cells.
        std::size_t cellCount() const
        {
            return static_cast<std::size_t>(size_x_) * static_cast<std::size_t>(size_y_);
        }
        /// \brief Extent of the grid along x and y [m].
        Eigen::Vector2d extent() const
        {
            return {size_x_ * resolution_, size_y_ * resolution_};
        }
        /// \brief World position of the upper-right corner of the last cell [m].
        Eigen::Vector2d upperCorner() const
        {
            return origin_ + extent();
        }

        /// \brief True when the cell index lies on the grid.
        bool contains(const CellIndex &cell) const
        {
            return cell.x >= 0 && cell.y >= 0 && cell.x < size_x_ && cell.y < size_y_;
        }
        /// \brief True when the world point [m] lies on the grid (lower edges inclusive, upper exclusive).
        bool contains(const Eigen::Vector2d &point) const
        {
            return contains(cellOf(point));
        }
        /// \brief The cell containing a world point [m]; may lie off the grid (check with contains()).
        /// Non-finite points map to an index off the grid.
        CellIndex cellOf(const Eigen::Vector2d &point) const;
        /// \brief World position of a cell's centre [m] (defined for any index, on or off the grid).
        Eigen::Vector2d cellCenter(const CellIndex &cell) const
        {
            return origin_ + resolution_ * Eigen::Vector2d(cell.x + 0.5, cell.y + 0.5);
        }
        /// \brief Row-major linear index y * sizeX() + x of a cell on the grid.
        std::size_t linearIndex(const CellIndex &cell) const
        {
            return static_cast<std::size_t>(cell.y) * static_cast<std::size_t>(size_x_) +
                   static_cast<std::size_t>(cell.x);
        }

        friend bool operator==(const GridGeometry &a, const GridGeometry &b)
        {
            return a.resolution_ == b.resolution_ && a.origin_ == b.origin_ && a.size_x_ == b.size_x_ &&
                   a.size_y_ == b.size_y_;
        }

    private:
        double resolution_ = 1.0;
        Eigen::Vector2d origin_ = Eigen::Vector2d::Zero();
        int size_x_ = 1;
        int size_y_ = 1;
    };
}  // namespace trav
