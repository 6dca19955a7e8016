#include "CurveLengthTable.h"

#include "KeyHash.h"

#include <ompl/base/StateSpace.h>

#include <cmath>

namespace trav::planners::detail
{
    namespace
    {
        constexpr std::int64_t kLateralBits = 21;  // |u|, v < 2^20 cells
        constexpr std::int64_t kLateralLimit = std::int64_t{1} << (kLateralBits - 1);
        constexpr std::size_t kInitialSlots = std::size_t{1} << 12;
    }  // namespace

    void CurveStateDeleter::operator()(ompl::base::State *s) const
    {
        if (curve != nullptr && s != nullptr)
            curve->space()->freeState(s);
    }

    void CurveLengthTable::reset()
    {
        origin_.reset();
        from_.reset();
        curve_.reset();
        slots_.clear();
        cell_ = 0.0;
        bins_ = 0;
        bin_size_ = 0.0;
        solved_ = 0;
        asked_ = 0;
    }

    bool CurveLengthTable::configure(const curves::PlanarCurveModel &curve, double cell, int bins)
    {
        if (curve.kind() == curves::CurveKind::Straight || !(cell > 0.0) || !std::isfinite(cell) || bins <= 0 ||
            bins >= (1 << 12))
        {
            reset();
            return false;
        }
        if (curve_ != nullptr && curve_->kind() == curve.kind() && curve_->turningRadius() == curve.turningRadius() &&
            cell_ == cell && bins_ == bins)
            return true;
        reset();
        curve_ = std::make_unique<curves::PlanarCurveModel>(curve);
        from_ = std::unique_ptr<ompl::base::State, CurveStateDeleter>(curve_->space()->allocState(),
                                                                      CurveStateDeleter{curve_.get()});
        origin_ = std::unique_ptr<ompl::base::State, CurveStateDeleter>(curve_->space()->allocState(),
                                                                        CurveStateDeleter{curve_.get()});
        curves::setPose(origin_.get(), 0.0, 0.0, 0.0);
        cell_ = cell;
        bins_ = bins;
        bin_size_ = 2.0 * M_PI / bins;
        slots_.assign(kInitialSlots, Slot{});
        return true;
    }

    double CurveLengthTable::exactLength(double u, double v, double theta)
    {
        curves::setPose(from_.get(), u, v, theta);
        return curve_->length(from_.get(), origin_.get());
    }

    void CurveLengthTable::grow()
    {
        std::vector<Slot> old(slots_.size() * 2);
        old.swap(slots_);
        const std::size_t mask = slots_.size() - 1;
        for (const Slot &slot : old)
        {
            if (slot.key == 0)
                continue;
            std::size_t i = mixKey(slot.key) & mask;
            while (slots_[i].key != 0)
                i = (i + 1) & mask;
            slots_[i] = slot;
        }
    }

    double CurveLengthTable::length(const curves::Pose2D &pose, const TrigPose &goal)
    {
        ++asked_;
        const double dx = pose.x - goal.x;
        const double dy = pose.y - goal.y;
        const double u = goal.c * dx + goal.s * dy;
        const double v = -goal.s * dx + goal.c * dy;
        const double theta = curves::wrapAngle(pose.yaw - goal.yaw);
        const double limit = (static_cast<double>(kLateralLimit) - 1.0) * cell_;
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
        const std::uint64_t key =
            ((static_cast<std::uint64_t>(iu + kLateralLimit) << kLateralBits | static_cast<std::uint64_t>(iv)) << 12U |
             static_cast<std::uint64_t>(ith)) +
            1U;
        std::size_t mask = slots_.size() - 1;
        std::size_t i = mixKey(key) & mask;
        while (slots_[i].key != 0)
        {
            if (slots_[i].key == key)
                return slots_[i].length;
            i = (i + 1) & mask;
        }
        if (solved_ >= kMaxEntries)
            return exactLength(u, v, theta);  // full: this pose unrounded, as beyond the table
        const auto stored = static_cast<float>(exactLength(static_cast<double>(iu) * cell_,
                                                           static_cast<double>(iv) * cell_,
                                                           static_cast<double>(ith) * bin_size_));
        if (2 * (solved_ + 1) > slots_.size())
        {
            grow();
            mask = slots_.size() - 1;
            i = mixKey(key) & mask;
            while (slots_[i].key != 0)
                i = (i + 1) & mask;
        }
        slots_[i] = {key, stored};
        ++solved_;
        return stored;
    }
}  // namespace trav::planners::detail
