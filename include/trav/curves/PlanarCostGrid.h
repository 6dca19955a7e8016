#pragma once
/// \file
/// \brief An optional interface through which an OMPL optimization objective tells grid-based planners a
/// per-cell lower bound of its state cost. Knows only OMPL.
///
/// Hybrid-A*'s obstacle-aware heuristic needs costs on a 2D grid. A planner that sees an objective
/// implementing PlanarCostGridSource uses its grid; any other objective still works (the planner then
/// samples `stateCost()` at cell centres and blocks nothing).

#include <cstddef>
#include <limits>
#include <memory>
#include <vector>

namespace trav::curves
{
    /// \brief A lower bound of the state cost per planar cell. Cell (x, y) covers
    /// [origin_x + x r, origin_x + (x + 1) r) x [origin_y + y r, origin_y + (y + 1) r), r = resolution.
    struct PlanarCostGrid
    {
        double resolution = 0.0;  ///< cell edge [m]
        double origin_x = 0.0;    ///< lower-left corner of cell (0, 0) [m]
        double origin_y = 0.0;    ///< [m]
        int size_x = 0;           ///< cells along x
        int size_y = 0;           ///< cells along y
        /// \brief Row-major (index y * size_x + x): the smallest state cost [cost units per metre] of any
        /// state whose position lies in the cell; +infinity where no valid state can have its position.
        std::vector<float> min_state_cost;

        static constexpr float blocked() noexcept
        {
            return std::numeric_limits<float>::infinity();
        }
        bool empty() const noexcept
        {
            return size_x <= 0 || size_y <= 0;
        }
    };

    /// \brief Implemented by objectives (next to ompl::base::OptimizationObjective) that can give a planar
    /// cost grid. The grid must stay consistent with `stateCost()` of the objective it came from.
    class PlanarCostGridSource
    {
    public:
        virtual ~PlanarCostGridSource() = default;
        /// \brief The objective's cost grid, never null (an empty grid: none available); called by planners in
        /// setup(), again after clear(). An implementation returns the same object for as long as its costs do
        /// not change, so that a planner may keep what it derived from the grid while the pointer is the same
        /// (Hybrid-A*'s 2D heuristic does: rebuilding it for every query of an unchanged map was ~1/4 of a
        /// car query's time).
        virtual std::shared_ptr<const PlanarCostGrid> planarCostGrid() const = 0;
    };
}  // namespace trav::curves
