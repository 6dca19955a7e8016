#pragma once
/// \file
/// \brief The options of the BEV pipeline (colouring, fusion, rasterisation). The defaults build the
/// standard BEV of trav-drive/1 (300 x 300 cells of 0.2 m, vehicle-centred).

#include "trav/bev/BevGeometry.h"

#include <cstddef>
#include <string>

namespace trav::bev
{
    /// \brief Every option of trav::bev, with the defaults used for the standard BEV.
    struct BevOptions
    {
        // --- the grid -----------------------------------------------------------------------------------
        int rows = 300;           ///< cells along the vehicle's x (image rows), > 0
        int cols = 300;           ///< cells along the vehicle's y (image columns), > 0
        double resolution = 0.2;  ///< cell edge [m], > 0

        // --- the sweep (BevPipeline) ----------------------------------------------------------------------
        /// \brief Sweep points closer than this to the LiDAR are dropped [m] (>= 0): LiDARs report missing
        /// returns as (0, 0, 0) (RELLIS-3D's Ouster does), and the nearest returns are the vehicle itself.
        double min_range = 1.0;

        // --- colouring (Colouriser) ----------------------------------------------------------------------
        /// \brief Whether a point must pass the depth-buffer test to take a camera's colour. Off: every
        /// point that projects into an image takes its colour (hidden ones too).
        bool depth_test = true;
        /// \brief Angular size of one depth-buffer cell [deg]: a camera's depth buffer has cells of
        /// round(fx * this) pixels (at least 1), so that the buffer is about as dense as the LiDAR's beams
        /// and a near surface covers the cells it spans.
        double depth_cell_deg = 0.3;
        /// \brief A point's depth is compared with the nearest depth in its cell and this many cells to the
        /// left, right and above (0: its own cell only); 1 closes the gaps between beams in front of a
        /// hidden surface.
        int depth_dilation_cells = 1;
        /// \brief A point is visible when depth <= nearest * (1 + depth_tolerance_ratio) +
        /// depth_tolerance_m, where `nearest` is the depth-buffer value around it [m].
        double depth_tolerance_m = 0.3;
        double depth_tolerance_ratio = 0.15;  ///< see depth_tolerance_m, >= 0

        // --- fusion (SweepFuser) -------------------------------------------------------------------------
        /// \brief Edge of the fusion voxels [m] (> 0): each voxel keeps the mean position and the mean
        /// colour of its points.
        double voxel_size = 0.1;
        /// \brief Points and voxels farther than this from the vehicle, horizontally, are dropped [m]; at
        /// least the BEV's half diagonal.
        double crop_radius = 45.0;
        /// \brief A voxel not observed in the last `max_age_sweeps` sweeps is dropped (>= 0; 0 = no limit,
        /// 1 keeps only the newest sweep). By default the fused cloud keeps all the terrain seen around the
        /// vehicle (the paper's eq. 2-3 accumulate every sweep), bounded by crop_radius and max_voxels: a
        /// limit here or in max_age_s is for scenes that move (a voxel is never cleared by a ray through it).
        int max_age_sweeps = 0;
        /// \brief A voxel last observed more than this before the newest sweep's stamp is dropped [s];
        /// 0 = no limit. Applies to sweeps added with a stamp.
        double max_age_s = 0.0;
        /// \brief The most voxels the fused cloud holds (> 0): the oldest are dropped first; a single sweep
        /// with more new voxels than this keeps only the first ones.
        std::size_t max_voxels = 1000000;

        // --- rasterisation (BevRasteriser) ---------------------------------------------------------------
        /// \brief Side of the square window [m] in which the local ground of a cell is looked for
        /// (rounded to an odd number of cells, at least 1). Larger than the obstacles to see past.
        double ground_window = 3.0;
        /// \brief Cells whose floor lies within this of the window's lowest floor count as ground [m],
        /// > 0; also the steepest slope read as ground: about ground_band / (ground_window / 2).
        double ground_band = 0.3;

        /// \brief The grid these options describe. \throws InputError when rows, cols or resolution are bad.
        BevGeometry geometry() const;

        /// \brief Empty when valid, else what is wrong, naming the field.
        std::string validate() const;
    };
}  // namespace trav::bev
