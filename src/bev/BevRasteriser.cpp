#include "trav/bev/BevRasteriser.h"

#include "GroundEstimate.h"

#include "trav/core/Error.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

namespace trav::bev
{
    namespace
    {
        constexpr float kNone = std::numeric_limits<float>::infinity();

        /// What a cell collects in the single pass over the points. Updated without branches, so that the
        /// processor overlaps the (cache-missing) accesses of successive points.
        struct CellAccumulator
        {
            std::uint32_t points = 0;
            std::uint32_t coloured = 0;
            float z_min = kNone;
            float z_second = kNone;  ///< the second lowest z
            float z_max = -kNone;
            float z_sum = 0.0f;
            float b = 0.0f;  ///< colour sums of the coloured points
            float g = 0.0f;
            float r = 0.0f;

            void add(float z, const PointColour &colour)
            {
                ++points;
                const float lowest = z_min;
                const float above_lowest = z > lowest ? z : lowest;
                z_second = above_lowest < z_second ? above_lowest : z_second;
                z_min = z < lowest ? z : lowest;
                z_max = z > z_max ? z : z_max;
                z_sum += z;
                const bool has_colour = colour.coloured();
                const float weight = has_colour ? 1.0f : 0.0f;
                coloured += has_colour ? 1u : 0u;
                b += weight * colour.b;
                g += weight * colour.g;
                r += weight * colour.r;
            }
            /// The floor used for the ground: the second lowest z when there are two points or more.
            float floorZ() const
            {
                return points >= 2 ? z_second : z_min;
            }
        };

        /// Points ahead whose cell is fetched into the cache while the current one is added.
        constexpr std::size_t kPrefetchDistance = 16;

        void prefetch(const void *address)
        {
#if defined(__GNUC__)
            __builtin_prefetch(address, 1);
#else
            (void)address;
#endif
        }

        int oddWindowCells(double window_m, double resolution)
        {
            const int cells = std::max(1, static_cast<int>(std::lround(window_m / resolution)));
            return cells % 2 == 1 ? cells : cells + 1;
        }

        std::uint8_t meanChannel(float sum, std::uint32_t count)
        {
            return static_cast<std::uint8_t>(std::min(255.0f, sum / static_cast<float>(count) + 0.5f));
        }
    }  // namespace

    struct BevRasteriser::Impl
    {
        explicit Impl(const BevOptions &o)
            : geometry(o.geometry()),
              window(oddWindowCells(o.ground_window, o.resolution)),
              band(static_cast<float>(o.ground_band)),
              cells(geometry.cellCount() + 1),
              inverse_resolution(static_cast<float>(1.0 / o.resolution)),
              half_rows(static_cast<float>(o.rows / 2.0)),
              half_cols(static_cast<float>(o.cols / 2.0)),
              rows_f(static_cast<float>(o.rows)),
              cols_f(static_cast<float>(o.cols))
        {
        }

        BevGeometry geometry;
        int window;
        float band;
        std::vector<CellAccumulator> cells;  ///< one per cell, and a last one for the points off the grid
        std::vector<std::uint32_t> cell_of_point;  ///< scratch: the index into `cells` of each point
        float inverse_resolution;
        float half_rows;
        float half_cols;
        float rows_f;  ///< rows and cols as floats
        float cols_f;

        /// BevGeometry::cellOf() in float, as a linear index; the index of the off-grid cell for points off
        /// the grid or with a non-finite z.
        std::size_t cellIndexOf(const Eigen::Vector3f &p) const
        {
            const float row = half_rows - p.x() * inverse_resolution;
            const float col = half_cols - p.y() * inverse_resolution;
            // Bitwise & rather than &&: no branches, so that the loop does not stall on unpredictable ones.
            const bool on_grid = (row >= 0.0f) & (row < rows_f) & (col >= 0.0f) & (col < cols_f) &
                                 std::isfinite(p.z());
            const int r = on_grid ? static_cast<int>(row) : 0;
            const int c = on_grid ? static_cast<int>(col) : 0;
            const std::size_t index =
                static_cast<std::size_t>(r) * static_cast<std::size_t>(geometry.cols()) + static_cast<std::size_t>(c);
            return on_grid ? index : geometry.cellCount();
        }

