#pragma once
/// \file
/// \brief A scalar field sampled on a regular grid of nodes and interpolated bilinearly.

#include <algorithm>
#include <cmath>
#include <vector>

namespace trav::sim::detail
{
    /// \brief Values at the nodes (x0 + i res, y0 + j res), 0 <= i < nx, 0 <= j < ny; bilinear in between,
    /// clamped to the edge outside.
    class NodeGrid
    {
    public:
        NodeGrid() = default;
        NodeGrid(double x0, double y0, double resolution, int nx, int ny, float fill = 0.0f)
          : x0_(x0)
          , y0_(y0)
          , resolution_(resolution)
          , nx_(nx)
          , ny_(ny)
          , values_(static_cast<std::size_t>(nx) * static_cast<std::size_t>(ny), fill)
        {
        }

        int nx() const
        {
            return nx_;
        }
        int ny() const
        {
            return ny_;
        }
        double resolution() const
        {
            return resolution_;
        }
        /// \brief The x of node column i [m].
        double x(int i) const
        {
            return x0_ + i * resolution_;
        }
        /// \brief The y of node row j [m].
        double y(int j) const
        {
            return y0_ + j * resolution_;
        }
        float &at(int i, int j)
        {
            return values_[static_cast<std::size_t>(j) * static_cast<std::size_t>(nx_) + static_cast<std::size_t>(i)];
        }
        float at(int i, int j) const
        {
            return values_[static_cast<std::size_t>(j) * static_cast<std::size_t>(nx_) + static_cast<std::size_t>(i)];
        }
        const std::vector<float> &values() const
        {
            return values_;
        }

        /// \brief The bilinear interpolation at (x, y) [m], clamped to the grid.
        double sample(double x, double y) const
        {
            const double gx = std::clamp((x - x0_) / resolution_, 0.0, static_cast<double>(nx_ - 1));
            const double gy = std::clamp((y - y0_) / resolution_, 0.0, static_cast<double>(ny_ - 1));
            const int i = std::min(static_cast<int>(gx), nx_ - 2);
            const int j = std::min(static_cast<int>(gy), ny_ - 2);
            const double tx = gx - i;
            const double ty = gy - j;
            const float *row0 =
                &values_[static_cast<std::size_t>(j) * static_cast<std::size_t>(nx_) + static_cast<std::size_t>(i)];
            const float *row1 = row0 + nx_;
            const double bottom = row0[0] + tx * (row0[1] - row0[0]);
            const double top = row1[0] + tx * (row1[1] - row1[0]);
            return bottom + ty * (top - bottom);
        }

    private:
        double x0_ = 0.0;
        double y0_ = 0.0;
        double resolution_ = 1.0;
        int nx_ = 0;
        int ny_ = 0;
        std::vector<float> values_;
    };
}  // namespace trav::sim::detail
