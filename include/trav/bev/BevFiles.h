#pragma once
/// \file
/// \brief Writing and reading a frame's BEV: `bev_rgb/<stem>.png` and `bev_geom/<stem>.png`.
///
/// - `bev_rgb/<stem>.png`: 8-bit 3-channel PNG of BevImage::rgb in the standard BEV orientation (image up =
///   vehicle forward); a viewer shows the true colours (uncoloured cells black).
/// - `bev_geom/<stem>.png`: 16-bit 4-channel PNG, lossless to 1 mm. In PNG channel order (what a viewer
///   calls R, G, B, A; OpenCV's imread with IMREAD_UNCHANGED gives them as channels 2, 1, 0, 3):
///   R = height_max, G = height_min, B = height_mean, each round(height [mm]) + 32768 (so -32.768 m ..
///   +32.767 m, clamped; 32768 = 0 m); A = flags | density: bit 15 = observed, bit 14 = coloured,
///   bits 0-13 = density (points in the cell, clamped to 16383). Unobserved cells: A = 0 (transparent),
///   heights 32768.
///
/// readBevFrame(writeBevFrame(bev)) gives bev back with heights rounded to the millimetre, densities rounded
/// to integers (they are integers) and clamped as above; BevImage::info is not stored.

#include "trav/bev/BevImage.h"

#include <cstdint>
#include <string>

namespace trav::bev
{
    constexpr double kGeomMillimetresPerMetre = 1000.0;  ///< bev_geom height scale: units per metre
    constexpr int kGeomHeightOffset = 32768;             ///< bev_geom height of 0 m
    constexpr std::uint16_t kGeomObservedBit = 0x8000;   ///< bev_geom alpha: the cell is observed
    constexpr std::uint16_t kGeomColouredBit = 0x4000;   ///< bev_geom alpha: the cell has colour
    constexpr std::uint16_t kGeomDensityMask = 0x3FFF;   ///< bev_geom alpha: the density bits

    /// \brief `<out_dir>/bev_rgb/<stem>.png` and `<out_dir>/bev_geom/<stem>.png` (creates the folders), both
    /// written atomically as one group (trav::io::writeFilesAtomically).
    /// \throws InputError when bev.validate() fails, the stem is empty or not a plain file name, or a file
    /// cannot be written.
    void writeBevFrame(const BevImage &bev, const std::string &out_dir, const std::string &stem);

    /// \brief Reads what writeBevFrame() wrote into `dir`. The files do not store the cell size: the
    /// geometry is the images' rows x cols with `resolution` [m] (the standard BEV's by default).
    /// \throws InputError naming the file when it is missing or unreadable, or its type or channel count is
    /// wrong, or the two images differ in size; or when `resolution` is not > 0.
    BevImage readBevFrame(const std::string &dir, const std::string &stem, double resolution = 0.2);
}  // namespace trav::bev