        std::size_t accumulate(const ColouredCloud &points);
        cv::Mat floorMap() const;
        void fillLayers(BevImage &bev, const cv::Mat &ground) const;
    };

    std::size_t BevRasteriser::Impl::accumulate(const ColouredCloud &points)
    {
        std::fill(cells.begin(), cells.end(), CellAccumulator{});
        const std::size_t n = points.xyz.size();
        cell_of_point.resize(n);
        for (std::size_t i = 0; i < n; ++i)
            cell_of_point[i] = static_cast<std::uint32_t>(cellIndexOf(points.xyz[i]));
        const bool with_colour = points.colour.size() == n;
        const PointColour uncoloured;
        for (std::size_t i = 0; i < n; ++i)
        {
            if (i + kPrefetchDistance < n)
                prefetch(&cells[cell_of_point[i + kPrefetchDistance]]);
            const float z = points.xyz[i].z();
            cells[cell_of_point[i]].add(std::isfinite(z) ? z : 0.0f, with_colour ? points.colour[i] : uncoloured);
        }
        return n - cells.back().points;
    }

    cv::Mat BevRasteriser::Impl::floorMap() const
    {
        cv::Mat floor(geometry.rows(), geometry.cols(), CV_32F);
        auto *out = floor.ptr<float>(0);
        for (std::size_t i = 0; i < geometry.cellCount(); ++i)
            out[i] = cells[i].points == 0 ? detail::kNoFloor : cells[i].floorZ();
        return floor;
    }

    void BevRasteriser::Impl::fillLayers(BevImage &bev, const cv::Mat &ground) const
    {
        const float *g = ground.ptr<float>(0);
        auto *rgb = bev.rgb.ptr<cv::Vec3b>(0);
        auto *h_max = bev.height_max.ptr<float>(0);
        auto *h_min = bev.height_min.ptr<float>(0);
        auto *h_mean = bev.height_mean.ptr<float>(0);
        auto *density = bev.density.ptr<float>(0);
        auto *observed = bev.observed.ptr<std::uint8_t>(0);
        auto *coloured = bev.coloured.ptr<std::uint8_t>(0);
        for (std::size_t i = 0; i < geometry.cellCount(); ++i)
        {
            const CellAccumulator &cell = cells[i];
            if (cell.points == 0)
                continue;
            observed[i] = 255;
            density[i] = static_cast<float>(cell.points);
            h_max[i] = cell.z_max - g[i];
            h_min[i] = cell.z_min - g[i];
            h_mean[i] = cell.z_sum / static_cast<float>(cell.points) - g[i];
            if (cell.coloured == 0)
                continue;
            coloured[i] = 255;
            rgb[i] = {meanChannel(cell.b, cell.coloured), meanChannel(cell.g, cell.coloured),
                      meanChannel(cell.r, cell.coloured)};
        }
    }

    BevRasteriser::BevRasteriser(const BevOptions &options)
    {
        throwIfInvalid(options, "BEV options");
        impl_ = std::make_unique<Impl>(options);
    }

    BevRasteriser::~BevRasteriser() = default;
    BevRasteriser::BevRasteriser(BevRasteriser &&) noexcept = default;
    BevRasteriser &BevRasteriser::operator=(BevRasteriser &&) noexcept = default;

    const BevGeometry &BevRasteriser::geometry() const
    {
        return impl_->geometry;
    }

    BevImage BevRasteriser::rasterise(const ColouredCloud &points_vehicle)
    {
        BevImage bev = BevImage::empty(impl_->geometry);
        bev.info.bev_points = impl_->accumulate(points_vehicle);
        const cv::Mat ground = detail::estimateGround(impl_->floorMap(), impl_->window, impl_->band);
        impl_->fillLayers(bev, ground);
        return bev;
    }
}  // namespace trav::bev
