#pragma once
/// \file
/// \brief Algorithms on grid layers: the exact Euclidean distance transform. (The exact line integral of a
/// cell field along a segment is trav/curves/SegmentIntegral.h: the objective and the planners share it.)

#include "trav/core/GridGeometry.h"
#include "trav/core/TraversabilityMap.h"

#include <Eigen/Core>

namespace trav
{
    /// \brief Exact Euclidean distance transform (Felzenszwalb & Huttenlocher 2012).
    ///
    /// \param blocked mask indexed (x, y); nonzero cells are the sources
    /// \param resolution cell edge [m]
    /// \return per cell, the distance [m] between its centre and the centre of the nearest blocked cell
    /// (0 on blocked cells); +infinity everywhere when no cell is blocked.
    FloatLayer euclideanDistanceTransform(const MaskLayer &blocked, double resolution);
}  // namespace trav
