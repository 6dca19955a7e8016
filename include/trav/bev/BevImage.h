#pragma once
/// \file
/// \brief The environmental BEV of one frame (the method paper's M_t): colour and geometry layers in the
/// vehicle-centred grid, and their stacking into the network's input tensor.

#include "trav/bev/BevGeometry.h"

#include <opencv2/core.hpp>

#include <cstddef>
#include <string>
#include <vector>

namespace trav::bev
{
    /// \brief Wall-clock time of the pipeline's stages for one frame [ms].
    struct BevTimings
    {
        double load_ms = 0.0;       ///< reading the sweep and images (process(Drive, Frame) only)
        double colourise_ms = 0.0;  ///< dropping the points within min_range, projecting, depth tests, colours
        double fuse_ms = 0.0;       ///< SweepFuser::add() and inVehicleFrame()
        double rasterise_ms = 0.0;  ///< BevRasteriser::rasterise()
    };

    /// \brief How a BEV came about. Not stored in the files (readBevFrame() leaves it default).
    struct BevFrameInfo
    {
        /// \brief The frame had a pose: its sweep was fused and the BEV shows the fused cloud. False: the
        /// BEV shows this sweep alone, nothing was fused.
        bool has_pose = false;
        /// \brief At least one camera image of this frame coloured its sweep (colour of earlier sweeps
        /// may be present anyway).
        bool has_colour = false;
        std::size_t cameras_used = 0;     ///< camera images of this frame
        std::size_t sweep_points = 0;     ///< finite points of this frame's sweep
        std::size_t in_range_points = 0;  ///< of them, points at least min_range from the LiDAR
        std::size_t coloured_points = 0;  ///< of those, points that took a colour
        std::size_t hidden_points = 0;    ///< of them, points in view that every depth test rejected
        std::size_t bev_points = 0;       ///< points rasterised (fused voxels, or the sweep alone)
        BevTimings timings;
    };

    /// \brief One frame's BEV. Every layer is geometry.rows() x geometry.cols(), row-major, in the standard
    /// orientation (row 0 = farthest forward, column 0 = farthest left; BevGeometry).
    ///
    /// A cell is observed when at least one point fell into it; unobserved cells hold 0 in every layer.
    /// Heights are metres above the cell's local ground (BevRasteriser documents the estimate): negative
    /// below it.
    struct BevImage
    {
        BevGeometry geometry;
        cv::Mat rgb;          ///< CV_8UC3 in OpenCV's B, G, R order: the mean colour of the cell's coloured points; 0 where none
        cv::Mat height_max;   ///< CV_32F [m]: the highest point above the local ground
        cv::Mat height_min;   ///< CV_32F [m]: the lowest point above the local ground
        cv::Mat height_mean;  ///< CV_32F [m]: the mean height of the cell's points above the local ground
        cv::Mat density;      ///< CV_32F: the number of points (fused voxels) in the cell
        cv::Mat observed;     ///< CV_8U: 255 observed, 0 not
        cv::Mat coloured;     ///< CV_8U: 255 where at least one point had a colour, 0 not
        BevFrameInfo info;

        /// \brief An all-unobserved BEV of `geometry` (every layer allocated and zero).
        static BevImage empty(const BevGeometry &geometry);

        std::size_t observedCells() const;
        std::size_t colouredCells() const;
        /// \brief Observed cells / all cells.
        double observedFraction() const;
        /// \brief Coloured cells / observed cells (0 when none is observed).
        double colouredFraction() const;
        /// \brief Empty when every layer has the geometry's size and its documented type, else what is wrong.
        std::string validate() const;
    };

    /// \brief Which channels the network input has.
    enum class BevChannels
    {
        Rgb,            ///< 3 channels: R, G, B in [0, 1] (uncoloured cells 0)
        RgbAndGeometry  ///< 9: R, G, B, height_max, height_min, height_mean [m], log(1 + density), observed, coloured (0 / 1)
    };

    /// \brief A float tensor in CHW order: value (c, r, col) at values[(c * rows + r) * cols + col].
    struct BevTensor
    {
        int channels = 0;
        int rows = 0;
        int cols = 0;
        std::vector<std::string> names;  ///< one per channel: "r", "g", "b", "height_max", ...
        std::vector<float> values;

        float at(int channel, int row, int col) const
        {
            return values[(static_cast<std::size_t>(channel) * static_cast<std::size_t>(rows) +
                           static_cast<std::size_t>(row)) *
                              static_cast<std::size_t>(cols) +
                          static_cast<std::size_t>(col)];
        }
    };

    /// \brief The channel names of a layout, in order (see BevChannels).
    std::vector<std::string> channelNames(BevChannels channels);

    /// \brief Stacks the BEV's layers into the network input (see BevChannels; R, G, B in that order,
    /// divided by 255). \throws InputError when bev.validate() fails.
    BevTensor toNetworkInput(const BevImage &bev, BevChannels channels = BevChannels::Rgb);
}  // namespace trav::bev
