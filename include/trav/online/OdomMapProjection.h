#pragma once
/// \file
/// \brief From the vehicle-centred BEV to the map a planner plans on: traversability of the BEV's cells
/// resampled into an odom-aligned TraversabilityMap around the vehicle (nav2's rolling-window costmap).

#include "trav/bev/BevGeometry.h"
#include "trav/core/TraversabilityMap.h"

#include <Eigen/Geometry>
#include <opencv2/core.hpp>

#include <string>

namespace trav::online
{
    /// \brief The odom-frame grid a BEV is resampled into.
    struct OdomMapOptions
    {
        double resolution = 0.2;  ///< cell edge [m], > 0
        /// \brief Cells per side, > 0; the grid is centred on the vehicle and aligned with the odom axes,
        /// its origin snapped to whole cells so that consecutive maps share cell boundaries.
        int cells = 300;
        /// \brief Empty when valid, else what is wrong, naming the option.
        std::string validate() const;
    };

    /// \brief Resamples a BEV-layout traversability image into an odom-aligned map.
    ///
    /// Each map cell takes the BEV cell that contains its centre, seen from the vehicle at
    /// `T_odom_vehicle` (nearest neighbour: no blending of observed with unobserved cells). Map cells whose
    /// BEV cell is off the BEV or unobserved stay unobserved; lethal where `lethal` is non-zero.
    /// \param traversability CV_32F in the BEV layout of `bev`, values in [0, 1] where observed
    /// \param observed, lethal CV_8UC1 in that layout (non-zero = set); `lethal` may be empty (none)
    /// \throws InputError for sizes or types that do not match `bev`, a non-finite pose, or a traversability
    /// outside [0, 1] (or not finite) in an observed cell (naming the cell).
    TraversabilityMap projectToOdom(const cv::Mat &traversability, const cv::Mat &observed, const cv::Mat &lethal,
                                    const bev::BevGeometry &bev, const Eigen::Isometry3d &T_odom_vehicle,
                                    const OdomMapOptions &options = {});
}  // namespace trav::online
