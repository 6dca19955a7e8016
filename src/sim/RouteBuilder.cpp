#include "RouteBuilder.h"

#include "Units.h"
#include "WorldData.h"

#include <cmath>
#include <limits>
#include <stdexcept>

namespace trav::sim::detail
{
    namespace
    {
        constexpr int kWaypoints = 9;
        constexpr int kSplineSamplesPerSegment = 64;
        constexpr int kMaxSmoothingPasses = 200;
        constexpr int kAttempts = 20;

        using Polyline = std::vector<Eigen::Vector2d>;

        Eigen::Vector2d catmullRom(const Eigen::Vector2d &p0, const Eigen::Vector2d &p1, const Eigen::Vector2d &p2,
                                   const Eigen::Vector2d &p3, double t)
        {
            const double t2 = t * t;
            const double t3 = t2 * t;
            return 0.5 * ((2.0 * p1) + (p2 - p0) * t + (2.0 * p0 - 5.0 * p1 + 4.0 * p2 - p3) * t2 +
                          (3.0 * p1 - p0 - 3.0 * p2 + p3) * t3);
        }

        Polyline randomWaypoints(Random &random, double radius, double wobble)
        {
            Polyline waypoints;
            const double spacing = kTwoPi / kWaypoints;
            const double phase = random.uniform(0.0, kTwoPi);
            for (int i = 0; i < kWaypoints; ++i)
            {
                const double angle = phase + i * spacing + random.uniform(-0.25, 0.25) * spacing;
                const double r = radius * (1.0 + wobble * random.uniform(-1.0, 1.0));
                waypoints.emplace_back(r * std::cos(angle), r * std::sin(angle));
            }
            return waypoints;
        }

        Polyline closedSpline(const Polyline &waypoints)
        {
            const int n = static_cast<int>(waypoints.size());
            Polyline dense;
            for (int i = 0; i < n; ++i)
            {
                const auto &p0 = waypoints[static_cast<std::size_t>((i + n - 1) % n)];
                const auto &p1 = waypoints[static_cast<std::size_t>(i)];
                const auto &p2 = waypoints[static_cast<std::size_t>((i + 1) % n)];
                const auto &p3 = waypoints[static_cast<std::size_t>((i + 2) % n)];
                for (int k = 0; k < kSplineSamplesPerSegment; ++k)
                    dense.push_back(catmullRom(p0, p1, p2, p3, static_cast<double>(k) / kSplineSamplesPerSegment));
            }
            return dense;
        }

        double closedLength(const Polyline &points)
        {
            double length = 0.0;
            for (std::size_t i = 0; i < points.size(); ++i)
                length += (points[(i + 1) % points.size()] - points[i]).norm();
            return length;
        }

        /// Points every length / round(length * kRouteSamplesPerMetre) along the closed polyline.
        Polyline resampleClosed(const Polyline &points)
        {
            const double length = closedLength(points);
            const int count = std::max(16, static_cast<int>(std::lround(length * kRouteSamplesPerMetre)));
            const double spacing = length / count;
            Polyline out;
            out.reserve(static_cast<std::size_t>(count));
            std::size_t segment = 0;
            double segment_start = 0.0;
            for (int k = 0; k < count; ++k)
            {
                const double s = k * spacing;
                double segment_length = (points[(segment + 1) % points.size()] - points[segment]).norm();
                while (segment_start + segment_length < s && segment + 1 < points.size())
                {
                    segment_start += segment_length;
                    ++segment;
                    segment_length = (points[(segment + 1) % points.size()] - points[segment]).norm();
                }
                const double u =
                    segment_length > 0.0 ? std::clamp((s - segment_start) / segment_length, 0.0, 1.0) : 0.0;
                out.push_back(points[segment] + u * (points[(segment + 1) % points.size()] - points[segment]));
            }
            return out;
        }

