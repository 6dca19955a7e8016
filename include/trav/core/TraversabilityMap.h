#pragma once
/// \file
/// \brief The traversability map: a grid with a probability layer, an observed mask and a lethal mask.

#include "trav/core/GridGeometry.h"

#include <Eigen/Core>

#include <cstdint>
#include <optional>
#include <string>

namespace trav
{
    /// \brief One layer of a map: element (x, y) is cell CellIndex{x, y}. Storage is column-major, so the
    /// flat index of (x, y) equals GridGeometry::linearIndex (rows of the world, bottom first).
    using FloatLayer = Eigen::Array<float, Eigen::Dynamic, Eigen::Dynamic>;
    /// \brief A boolean layer (0 or 1), indexed like FloatLayer.
    using MaskLayer = Eigen::Array<std::uint8_t, Eigen::Dynamic, Eigen::Dynamic>;

    /// \brief What a lookup at a world point finds.
    struct CellState
    {
        bool on_grid = false;      ///< the point lies on the grid
        bool observed = false;     ///< the cell has been observed (false off the grid)
        bool lethal = false;       ///< the cell is marked lethal (false off the grid)
        float probability = 0.0F;  ///< traversability probability in [0, 1] (0 where not observed)
    };

    /// \brief A traversability map: per cell a traversability probability p in [0, 1] (1 = surely
    /// traversable), whether the cell was observed, and whether it is lethal (an obstacle).
    ///
    /// Lookup policy: a world point belongs to the cell that contains it (GridGeometry::cellOf), so
    /// lookups are exact at cell centres and piecewise constant between them. Off the grid a lookup
    /// reports `on_grid = false, observed = false, lethal = false`: the world beyond the map is unknown,
    /// and what unknown means (forbidden, or allowed at a cost) is the planner layer's policy. Cells that
    /// are not observed carry probability 0 and are never lethal.
    class TraversabilityMap
    {
    public:
        /// \brief A 1 x 1 unobserved map.
        TraversabilityMap();
        /// \brief A map with the given geometry, every cell unobserved.
        explicit TraversabilityMap(const GridGeometry &geometry);

        const GridGeometry &geometry() const
        {
            return geometry_;
        }

        /// \name Cell access (the cell must be on the grid: a cell off it is the caller's bug, std::out_of_range)
        /// @{
        float probability(const CellIndex &cell) const;
        bool observed(const CellIndex &cell) const;
        bool lethal(const CellIndex &cell) const;
        /// \brief Marks a cell observed with traversability probability p in [0, 1] (finite) and a lethal
        /// flag. \throws InputError for p outside [0, 1] or NaN (a value from data); std::out_of_range for a
        /// cell off the grid.
        void setObserved(const CellIndex &cell, float probability, bool lethal = false);
        /// \brief Marks a cell unobserved (probability 0, not lethal).
        void setUnobserved(const CellIndex &cell);
        /// @}

        /// \brief The cell containing a world point [m], by the lookup policy above.
        CellState at(const Eigen::Vector2d &point) const;

        /// \brief Bilinear interpolation of the probability between the centres of observed cells around
        /// a world point [m]; exact at cell centres. Unobserved neighbours are left out and the weights
        /// renormalised; std::nullopt when no neighbour is observed or the point is off the grid.
        std::optional<float> interpolatedProbability(const Eigen::Vector2d &point) const;

        /// \name Whole layers, indexed (x, y)
        /// @{
        const FloatLayer &probabilityLayer() const
        {
            return probability_;
        }
        const MaskLayer &observedLayer() const
        {
            return observed_;
        }
        const MaskLayer &lethalLayer() const
        {
            return lethal_;
        }
        /// @}

        /// \brief Replaces all three layers at once. Sizes must match the geometry, probabilities of
        /// observed cells must lie in [0, 1]; unobserved cells are normalised (p = 0, not lethal).
        /// \throws InputError naming the layer and the first bad cell.
        void setLayers(FloatLayer probability, MaskLayer observed, MaskLayer lethal);

        /// \brief Number of observed cells.
        std::size_t observedCount() const;

    private:
        void requireOnGrid(const CellIndex &cell, const char *what) const;

        GridGeometry geometry_;
        FloatLayer probability_;
        MaskLayer observed_;
        MaskLayer lethal_;
    };
}  // namespace trav
