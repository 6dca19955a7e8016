#pragma once
/// \file
/// \brief Private: HybridAStar's cost-aware 2D heuristic, a backward A* from the goal over a
/// PlanarCostGrid that runs lazily, only as far as the queried cells need (the "obstacle heuristic" of
/// Dolgov et al. 2008 and of nav2's Smac Hybrid-A*, made cost-aware).

#include "MonotoneQueue.h"

#include "trav/curves/PlanarCostGrid.h"

#include <ompl/base/PlannerTerminationCondition.h>

#include <cstddef>
#include <cstdint>
#include <vector>

namespace trav::planners::detail
{
    /// \brief Lower bounds of the cost-to-goal on an 8-connected planar grid.
    ///
    /// Edge (a, b) between 8-neighbours costs cos(pi/8) * L * min(c_a, c_b), L = r or sqrt(2) r [m] the
    /// distance of the cell centres, c the cells' minimum state costs [cost/m]; edges touching a blocked
    /// cell do not exist. The factor cos(pi/8) = 1 / max(octile / Euclidean) makes an 8-connected grid path
    /// between two cell centres never longer than the straight segment between them, and charging the
    /// cheaper of the two cells lets the grid path pass a cell the continuous path only clips at no extra
    /// cost, so the grid cost D(cell) does not exceed the cost of a continuous path from the cell centre
    /// to the goal cell centre through the same cells. lowerBound() subtracts what the two ends within
    /// their cells can save: (r / sqrt(2)) * (c_cell + c_goal_cell).
    ///
    /// The search runs from the goal towards the cell last queried (A* with the consistent heuristic
    /// cos(pi/8) * r * c_min * octile distance) and resumes, re-aimed at the new cell, whenever an unsettled
    /// cell is queried; settled values are exact grid distances, whatever the aim was.
    class ObstacleHeuristic
    {
    public:
        /// \brief Takes the grid (costs < 0 or NaN are read as 0, +inf as blocked), merged into blocks of
        /// `downsample` x `downsample` cells that cost the minimum of their cells (blocked only when all are):
        /// a coarser grid of lower bounds is still a grid of lower bounds, with 1 / downsample^2 the cells to
        /// settle (nav2 downsamples its obstacle heuristic by 2 for the same reason).
        void setGrid(const curves::PlanarCostGrid &grid, unsigned downsample = 1);
        bool empty() const
        {
            return size_x_ <= 0 || size_y_ <= 0;
        }
        /// \brief The working cell [m] (the grid's resolution times the downsampling).
        double resolution() const
        {
            return resolution_;
        }
        /// \brief True when every cell costs 0 (the heuristic would be 0 everywhere).
        bool allZero() const
        {
            return all_zero_;
        }
        /// \brief Starts a new search from the goal position (goal_x, goal_y) [m], aimed at (toward_x,
        /// toward_y) [m]. False, and every later lowerBound() is 0, when the goal lies outside the grid or in
        /// a blocked cell.
        bool reset(double goal_x, double goal_y, double toward_x, double toward_y);
        /// \brief A lower bound [cost units] of the cost from a state at (x, y) [m] to the goal: 0 outside
        /// the grid, in a blocked cell or when `ptc` stops the search; +infinity when the grid connects the
        /// cell to the goal cell by no path of unblocked cells (then no valid continuous path exists).
        double lowerBound(double x, double y, const ompl::base::PlannerTerminationCondition *ptc);
        /// \brief Cells settled since reset().
        std::size_t settledCount() const
        {
            return settled_;
        }

    private:
        // Queue entries are (f = g + aim, padded cell): the first time a cell is popped its g_ is final, and
        // retarget() recomputes f from g_. The working grid has a one-cell blocked border, so neighbour
        // loops need no bounds checks.

        int cellOf(double x, double y) const;  // padded index, or -1 outside the grid
        float aim(int cell) const;
        void retarget(int cell);
        bool expandUntilSettled(int cell, const ompl::base::PlannerTerminationCondition *ptc);

        int size_x_ = 0;  // cells of the source grid
        int size_y_ = 0;
        int stride_ = 0;  // size_x_ + 2
        double resolution_ = 0.0;
        double origin_x_ = 0.0;
        double origin_y_ = 0.0;
        std::vector<float> cost_;  // padded, [cost/m], +inf blocked (and the border)
        std::vector<std::int16_t> cx_;  // padded cell -> column / row (for the aim)
        std::vector<std::int16_t> cy_;
        float min_cost_ = 0.0F;  // smallest finite cell cost
        bool all_zero_ = true;
        float straight_ = 0.0F;  // cos(pi/8) * r
        float diagonal_ = 0.0F;  // cos(pi/8) * sqrt(2) r
        int offsets_[8] = {};

        bool active_ = false;
        int goal_cell_ = -1;
        int target_x_ = 0;
        int target_y_ = 0;
        std::vector<float> g_;
        std::vector<std::uint8_t> closed_;
        MonotoneQueue open_;
        std::vector<MonotoneQueue::Entry> retarget_scratch_;
        std::size_t settled_ = 0;
    };
}  // namespace trav::planners::detail
