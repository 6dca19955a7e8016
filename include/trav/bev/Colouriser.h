#pragma once
/// \file
/// \brief Colouring a LiDAR sweep from the frame's camera images (the method paper's eq. 1), with a
/// depth buffer per camera so that a point hidden from a camera takes no colour from it.

#include "trav/bev/BevOptions.h"
#include "trav/bev/ColouredCloud.h"
#include "trav/drive/CameraModel.h"

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include <cstddef>
#include <memory>
#include <vector>

namespace trav::bev
{
    /// \brief What one colourise() call did.
    struct ColourStats
    {
        std::size_t points = 0;    ///< points given
        std::size_t in_view = 0;   ///< points that land in at least one given image
        std::size_t coloured = 0;  ///< points that took a colour
        /// \brief Points in view of some camera that failed the depth test of every camera that sees them.
        std::size_t hidden = 0;
        std::vector<std::size_t> per_camera;  ///< points coloured by each camera (the rig's order)
        std::size_t cameras_used = 0;         ///< cameras that had an image
    };

    /// \brief Gives each point of a sweep the colour of the image pixel it projects to.
    ///
    /// Projection (eq. 1): exactly drive::CameraModel::projectWithDepth() (pinhole or plumb_bob, the same
    /// image bounds and the same cut-off where the distortion folds over), evaluated in float with the
    /// calibration precomputed; agrees with it to about 1e-3 px. The colour is the pixel's
    /// (round(u), round(v)) (nearest pixel, no interpolation).
    ///
    /// Visibility (a z-buffer at reduced resolution): every camera with an image gets a depth buffer of
    /// cells of round(fx * depth_cell_deg) pixels (0.3 deg: about the spacing of a LiDAR's beams), holding
    /// the smallest depth (camera z [m]) of the points that land in each cell. A point is visible to the
    /// camera when its depth <= d * (1 + depth_tolerance_ratio) + depth_tolerance_m, d the smallest buffer
    /// value in its cell, the depth_dilation_cells cells left and right of it and the depth_dilation_cells
    /// rows of cells above it (smaller v) — not below: in an upright camera the cells below a point hold
    /// nearer ground, which must not hide the farther ground above it. So a point behind a nearer surface
    /// (the parallax between LiDAR and camera) takes no colour from that camera; near an occluder's edge up
    /// to (dilation + 1) cells of the surface behind it lose colour too: no colour rather than a wrong one.
    ///
    /// Several cameras: among the cameras that see a point and pass its depth test, the one where it lies
    /// most centrally (smallest undistorted radius from the optical axis) colours it; equal radii go to
    /// the nearer camera (smaller depth), then to the first. Points no camera sees stay uncoloured
    /// (PointColour::camera == kNoCamera).
    ///
    /// One Colouriser per thread: it keeps its buffers between calls (no per-point allocation).
    class Colouriser
    {
    public:
        /// \brief At most 254 cameras. \throws InputError when a camera's validate() or the options'
        /// validate() fails, or when there are too many cameras.
        explicit Colouriser(std::vector<drive::CameraModel> cameras, const BevOptions &options = {});
        ~Colouriser();
        Colouriser(Colouriser &&) noexcept;
        Colouriser &operator=(Colouriser &&) noexcept;

        const std::vector<drive::CameraModel> &cameras() const;

        /// \brief Colours `xyz_lidar` (points in the LiDAR frame [m]) into `colours` (resized to match).
        /// \param images one per camera, in cameras()' order: CV_8UC3 BGR of the camera's size, or an empty
        /// Mat where the frame has no image from that camera (fewer than cameras().size() images: the rest
        /// are missing).
        /// \throws InputError naming the camera when an image has the wrong size or type, or when there are
        /// more images than cameras.
        ColourStats colourise(const std::vector<Eigen::Vector3f> &xyz_lidar, const std::vector<cv::Mat> &images,
                              std::vector<PointColour> &colours);

    private:
        struct Impl;
        std::unique_ptr<Impl> impl_;
    };
}  // namespace trav::bev
