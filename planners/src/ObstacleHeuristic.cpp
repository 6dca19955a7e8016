#include "ObstacleHeuristic.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace trav::planners::detail
{
    namespace
    {
        constexpr double kInf = std::numeric_limits<double>::infinity();
        // 1 / max over directions of (octile length / Euclidean length) = cos(pi / 8).
        const double kOctileScale = std::cos(M_PI / 8.0);
        constexpr double kSqrt2 = 1.41421356237309504880;
    }  // namespace

    void ObstacleHeuristic::setGrid(curves::PlanarCostGrid grid)
    {
        active_ = false;
        heap_.clear();
        if (grid.empty() || !(grid.resolution > 0.0) ||
            grid.min_state_cost.size() != static_cast<std::size_t>(grid.size_x) * static_cast<std::size_t>(grid.size_y))
        {
            size_x_ = size_y_ = 0;
            cost_.clear();
            return;
        }
        size_x_ = grid.size_x;
        size_y_ = grid.size_y;
        resolution_ = grid.resolution;
        origin_x_ = grid.origin_x;
        origin_y_ = grid.origin_y;
        straight_ = kOctileScale * resolution_;
        diagonal_ = kOctileScale * kSqrt2 * resolution_;
        cost_.resize(grid.min_state_cost.size());
        min_cost_ = kInf;
        all_zero_ = true;
        for (std::size_t i = 0; i < cost_.size(); ++i)
        {
            const double c = grid.min_state_cost[i];
            cost_[i] = (std::isnan(c) || c < 0.0) ? 0.0 : c;
            if (std::isfinite(cost_[i]))
            {
                min_cost_ = std::min(min_cost_, cost_[i]);
                if (cost_[i] > 0.0)
                    all_zero_ = false;
            }
            else
                all_zero_ = false;
        }
        if (!std::isfinite(min_cost_))
            min_cost_ = 0.0;
        g_.assign(cost_.size(), kInf);
        closed_.assign(cost_.size(), 0);
    }

    int ObstacleHeuristic::cellOf(double x, double y) const
    {
        const double fx = std::floor((x - origin_x_) / resolution_);
        const double fy = std::floor((y - origin_y_) / resolution_);
        if (!(fx >= 0.0 && fy >= 0.0 && fx < size_x_ && fy < size_y_))
            return -1;
        return static_cast<int>(fy) * size_x_ + static_cast<int>(fx);
    }

    bool ObstacleHeuristic::reset(double goal_x, double goal_y, double toward_x, double toward_y)
    {
        active_ = false;
        heap_.clear();
        settled_ = 0;
        if (empty())
            return false;
        std::fill(g_.begin(), g_.end(), kInf);
        std::fill(closed_.begin(), closed_.end(), 0);
        goal_cell_ = cellOf(goal_x, goal_y);
        if (goal_cell_ < 0 || !std::isfinite(cost_[static_cast<std::size_t>(goal_cell_)]))
            return false;
        int toward = cellOf(toward_x, toward_y);
        if (toward < 0)
            toward = goal_cell_;
        target_x_ = toward % size_x_;
        target_y_ = toward / size_x_;
        g_[static_cast<std::size_t>(goal_cell_)] = 0.0;
        heap_.push_back({aim(goal_cell_), 0.0, goal_cell_});
        active_ = true;
        return true;
    }

    double ObstacleHeuristic::aim(int cell) const
    {
        const int dx = std::abs(cell % size_x_ - target_x_);
        const int dy = std::abs(cell / size_x_ - target_y_);
        const int lo = std::min(dx, dy);
        const int hi = std::max(dx, dy);
        return min_cost_ * (straight_ * (hi - lo) + diagonal_ * lo);
    }

    void ObstacleHeuristic::retarget(int cell)
    {
        target_x_ = cell % size_x_;
        target_y_ = cell / size_x_;
        for (Entry &e : heap_)
            e.f = e.g + aim(e.cell);
        std::make_heap(heap_.begin(), heap_.end(), EntryWorse{});
    }

    bool ObstacleHeuristic::expandUntilSettled(int target, const ompl::base::PlannerTerminationCondition *ptc)
    {
        const int offsets_x[8] = {1, -1, 0, 0, 1, 1, -1, -1};
        const int offsets_y[8] = {0, 0, 1, -1, 1, -1, 1, -1};
        std::size_t pops = 0;
        while (!heap_.empty())
        {
            if (ptc != nullptr && (++pops & 1023U) == 0 && (*ptc)())
                return false;
            std::pop_heap(heap_.begin(), heap_.end(), EntryWorse{});
            const Entry e = heap_.back();
            heap_.pop_back();
            const auto ci = static_cast<std::size_t>(e.cell);
            if (closed_[ci] != 0 || e.g > g_[ci])
                continue;
            closed_[ci] = 1;
            ++settled_;
            const int cx = e.cell % size_x_;
            const int cy = e.cell / size_x_;
            const double c_here = cost_[ci];
            for (int k = 0; k < 8; ++k)
            {
                const int nx = cx + offsets_x[k];
                const int ny = cy + offsets_y[k];
                if (nx < 0 || ny < 0 || nx >= size_x_ || ny >= size_y_)
                    continue;
                const int n = ny * size_x_ + nx;
                const auto ni = static_cast<std::size_t>(n);
                if (closed_[ni] != 0)
                    continue;
                const double c_there = cost_[ni];
                if (!std::isfinite(c_there))
                    continue;
                const double g = e.g + (k < 4 ? straight_ : diagonal_) * std::min(c_here, c_there);
                if (g < g_[ni])
                {
                    g_[ni] = g;
                    heap_.push_back({g + aim(n), g, n});
                    std::push_heap(heap_.begin(), heap_.end(), EntryWorse{});
                }
            }
            if (e.cell == target)
                return true;
        }
        return closed_[static_cast<std::size_t>(target)] != 0;
    }

    double ObstacleHeuristic::lowerBound(double x, double y, const ompl::base::PlannerTerminationCondition *ptc)
    {
        if (!active_)
            return 0.0;
        const int cell = cellOf(x, y);
        if (cell < 0)
            return 0.0;
        const auto ci = static_cast<std::size_t>(cell);
        if (!std::isfinite(cost_[ci]))
            return 0.0;  // inconsistent grid: the state is valid, its cell says blocked; stay admissible
        if (closed_[ci] == 0)
        {
            if (heap_.empty())
                return kInf;  // the goal's component is fully settled and does not contain the cell
            if (cell % size_x_ != target_x_ || cell / size_x_ != target_y_)
                retarget(cell);
            if (!expandUntilSettled(cell, ptc))
                return (ptc != nullptr && (*ptc)()) ? 0.0 : kInf;
        }
        const double slack =
            (resolution_ / kSqrt2) * (cost_[ci] + cost_[static_cast<std::size_t>(goal_cell_)]);
        return std::max(0.0, g_[ci] - slack);
    }
}  // namespace trav::planners::detail
