#pragma once
/// \file
/// \brief Points with an optional camera colour: what the Colouriser gives, the SweepFuser keeps and the
/// BevRasteriser reads.

#include <Eigen/Core>

#include <cstddef>
#include <cstdint>
#include <vector>

namespace trav::bev
{
    /// \brief PointColour::camera of a point that no camera coloured.
    constexpr std::uint8_t kNoCamera = 255;
    /// \brief PointColour::camera of a fused point whose colour is the mean of several sweeps (cameras).
    constexpr std::uint8_t kFusedColour = 254;

    /// \brief The colour of one point, in OpenCV's B, G, R order (0..255), and where it came from.
    struct PointColour
    {
        std::uint8_t b = 0;
        std::uint8_t g = 0;
        std::uint8_t r = 0;
        /// \brief Index of the camera that gave the colour (in the rig's camera order), kFusedColour for a
        /// fused mean, or kNoCamera when the point has no colour (then b = g = r = 0).
        std::uint8_t camera = kNoCamera;

        bool coloured() const
        {
            return camera != kNoCamera;
        }
    };

    /// \brief Points [m] (the frame is the producer's: SweepFuser::inVehicleFrame() gives the vehicle
    /// frame) and their colours; `colour` is as long as `xyz`.
    struct ColouredCloud
    {
        std::vector<Eigen::Vector3f> xyz;
        std::vector<PointColour> colour;

        std::size_t size() const
        {
            return xyz.size();
        }
        void clear()
        {
            xyz.clear();
            colour.clear();
        }
        /// \brief The number of points with a colour.
        std::size_t colouredCount() const;
    };
}  // namespace trav::bev
