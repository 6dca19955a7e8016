#include "PrimitiveTables.h"

#include <algorithm>
#include <cmath>

namespace trav::planners::detail
{
    namespace
    {
        /// The primitive's pose at fraction t of its length, in the frame of its start (heading 0).
        PoseOffset localPose(const MotionPrimitive &m, double bin_size, double t, bool chord)
        {
            PoseOffset o;
            o.dyaw = m.bins * bin_size * t;
            if (chord || !m.turn)
            {
                o.dx = m.dx * t;
                o.dy = m.dy * t;
                return o;
            }
            const double angle = std::abs(m.bins) * bin_size * t;
            const double side = ((m.bins > 0) != m.reverse) ? 1.0 : -1.0;  // steering left or right
            o.dx = (m.reverse ? -1.0 : 1.0) * m.radius * std::sin(angle);
            o.dy = side * m.radius * (1.0 - std::cos(angle));
            return o;
        }

        PoseOffset rotate(const PoseOffset &o, double c, double s)
        {
            return {o.dx * c - o.dy * s, o.dx * s + o.dy * c, o.dyaw};
        }

        std::size_t segmentCount(double by_length, double by_yaw)
        {
            return static_cast<std::size_t>(std::max(1.0, std::ceil(std::max(by_length, by_yaw) - 1e-9)));
        }
    }  // namespace

    void PrimitiveTables::build(const MotionPrimitiveSet &prims, double heading_offset, const Config &config)
    {
        const std::vector<MotionPrimitive> &list = prims.primitives();
        primitive_count_ = list.size();
        const unsigned bins = prims.headingBins();
        const double bin_size = prims.binSize();
        const bool chord = config.kind == curves::CurveKind::Straight;
        cost_ok_.assign(primitive_count_, 0);
        check_ok_.assign(primitive_count_, 0);
        cost_scale_.assign(primitive_count_, 1.0);

        // Per primitive: the local poses of the cost polyline and of the checked states.
        std::vector<std::vector<PoseOffset>> cost_local(primitive_count_);
        std::vector<std::vector<PoseOffset>> check_local(primitive_count_);
        for (std::size_t p = 0; p < primitive_count_; ++p)
        {
            const MotionPrimitive &m = list[p];
            const double turn = std::abs(m.bins) * bin_size;
            const bool known = chord ? turn < M_PI - 1e-9
                                     : (!m.turn || (std::abs(m.radius - config.space_radius) <=
                                                        1e-9 * std::max(1.0, config.space_radius) &&
                                                    turn <= M_PI / 2 + 1e-12));
            if (!known)
                continue;
            const double chord_length = std::hypot(m.dx, m.dy);
            const double curve_length = chord ? chord_length : m.length;
            if (!(curve_length > 0.0))
                continue;
            if (config.cost_step > 0.0)
            {
                // SE2: the objective integrates the one chord; curves: sample() at the integration step.
                const std::size_t segments = chord ? 1 : segmentCount(curve_length / config.cost_step, 0.0);
                double chords = 0.0;
                PoseOffset previous;
                for (std::size_t i = 0; i <= segments; ++i)
                {
                    const PoseOffset o = localPose(m, bin_size, static_cast<double>(i) / segments, chord);
                    if (i > 0)
                        chords += std::hypot(o.dx - previous.dx, o.dy - previous.dy);
                    cost_local[p].push_back(o);
                    previous = o;
                }
                cost_scale_[p] = chord ? 1.0 : curve_length / chords;
                cost_ok_[p] = 1;
            }
            if (config.check_step > 0.0 && config.check_yaw_step > 0.0)
            {
                const std::size_t segments =
                    segmentCount(curve_length / config.check_step, chord ? turn / config.check_yaw_step : 0.0);
                for (std::size_t i = 1; i <= segments; ++i)
                    check_local[p].push_back(localPose(m, bin_size, static_cast<double>(i) / segments, chord));
                check_ok_[p] = 1;
            }
        }

        const std::size_t slots = static_cast<std::size_t>(bins) * primitive_count_;
        cost_.clear();
        check_.clear();
        cost_begin_.assign(slots + 1, 0);
        check_begin_.assign(slots + 1, 0);
        for (unsigned k = 0; k < bins; ++k)
        {
            const double yaw = heading_offset + k * bin_size;
            const double c = std::cos(yaw);
            const double s = std::sin(yaw);
            for (std::size_t p = 0; p < primitive_count_; ++p)
            {
                const std::size_t slot = k * primitive_count_ + p;
                cost_begin_[slot] = cost_.size();
                check_begin_[slot] = check_.size();
                for (const PoseOffset &o : cost_local[p])
                    cost_.push_back(rotate(o, c, s));
                for (const PoseOffset &o : check_local[p])
                    check_.push_back(rotate(o, c, s));
            }
        }
        cost_begin_[slots] = cost_.size();
        check_begin_[slots] = check_.size();
    }

    double PrimitiveTables::cost(const curves::PlanarCostField &field, double x, double y, int k, std::size_t p) const
    {
        const std::size_t slot = static_cast<std::size_t>(k) * primitive_count_ + p;
        const PoseOffset *pts = cost_.data() + cost_begin_[slot];
        const std::size_t n = cost_begin_[slot + 1] - cost_begin_[slot];
        double integral = 0.0;
        for (std::size_t i = 1; i < n; ++i)
            integral += curves::segmentIntegral(field, x + pts[i - 1].dx, y + pts[i - 1].dy, x + pts[i].dx, y + pts[i].dy);
        return integral * cost_scale_[p];
    }

    namespace
    {
        double mod2pi(double a)
        {
            const double two_pi = 2.0 * M_PI;
            a = std::fmod(a, two_pi);
            return a < 0.0 ? a + two_pi : a;
        }
    }  // namespace

    double curveLengthUpperBound(const TrigPose &a, const TrigPose &b, double r, bool reverse)
    {
        // LSL: counter-clockwise circles left of each pose; the straight runs parallel to the centres.
        const double lx = (b.x - r * b.s) - (a.x - r * a.s);
        const double ly = (b.y + r * b.c) - (a.y + r * a.c);
        const double lpsi = std::atan2(ly, lx);
        const double lnorm = std::hypot(lx, ly);
        // RSR: clockwise circles right of each pose.
        const double rx = (b.x + r * b.s) - (a.x + r * a.s);
        const double ry = (b.y - r * b.c) - (a.y - r * a.c);
        const double rpsi = std::atan2(ry, rx);
        const double rnorm = std::hypot(rx, ry);
        double bound = std::min(lnorm + r * (mod2pi(lpsi - a.yaw) + mod2pi(b.yaw - lpsi)),
                                rnorm + r * (mod2pi(a.yaw - rpsi) + mod2pi(rpsi - b.yaw)));
        if (reverse)
        {
            // Driving backwards with heading h is driving forwards with heading h + pi: its left circles are
            // the forward right ones and vice versa, so the centres (and straight directions) are shared.
            const double ay = a.yaw + M_PI;
            const double by = b.yaw + M_PI;
            bound = std::min({bound, rnorm + r * (mod2pi(rpsi - ay) + mod2pi(by - rpsi)),
                              lnorm + r * (mod2pi(ay - lpsi) + mod2pi(lpsi - by))});
        }
        return bound;
    }
}  // namespace trav::planners::detail
