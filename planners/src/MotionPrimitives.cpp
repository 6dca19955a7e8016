#include "MotionPrimitives.h"

#include <algorithm>
#include <cmath>

namespace trav::planners::detail
{
    bool MotionPrimitiveSet::build(double step, double min_radius, unsigned curvature_count, unsigned heading_bins,
                                   bool reverse)
    {
        primitives_.clear();
        heading_bins_ = heading_bins;
        bin_size_ = 2.0 * M_PI / heading_bins;
        const unsigned max_bins = std::max(1U, heading_bins / 2);
        bool fits = true;

        std::vector<MotionPrimitive> forward;
        MotionPrimitive straight;
        straight.dx = step;
        straight.length = step;
        forward.push_back(straight);
        for (unsigned j = curvature_count; j >= 1; --j)
        {
            // j = count: the tightest arc (min_radius); smaller j: gentler arcs.
            const double radius = min_radius * curvature_count / j;
            unsigned bins = max_bins;
            if (step < 2.0 * radius)
            {
                const double needed = 2.0 * std::asin(step / (2.0 * radius));
                bins = static_cast<unsigned>(std::ceil(needed / bin_size_ - 1e-9));
                bins = std::clamp(bins, 1U, max_bins);
            }
            else if (j == curvature_count)
                fits = false;
            const double angle = bins * bin_size_;
            MotionPrimitive left;
            left.dx = radius * std::sin(angle);
            left.dy = radius * (1.0 - std::cos(angle));
            left.bins = static_cast<int>(bins);
            left.turn = true;
            left.radius = radius;
            left.length = radius * angle;
            MotionPrimitive right = left;
            right.dy = -left.dy;
            right.bins = -left.bins;
            forward.push_back(left);
            forward.push_back(right);
        }
        primitives_ = forward;
        if (reverse)
        {
            for (const MotionPrimitive &f : forward)
            {
                // Reversing mirrors the motion along the heading: steering left while reversing turns clockwise.
                MotionPrimitive r = f;
                r.dx = -f.dx;
                r.bins = -f.bins;
                r.reverse = true;
                primitives_.push_back(r);
            }
        }
        return fits;
    }

    void MotionPrimitiveSet::tabulate(double heading_offset, std::vector<PrimitiveDelta> &out) const
    {
        const std::size_t count = primitives_.size();
        out.resize(static_cast<std::size_t>(heading_bins_) * count);
        for (unsigned k = 0; k < heading_bins_; ++k)
        {
            const double yaw = heading_offset + k * bin_size_;
            const double c = std::cos(yaw);
            const double s = std::sin(yaw);
            for (std::size_t p = 0; p < count; ++p)
            {
                const MotionPrimitive &m = primitives_[p];
                out[k * count + p] = {m.dx * c - m.dy * s, m.dx * s + m.dy * c};
            }
        }
    }
}  // namespace trav::planners::detail
