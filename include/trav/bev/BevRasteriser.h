#pragma once
/// \file
/// \brief Rasterising coloured points (vehicle frame) into the BEV layers, with heights above a robustly
/// estimated local ground.

#include "trav/bev/BevImage.h"
#include "trav/bev/BevOptions.h"
#include "trav/bev/ColouredCloud.h"

#include <memory>

namespace trav::bev
{
    /// \brief Points in the vehicle frame -> BevImage, in one pass over the points (after computing their
    /// cells, as BevGeometry::cellOf() does but in float: a point within a few micrometres of a cell edge may
    /// land in the neighbour) and a few passes over the cells.
    ///
    /// Per cell: the number of points, the mean colour of the coloured ones, the lowest, second lowest,
    /// highest and mean z. Points with a non-finite z are ignored. The local ground, from the cells' floors (the second lowest z of a cell with two
    /// points or more, so that one stray low point does not sink it; the lowest otherwise):
    /// 1. m = the lowest floor in a ground_window x ground_window square around the cell;
    /// 2. ground candidates = observed cells whose floor is at most m + ground_band;
    /// 3. ground = the mean floor of the candidates in the window (m when there is none).
    /// The mean of a symmetric window is exact on a plane, so slopes up to about ground_band /
    /// (ground_window / 2) read as height 0; obstacles narrower than the window rise above it.
    /// height_max / height_min / height_mean = the highest / lowest / mean z minus the ground.
    ///
    /// Keeps its per-cell buffers between calls: one per thread.
    class BevRasteriser
    {
    public:
        /// \throws InputError when options.validate() fails.
        explicit BevRasteriser(const BevOptions &options = {});
        ~BevRasteriser();
        BevRasteriser(BevRasteriser &&) noexcept;
        BevRasteriser &operator=(BevRasteriser &&) noexcept;

        const BevGeometry &geometry() const;

        /// \brief The BEV of `points_vehicle` (points outside the grid are ignored). `info` is left
        /// default except `bev_points` (the points that fell on the grid).
        BevImage rasterise(const ColouredCloud &points_vehicle);

    private:
        struct Impl;
        std::unique_ptr<Impl> impl_;
    };
}  // namespace trav::bev
