#include "ObstacleHeuristic.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace trav::planners::detail
{
    namespace
    {
        constexpr float kInfF = std::numeric_limits<float>::infinity();
        constexpr double kInf = std::numeric_limits<double>::infinity();
        constexpr double kSqrt2 = 1.41421356237309504880;
    }  // namespace

    void ObstacleHeuristic::setGrid(const curves::PlanarCostGrid &grid, unsigned downsample)
    {
        active_ = false;
        open_.clear();
        const std::size_t expected = static_cast<std::size_t>(std::max(grid.size_x, 0)) *
                                     static_cast<std::size_t>(std::max(grid.size_y, 0));
        const int f = static_cast<int>(std::max(1U, downsample));
        const int coarse_x = grid.size_x > 0 ? (grid.size_x + f - 1) / f : 0;
        const int coarse_y = grid.size_y > 0 ? (grid.size_y + f - 1) / f : 0;
        if (grid.empty() || !(grid.resolution > 0.0) || grid.min_state_cost.size() != expected || coarse_x > 32000 ||
            coarse_y > 32000)
        {
            size_x_ = size_y_ = 0;
            cost_.clear();
            g_.clear();
            closed_.clear();
            return;
        }
        size_x_ = coarse_x;
        size_y_ = coarse_y;
        stride_ = size_x_ + 2;
        resolution_ = grid.resolution * f;
        origin_x_ = grid.origin_x;
        origin_y_ = grid.origin_y;
        // 1 / max over directions of (octile length / Euclidean length) = cos(pi / 8).
        const double scale = std::cos(M_PI / 8.0);
        straight_ = static_cast<float>(scale * resolution_);
        diagonal_ = static_cast<float>(scale * kSqrt2 * resolution_);
        const int offsets[8] = {1, -1, stride_, -stride_, stride_ + 1, stride_ - 1, -stride_ + 1, -stride_ - 1};
        std::copy(offsets, offsets + 8, offsets_);

        const std::size_t padded = static_cast<std::size_t>(stride_) * static_cast<std::size_t>(size_y_ + 2);
        cost_.assign(padded, kInfF);
        cx_.assign(padded, 0);
        cy_.assign(padded, 0);
        for (int y = 0; y < size_y_; ++y)
            for (int x = 0; x < size_x_; ++x)
            {
                const auto i = static_cast<std::size_t>((y + 1) * stride_ + x + 1);
                cx_[i] = static_cast<std::int16_t>(x);
                cy_[i] = static_cast<std::int16_t>(y);
            }
        for (int y = 0; y < grid.size_y; ++y)
            for (int x = 0; x < grid.size_x; ++x)
            {
                float c = grid.min_state_cost[static_cast<std::size_t>(y) * static_cast<std::size_t>(grid.size_x) +
                                              static_cast<std::size_t>(x)];
                if (std::isnan(c) || c < 0.0F)
                    c = 0.0F;
                float &coarse = cost_[static_cast<std::size_t>((y / f + 1) * stride_ + x / f + 1)];
                coarse = std::min(coarse, c);
            }
        float min_cost = kInfF;
        all_zero_ = true;  // no positive cost and nothing blocked inside: the bound would be 0 everywhere
        for (int y = 0; y < size_y_; ++y)
            for (int x = 0; x < size_x_; ++x)
            {
                const float c = cost_[static_cast<std::size_t>((y + 1) * stride_ + x + 1)];
                if (c != 0.0F)
                    all_zero_ = false;
                if (std::isfinite(c))
                    min_cost = std::min(min_cost, c);
            }
        min_cost_ = std::isfinite(min_cost) ? min_cost : 0.0F;
        g_.assign(padded, kInfF);
        closed_.assign(padded, 0);
    }

    int ObstacleHeuristic::cellOf(double x, double y) const
    {
        const double fx = std::floor((x - origin_x_) / resolution_);
        const double fy = std::floor((y - origin_y_) / resolution_);
        if (!(fx >= 0.0 && fy >= 0.0 && fx < size_x_ && fy < size_y_))
            return -1;
        return (static_cast<int>(fy) + 1) * stride_ + static_cast<int>(fx) + 1;
    }

    bool ObstacleHeuristic::reset(double goal_x, double goal_y, double toward_x, double toward_y)
    {
        active_ = false;
        open_.clear();
        settled_ = 0;
        if (empty())
            return false;
        std::fill(g_.begin(), g_.end(), kInfF);
        std::fill(closed_.begin(), closed_.end(), 0);
        goal_cell_ = cellOf(goal_x, goal_y);
        if (goal_cell_ < 0 || !std::isfinite(cost_[static_cast<std::size_t>(goal_cell_)]))
            return false;
        int toward = cellOf(toward_x, toward_y);
        if (toward < 0)
            toward = goal_cell_;
        target_x_ = cx_[static_cast<std::size_t>(toward)];
        target_y_ = cy_[static_cast<std::size_t>(toward)];
        g_[static_cast<std::size_t>(goal_cell_)] = 0.0F;
        open_.push(aim(goal_cell_), goal_cell_);
        active_ = true;
        return true;
    }

    float ObstacleHeuristic::aim(int cell) const
    {
        const int dx = std::abs(cx_[static_cast<std::size_t>(cell)] - target_x_);
        const int dy = std::abs(cy_[static_cast<std::size_t>(cell)] - target_y_);
        const int lo = std::min(dx, dy);
        const int hi = std::max(dx, dy);
        return min_cost_ * (straight_ * static_cast<float>(hi - lo) + diagonal_ * static_cast<float>(lo));
    }

    void ObstacleHeuristic::retarget(int cell)
    {
        target_x_ = cx_[static_cast<std::size_t>(cell)];
        target_y_ = cy_[static_cast<std::size_t>(cell)];
        // Drop entries of settled cells and queue the others again with the new aim (their keys may fall).
        retarget_scratch_.clear();
        open_.drainInto(retarget_scratch_);
        std::size_t kept = 0;
        for (const MonotoneQueue::Entry &e : retarget_scratch_)
            if (closed_[static_cast<std::size_t>(e.value)] == 0)
                retarget_scratch_[kept++] = {g_[static_cast<std::size_t>(e.value)] + aim(e.value), e.value};
        retarget_scratch_.resize(kept);
        open_.rebuild(retarget_scratch_);
    }

    bool ObstacleHeuristic::expandUntilSettled(int target, const ompl::base::PlannerTerminationCondition *ptc)
    {
        std::size_t pops = 0;
        float *const g = g_.data();
        const float *const cost = cost_.data();
        std::uint8_t *const closed = closed_.data();
        while (!open_.empty())
        {
            if (ptc != nullptr && (++pops & 4095U) == 0 && (*ptc)())
                return false;
            const int cell = open_.pop().value;
            if (closed[cell] != 0)
                continue;
            closed[cell] = 1;
            ++settled_;
            const float g_here = g[cell];
            const float c_here = cost[cell];
            for (int k = 0; k < 8; ++k)
            {
                const int n = cell + offsets_[k];
                const float c_there = cost[n];
                if (closed[n] != 0 || !(c_there < kInfF))
                    continue;
                const float candidate = g_here + (k < 4 ? straight_ : diagonal_) * std::min(c_here, c_there);
                if (candidate < g[n])
                {
                    g[n] = candidate;
                    open_.push(candidate + aim(n), n);
                }
            }
            if (cell == target)
                return true;
        }
        return closed[target] != 0;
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
            if (open_.empty())
                return kInf;  // the goal's component is fully settled and does not contain the cell
            if (cx_[ci] != target_x_ || cy_[ci] != target_y_)
                retarget(cell);
            if (!expandUntilSettled(cell, ptc))
                return (ptc != nullptr && (*ptc)()) ? 0.0 : kInf;
        }
        // float accumulation: take off a relative 1e-5 so rounding never lifts the bound.
        const double slack =
            (resolution_ / kSqrt2) * (static_cast<double>(cost_[ci]) + cost_[static_cast<std::size_t>(goal_cell_)]);
        return std::max(0.0, static_cast<double>(g_[ci]) * (1.0 - 1e-5) - slack);
    }
}  // namespace trav::planners::detail
