#include "trav/core/GridAlgorithms.h"

#include "trav/core/Error.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

namespace trav
{
    namespace
    {
        constexpr double kInfinity = std::numeric_limits<double>::infinity();

        // One pass of the 1D squared distance transform of a sampled function f (lower envelope of
        // parabolas). f[i] is +inf (no source) or 0/finite. Writes d[i] = min_j (i - j)^2 + f[j].
        void squaredDistance1D(const std::vector<double> &f, std::vector<double> &d, std::vector<int> &v,
                               std::vector<double> &z)
        {
            const int n = static_cast<int>(f.size());
            int k = -1;
            for (int q = 0; q < n; ++q)
            {
                if (!std::isfinite(f[q]))
                    continue;
                while (k >= 0)
                {
                    const int p = v[k];
                    const double s = ((f[q] + q * q) - (f[p] + p * p)) / (2.0 * (q - p));
                    if (s <= z[k])
                        --k;
                    else
                        break;
                }
                ++k;
                v[k] = q;
                z[k] = k == 0 ? -kInfinity
                              : ((f[q] + q * q) - (f[v[k - 1]] + v[k - 1] * v[k - 1])) / (2.0 * (q - v[k - 1]));
                z[k + 1] = kInfinity;
            }
            if (k < 0)
            {
                std::fill(d.begin(), d.end(), kInfinity);
                return;
            }
            int j = 0;
            for (int q = 0; q < n; ++q)
            {
                while (z[j + 1] < q)
                    ++j;
                const double dq = q - v[j];
                d[q] = dq * dq + f[v[j]];
            }
        }
    }  // namespace

    FloatLayer euclideanDistanceTransform(const MaskLayer &blocked, double resolution)
    {
        if (!(resolution > 0.0) || !std::isfinite(resolution))
            throw InputError("euclideanDistanceTransform: resolution must be finite and > 0 [m]");
        const int nx = static_cast<int>(blocked.rows());
        const int ny = static_cast<int>(blocked.cols());
        Eigen::ArrayXXd squared(nx, ny);
        const int n_max = std::max(nx, ny);
        std::vector<double> f(n_max);
        std::vector<double> d(n_max);
        std::vector<int> v(n_max);
        std::vector<double> z(n_max + 1);

        // Columns first (along x for each y), then along y on the result: the transform is separable.
        f.resize(nx);
        d.resize(nx);
        for (int y = 0; y < ny; ++y)
        {
            for (int x = 0; x < nx; ++x)
                f[x] = blocked(x, y) != 0 ? 0.0 : kInfinity;
            squaredDistance1D(f, d, v, z);
            for (int x = 0; x < nx; ++x)
                squared(x, y) = d[x];
        }
        f.resize(ny);
        d.resize(ny);
        for (int x = 0; x < nx; ++x)
        {
            for (int y = 0; y < ny; ++y)
                f[y] = squared(x, y);
            squaredDistance1D(f, d, v, z);
            for (int y = 0; y < ny; ++y)
                squared(x, y) = d[y];
        }
        FloatLayer distance(nx, ny);
        for (int y = 0; y < ny; ++y)
            for (int x = 0; x < nx; ++x)
                distance(x, y) = static_cast<float>(std::sqrt(squared(x, y)) * resolution);
        return distance;
    }

    double segmentIntegral(const FloatLayer &field, const GridGeometry &geometry, const Eigen::Vector2d &a,
                           const Eigen::Vector2d &b, double outside_value)
    {
        const double length = (b - a).norm();
        if (!(length > 0.0))
            return 0.0;
        const double r = geometry.resolution();
        // Continuous cell coordinates.
        const Eigen::Vector2d pa = (a - geometry.origin()) / r;
        const Eigen::Vector2d pb = (b - geometry.origin()) / r;
        const Eigen::Vector2d dir = pb - pa;

        const auto valueOf = [&](long cx, long cy) -> double {
            if (cx < 0 || cy < 0 || cx >= geometry.sizeX() || cy >= geometry.sizeY())
                return outside_value;
            return field(cx, cy);
        };

        long cx = static_cast<long>(std::floor(pa.x()));
        long cy = static_cast<long>(std::floor(pa.y()));
        const int step_x = dir.x() > 0.0 ? 1 : (dir.x() < 0.0 ? -1 : 0);
        const int step_y = dir.y() > 0.0 ? 1 : (dir.y() < 0.0 ? -1 : 0);
        // Parameter t in [0, 1] along the segment at which the next x / y cell boundary is crossed.
        const auto firstCrossing = [](double p, double d, long c, int step) {
            if (step == 0)
                return kInfinity;
            const double boundary = step > 0 ? static_cast<double>(c + 1) : static_cast<double>(c);
            return (boundary - p) / d;
        };
        double t_next_x = firstCrossing(pa.x(), dir.x(), cx, step_x);
        double t_next_y = firstCrossing(pa.y(), dir.y(), cy, step_y);
        const double t_delta_x = step_x != 0 ? 1.0 / std::abs(dir.x()) : kInfinity;
        const double t_delta_y = step_y != 0 ? 1.0 / std::abs(dir.y()) : kInfinity;

        double t = 0.0;
        double integral = 0.0;
        // Bound the walk: a segment crosses at most |dx| + |dy| + 2 cells.
        const long max_cells = static_cast<long>(std::abs(dir.x()) + std::abs(dir.y())) + 4;
        for (long i = 0; i < max_cells && t < 1.0; ++i)
        {
            const double t_exit = std::min({t_next_x, t_next_y, 1.0});
            const double piece = (t_exit - t) * length;
            if (piece > 0.0)
            {
                const double value = valueOf(cx, cy);
                integral += std::isinf(value) ? value : value * piece;
            }
            t = t_exit;
            if (t >= 1.0)
                break;
            if (t_next_x <= t_next_y)
            {
                cx += step_x;
                t_next_x += t_delta_x;
            }
            else
            {
                cy += step_y;
                t_next_y += t_delta_y;
            }
        }
        return integral;
    }
}  // namespace trav
