#include "trav/curves/RobustDubinsStateSpace.h"

#include <array>
#include <cmath>
#include <limits>

namespace trav::curves
{
    namespace ob = ompl::base;
    using ompl_compat::DubinsPath;

    namespace
    {
        constexpr double kTwoPi = 2.0 * M_PI;
        constexpr double kEps = 1e-6;    // OMPL's DUBINS_EPS
        constexpr double kZero = -1e-7;  // OMPL's DUBINS_ZERO: a word whose square term is this close to 0 exists

        // Wraps to [0, 2 pi), with values a round-off away from 0 or 2 pi snapped to 0: a state on a
        // Dubins path must not see a full extra turn in its first segment (as in later OMPL releases).
        double mod2pi(double x)
        {
            if (x < 0.0 && x > kZero)
                return 0.0;
            const double wrapped = x - kTwoPi * std::floor(x / kTwoPi);
            return kTwoPi - wrapped < 0.5 * kEps ? 0.0 : wrapped;
        }

        // The six words in normalised coordinates (distance d in radii, start / goal headings alpha /
        // beta relative to the line between them). Each returns false when the word does not exist.
        // Formulas of Shkel & Lumelsky (2001), as in OMPL (CCC middle arc 2 pi - acos), minus its asserts.
        struct Word
        {
            std::size_t type = 0;  // index into DubinsStateSpace::dubinsPathType
            double t = 0.0, p = 0.0, q = 0.0;
        };

        bool lsl(double d, double a, double b, Word &w)
        {
            const double ca = std::cos(a), sa = std::sin(a), cb = std::cos(b), sb = std::sin(b);
            const double tmp = 2.0 + d * d - 2.0 * (ca * cb + sa * sb - d * (sa - sb));
            if (tmp < kZero)
                return false;
            const double theta = std::atan2(cb - ca, d + sa - sb);
            w = {0, mod2pi(-a + theta), std::sqrt(std::max(tmp, 0.0)), mod2pi(b - theta)};
            return true;
        }

        bool rsr(double d, double a, double b, Word &w)
        {
            const double ca = std::cos(a), sa = std::sin(a), cb = std::cos(b), sb = std::sin(b);
            const double tmp = 2.0 + d * d - 2.0 * (ca * cb + sa * sb - d * (sb - sa));
            if (tmp < kZero)
                return false;
            const double theta = std::atan2(ca - cb, d - sa + sb);
            w = {1, mod2pi(a - theta), std::sqrt(std::max(tmp, 0.0)), mod2pi(-b + theta)};
            return true;
        }

        bool rsl(double d, double a, double b, Word &w)
        {
            const double ca = std::cos(a), sa = std::sin(a), cb = std::cos(b), sb = std::sin(b);
            const double tmp = d * d - 2.0 + 2.0 * (ca * cb + sa * sb - d * (sa + sb));
            if (tmp < kZero)
                return false;
            const double p = std::sqrt(std::max(tmp, 0.0));
            const double theta = std::atan2(ca + cb, d - sa - sb) - std::atan2(2.0, p);
            w = {2, mod2pi(a - theta), p, mod2pi(b - theta)};
            return true;
        }

        bool lsr(double d, double a, double b, Word &w)
        {
            const double ca = std::cos(a), sa = std::sin(a), cb = std::cos(b), sb = std::sin(b);
            const double tmp = -2.0 + d * d + 2.0 * (ca * cb + sa * sb + d * (sa + sb));
            if (tmp < kZero)
                return false;
            const double p = std::sqrt(std::max(tmp, 0.0));
            const double theta = std::atan2(-ca - cb, d + sa + sb) - std::atan2(-2.0, p);
            w = {3, mod2pi(-a + theta), p, mod2pi(-b + theta)};
            return true;
        }

