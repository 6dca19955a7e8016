#pragma once
/// \file
/// \brief Export of a traversability map as a nav2 cost layer (nav2_costmap_2d's cost convention) and as
/// a map_server map that nav2 reads back.
///
/// Cost per cell (nav2_costmap_2d values):
/// | cell | cost |
/// | --- | --- |
/// | unobserved | 255 (NO_INFORMATION) |
/// | lethal | 254 (LETHAL_OBSTACLE) |
/// | observed, within `inscribed_radius` of a lethal cell (centre to centre) | 253 (INSCRIBED_INFLATED_OBSTACLE) |
/// | other observed cells | traversabilityCost(p) = round(252 (1 - p)): 0 (FREE_SPACE) at p = 1 .. 252 at p = 0 |
///
/// File written by exportNav2Costmap(): `<yaml stem>.png`, an 8-bit RGBA PNG with R = G = B = cost
/// (image row 0 = top, i.e. highest y) and alpha 255, except alpha 0 on unknown (255) cells; and a
/// map_server YAML: `mode: scale`, `negate: 1`, `occupied_thresh: 1.0`, `free_thresh: 0.0`.
///
/// What nav2's map_server (map_io.cpp, Scale mode) makes of it: shade = cost / 255, occ = shade (negate),
/// transparent -> -1; neither threshold is ever crossed strictly, so every opaque cell gets
/// rint(100 cost / 255): cost 0 and 1 -> 0 (free), 252 and 253 -> 99, 254 -> 100 (occupied),
/// 255 -> -1 (unknown). So unknown, lethal and free (cost 0) cells are preserved exactly, and other costs
/// as a monotone quantisation to 0..99. No map_server mode can give 253 its own occupancy value (there
/// are only 0..100 and -1), so inscribed and the highest traversable costs coincide at 99. nav2's static
/// layer with `trinary_costmap: false` turns occupancy v back into cost floor(254 v / 100) (254 for 100);
/// the exact costs are in the image's grey channel (loadRawImageLayer() reads them).

#include "trav/core/TraversabilityMap.h"

#include <Eigen/Core>

#include <cstdint>
#include <string>

namespace trav::io
{
    /// \brief nav2_costmap_2d's cost values.
    namespace nav2_cost
    {
        constexpr std::uint8_t kFree = 0;              ///< FREE_SPACE
        constexpr std::uint8_t kMaxTraversable = 252;  ///< the highest cost of a traversable cell
        constexpr std::uint8_t kInscribed = 253;       ///< INSCRIBED_INFLATED_OBSTACLE
        constexpr std::uint8_t kLethal = 254;          ///< LETHAL_OBSTACLE
        constexpr std::uint8_t kUnknown = 255;         ///< NO_INFORMATION
    }                                                  // namespace nav2_cost

    /// \brief A layer of nav2 costs indexed (x, y) like the map layers.
    using Nav2CostLayer = Eigen::Array<std::uint8_t, Eigen::Dynamic, Eigen::Dynamic>;

    /// \brief Options of the cost export.
    struct CostmapExportOptions
    {
        /// Cells whose centre lies within this distance [m] of a lethal cell's centre get cost 253
        /// (observed, non-lethal cells only); 0 disables. Finite and >= 0.
        double inscribed_radius = 0.0;

        /// \brief Empty when valid, else what is wrong.
        std::string validate() const;
    };

    /// \brief The cost of an observed, non-lethal cell: round(252 (1 - p)), p clamped to [0, 1]; monotone
    /// decreasing in p, 0 at p = 1, 252 at p = 0.
    std::uint8_t traversabilityCost(float probability);

    /// \brief The nav2 cost of every cell (see the file comment).
    /// \throws InputError for invalid options.
    Nav2CostLayer costmapValues(const TraversabilityMap &map, const CostmapExportOptions &options = {});

    /// \brief Writes costmapValues() as `<yaml stem>.png` next to `yaml_path` plus the map_server YAML
    /// (see the file comment for the format and what nav2 reads back). Both files are written atomically,
    /// the YAML last; on failure neither is created or changed.
    /// \throws InputError for invalid options or when a file cannot be written (the message names it).
    void exportNav2Costmap(const TraversabilityMap &map, const std::string &yaml_path,
                           const CostmapExportOptions &options = {});
}  // namespace trav::io
