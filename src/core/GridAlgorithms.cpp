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
}  // namespace trav
