#include "CurveLengthTable.h"

#include <ompl/base/StateSpace.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace trav::planners::detail
{
    void CurveStateDeleter::operator()(ompl::base::State *s) const
    {
        if (curve != nullptr && s != nullptr)
            curve->space()->freeState(s);
    }

    void CurveLengthTable::reset()
    {
        origin_.reset();
        from_.reset();
        entries_ = ZeroedArray<float>();
        curve_.reset();
        cell_ = 0.0;
        bins_ = 0;
        bin_size_ = 0.0;
        half_width_ = 0;
        solved_ = 0;
        asked_ = 0;
    }

    bool CurveLengthTable::configure(const curves::PlanarCurveModel &curve, double cell, int bins, double reach)
    {
        if (curve.kind() == curves::CurveKind::Straight || !(cell > 0.0) || bins <= 0 || !(reach > 0.0) ||
            !std::isfinite(cell) || !std::isfinite(reach))
        {
            reset();
            return false;
        }
        // Entries per unit of half width w: (2w + 1) u values x (w + 1) v values x bins.
        const auto bytes = [bins](std::int64_t w) {
            return static_cast<double>(2 * w + 1) * static_cast<double>(w + 1) * bins * sizeof(float);
        };
        std::int64_t half_width = static_cast<std::int64_t>(std::ceil(reach / cell));
        if (bytes(half_width) > static_cast<double>(kMaxBytes))
        {
            // (2w + 1)(w + 1) ~ 2 w^2: start from the estimate, then step down to the exact fit.
            half_width = static_cast<std::int64_t>(std::sqrt(static_cast<double>(kMaxBytes) / (2.0 * bins * sizeof(float))));
            while (half_width > 0 && bytes(half_width) > static_cast<double>(kMaxBytes))
                --half_width;
        }
        if (half_width <= 0)
        {
            reset();
            return false;
        }
        const bool same = curve_ != nullptr && curve_->kind() == curve.kind() &&
                          curve_->turningRadius() == curve.turningRadius() && cell_ == cell && bins_ == bins &&
                          half_width <= half_width_;
        if (same)
            return true;

        reset();
        const std::size_t count = static_cast<std::size_t>(2 * half_width + 1) *
                                  static_cast<std::size_t>(half_width + 1) * static_cast<std::size_t>(bins);
        entries_ = ZeroedArray<float>(count);
        curve_ = std::make_unique<curves::PlanarCurveModel>(curve);
        from_ = std::unique_ptr<ompl::base::State, CurveStateDeleter>(curve_->space()->allocState(),
                                                                 CurveStateDeleter{curve_.get()});
        origin_ = std::unique_ptr<ompl::base::State, CurveStateDeleter>(curve_->space()->allocState(),
                                                                   CurveStateDeleter{curve_.get()});
        curves::setPose(origin_.get(), 0.0, 0.0, 0.0);
        cell_ = cell;
        bins_ = bins;
        bin_size_ = 2.0 * M_PI / bins;
        half_width_ = half_width;
        return true;
    }

    double CurveLengthTable::exactLength(double u, double v, double theta)
    {
        curves::setPose(from_.get(), u, v, theta);
        return curve_->length(from_.get(), origin_.get());
    }

    double CurveLengthTable::length(const curves::Pose2D &pose, const TrigPose &goal)
    {
        ++asked_;
        const double dx = pose.x - goal.x;
        const double dy = pose.y - goal.y;
        const double u = goal.c * dx + goal.s * dy;
        const double v = -goal.s * dx + goal.c * dy;
        const double theta = curves::wrapAngle(pose.yaw - goal.yaw);
        const double limit = (static_cast<double>(half_width_) + 0.5) * cell_;
        if (!(std::abs(u) < limit && std::abs(v) < limit))
            return exactLength(u, v, theta);

        const auto iu = static_cast<std::int64_t>(std::lround(u / cell_));
        auto iv = static_cast<std::int64_t>(std::lround(v / cell_));
        auto ith = static_cast<std::int64_t>(std::lround(theta / bin_size_)) % bins_;
        if (ith < 0)
            ith += bins_;
        if (iv < 0)
        {
            // The mirror image (v, theta) -> (-v, -theta) has the same length.
            iv = -iv;
            ith = (bins_ - ith) % bins_;
        }
        const std::size_t slot =
            (static_cast<std::size_t>(iu + half_width_) * static_cast<std::size_t>(half_width_ + 1) +
             static_cast<std::size_t>(iv)) *
                static_cast<std::size_t>(bins_) +
            static_cast<std::size_t>(ith);
        float &entry = entries_[slot];
        if (entry == 0.0F)
        {
            const double exact = exactLength(static_cast<double>(iu) * cell_, static_cast<double>(iv) * cell_,
                                             static_cast<double>(ith) * bin_size_);
            entry = std::max(static_cast<float>(exact), std::numeric_limits<float>::min());
            ++solved_;
        }
        return entry == std::numeric_limits<float>::min() ? 0.0 : static_cast<double>(entry);
    }
}  // namespace trav::planners::detail
