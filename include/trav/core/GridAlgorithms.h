#pragma once
/// \file
/// \brief Algorithms on grid layers: the exact Euclidean distance transform and exact line integrals of
/// a piecewise-constant field along segments.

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

    /// \brief Exact integral of a piecewise-constant field along the segment a -> b [m].
    ///
    /// The field has value `field(x, y)` inside cell (x, y) of `geometry` and `outside_value` off the grid.
    /// The segment is walked cell by cell (Amanatides & Woo), so the result is the exact line integral
    /// (sum over crossed cells of value * length inside the cell) [field units * m]; on a cell boundary
    /// the cell on the far side of the boundary counts, consistent with GridGeometry::cellOf. A field
    /// value of +infinity makes the integral +infinity when the segment has positive length in that cell.
    double segmentIntegral(const FloatLayer &field, const GridGeometry &geometry, const Eigen::Vector2d &a,
                           const Eigen::Vector2d &b, double outside_value);
}  // namespace trav