        bool rlr(double d, double a, double b, Word &w)
        {
            const double ca = std::cos(a), sa = std::sin(a), cb = std::cos(b), sb = std::sin(b);
            const double tmp = 0.125 * (6.0 - d * d + 2.0 * (ca * cb + sa * sb + d * (sa - sb)));
            if (std::abs(tmp) >= 1.0)
                return false;
            const double p = kTwoPi - std::acos(tmp);  // the middle arc of a CCC word is longer than pi
            const double theta = std::atan2(ca - cb, d - sa + sb);
            const double t = mod2pi(a - theta + 0.5 * p);
            w = {4, t, p, mod2pi(a - b - t + p)};
            return true;
        }

        bool lrl(double d, double a, double b, Word &w)
        {
            const double ca = std::cos(a), sa = std::sin(a), cb = std::cos(b), sb = std::sin(b);
            const double tmp = 0.125 * (6.0 - d * d + 2.0 * (ca * cb + sa * sb - d * (sa - sb)));
            if (std::abs(tmp) >= 1.0)
                return false;
            const double p = kTwoPi - std::acos(tmp);  // the middle arc of a CCC word is longer than pi
            const double theta = std::atan2(-ca + cb, d + sa - sb);
            const double t = mod2pi(-a + theta + 0.5 * p);
            w = {5, t, p, mod2pi(b - a - t + p)};
            return true;
        }

        DubinsPath shortestWord(double d, double alpha, double beta)
        {
            if (d < 1e-6 && std::abs(alpha - beta) < 1e-6)
                return ompl_compat::makeDubinsPath(0, 0.0, d, 0.0);
            using WordFn = bool (*)(double, double, double, Word &);
            constexpr std::array<WordFn, 6> words = {lsl, rsr, rsl, lsr, rlr, lrl};
            Word best;
            double best_length = std::numeric_limits<double>::infinity();
            for (const WordFn word : words)
            {
                Word w;
                if (word(d, alpha, beta, w) && w.t + w.p + w.q < best_length)
                {
                    best = w;
                    best_length = w.t + w.p + w.q;
                }
            }
            if (!std::isfinite(best_length))
                return DubinsPath();  // cannot happen for finite input: LSL or RSR always exists
            return ompl_compat::makeDubinsPath(best.type, best.t, best.p, best.q);
        }
    }  // namespace

    RobustDubinsStateSpace::RobustDubinsStateSpace(double turning_radius) : ompl_compat::DubinsStateSpaceBase(turning_radius, false)
    {
        setName("RobustDubins" + getName());
    }

    DubinsPath RobustDubinsStateSpace::shortestPath(const ob::State *from, const ob::State *to) const
    {
        const auto *s1 = from->as<StateType>();
        const auto *s2 = to->as<StateType>();
        const double dx = s2->getX() - s1->getX();
        const double dy = s2->getY() - s1->getY();
        const double d = std::sqrt(dx * dx + dy * dy) / rho_;
        const double th = std::atan2(dy, dx);
        return shortestWord(d, mod2pi(s1->getYaw() - th), mod2pi(s2->getYaw() - th));
    }

    double RobustDubinsStateSpace::distance(const ob::State *state1, const ob::State *state2) const
    {
        return rho_ * shortestPath(state1, state2).length();
    }

    void RobustDubinsStateSpace::interpolate(const ob::State *from, const ob::State *to, double t, ob::State *state) const
    {
        bool first_time = true;
        DubinsPath path;
        interpolate(from, to, t, first_time, path, state);
    }

    void RobustDubinsStateSpace::interpolate(const ob::State *from, const ob::State *to, double t, bool &first_time,
                                             DubinsPath &path, ob::State *state) const
    {
        if (first_time)
        {
            if (t >= 1.0)
            {
                copyState(state, to);
                return;
            }
            copyState(state, from);
            if (t <= 0.0)
                return;
            path = shortestPath(from, to);
            first_time = false;
        }
        interpolateAlong(from, path, t, state);
    }
}  // namespace trav::curves