        Polyline smoothClosed(const Polyline &points)
        {
            const std::size_t n = points.size();
            Polyline out(n);
            for (std::size_t i = 0; i < n; ++i)
                out[i] = 0.25 * points[(i + n - 1) % n] + 0.5 * points[i] + 0.25 * points[(i + 1) % n];
            return out;
        }

        /// Signed curvature of the circle through three points (left turn positive).
        double threePointCurvature(const Eigen::Vector2d &a, const Eigen::Vector2d &b, const Eigen::Vector2d &c)
        {
            const Eigen::Vector2d ab = b - a;
            const Eigen::Vector2d bc = c - b;
            const Eigen::Vector2d ac = c - a;
            const double cross = ab.x() * bc.y() - ab.y() * bc.x();
            const double denominator = ab.norm() * bc.norm() * ac.norm();
            return denominator > 0.0 ? 2.0 * cross / denominator : 0.0;
        }
    }  // namespace

    Route finishRoute(const std::vector<Eigen::Vector2d> &points, double half_width)
    {
        Route route;
        route.half_width = half_width;
        const std::size_t n = points.size();
        double s = 0.0;
        double max_curvature = 0.0;
        for (std::size_t i = 0; i < n; ++i)
        {
            const Eigen::Vector2d &previous = points[(i + n - 1) % n];
            const Eigen::Vector2d &next = points[(i + 1) % n];
            RoutePoint point;
            point.xy = points[i];
            point.s = s;
            point.heading = std::atan2(next.y() - previous.y(), next.x() - previous.x());
            point.curvature = threePointCurvature(previous, points[i], next);
            max_curvature = std::max(max_curvature, std::abs(point.curvature));
            route.points.push_back(point);
            s += (next - points[i]).norm();
        }
        route.length = s;
        route.min_radius = max_curvature > 0.0 ? 1.0 / max_curvature : std::numeric_limits<double>::infinity();
        return route;
    }

    Route makeLoopRoute(Random &random, double radius, double wobble, double min_radius, double half_width)
    {
        for (int attempt = 0; attempt < kAttempts; ++attempt)
        {
            Polyline points = resampleClosed(closedSpline(randomWaypoints(random, radius, wobble)));
            for (int pass = 0; pass < kMaxSmoothingPasses; ++pass)
            {
                Route route = finishRoute(points, half_width);
                if (route.min_radius >= min_radius)
                    return route;
                points = resampleClosed(smoothClosed(smoothClosed(points)));
            }
        }
        throw std::logic_error("trav::sim: no route with a turning radius >= " + std::to_string(min_radius) + " m");
    }

    Eigen::Vector2d besideRoute(const Route &route, double s, double offset)
    {
        const RoutePoint &point = route.at(s);
        return point.xy + offset * Eigen::Vector2d(-std::sin(point.heading), std::cos(point.heading));
    }

    double distanceToRoute(const Route &route, const Eigen::Vector2d &p)
    {
        double best = std::numeric_limits<double>::infinity();
        for (const RoutePoint &point : route.points)
            best = std::min(best, (point.xy - p).squaredNorm());
        return std::sqrt(best);
    }

    Route makeCircleRoute(double radius, double half_width)
    {
        const int count = std::max(16, static_cast<int>(std::lround(kTwoPi * radius * kRouteSamplesPerMetre)));
        Polyline points;
        for (int k = 0; k < count; ++k)
        {
            const double angle = kTwoPi * k / count;
            points.emplace_back(radius * std::cos(angle), radius * std::sin(angle));
        }
        return finishRoute(points, half_width);
    }
}  // namespace trav::sim::detail

namespace trav::sim
{
    const RoutePoint &Route::at(double s) const
    {
        const double wrapped = s - length * std::floor(s / length);
        const auto count = static_cast<double>(points.size());
        const auto index = static_cast<std::size_t>(std::lround(wrapped / length * count)) % points.size();
        return points[index];
    }
}  // namespace trav::sim
