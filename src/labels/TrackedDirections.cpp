#include "TrackedDirections.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace trav::labels::detail
{
    namespace
    {
        constexpr double kPi = 3.14159265358979323846;

        int azimuthBin(double azimuth)
        {
            const double turns = azimuth / (2.0 * kPi);
            const int bins = TrackedDirections::kAzimuthBins;
            return std::min(bins - 1, static_cast<int>((turns - std::floor(turns)) * bins));
        }

        int elevationBin(double elevation)
        {
            const int bins = TrackedDirections::kElevationBins;
            return std::clamp(static_cast<int>(std::floor((elevation + kPi / 2.0) / kPi * bins)), 0, bins - 1);
        }
    }  // namespace

    TrackedDirections::TrackedDirections(const octomap::KeySet &tracked, const octomap::OcTree &tree,
                                         const octomap::point3d &origin)
        : origin_(origin),
          nearest_(static_cast<std::size_t>(kAzimuthBins) * kElevationBins, std::numeric_limits<float>::infinity())
    {
        const double radius = tree.getResolution() * (std::sqrt(0.75) + 0.1);
        for (const octomap::OcTreeKey &key : tracked)
        {
            const octomap::point3d offset = tree.keyToCoord(key) - origin_;
            const double horizontal = std::hypot(offset.x(), offset.y());
            const double distance = std::hypot(horizontal, static_cast<double>(offset.z()));
            const float reach = static_cast<float>(std::max(0.0, distance - radius));
            const double elevation = std::atan2(offset.z(), horizontal);
            const double elevation_half = distance > radius ? std::asin(radius / distance) : kPi;
            const int low = elevationBin(elevation - elevation_half) - 1;
            const int high = elevationBin(elevation + elevation_half) + 1;
            if (horizontal <= radius)  // above or below the sensor: every azimuth
            {
                mark(0, kAzimuthBins - 1, low, high, reach);
                continue;
            }
            const double azimuth = std::atan2(offset.y(), offset.x());
            const double azimuth_half = std::asin(radius / horizontal);
            const int first = azimuthBin(azimuth - azimuth_half) - 1;
            const int span = (azimuthBin(azimuth + azimuth_half) + 1 - first + kAzimuthBins) % kAzimuthBins;
            mark(first, span, low, high, reach);
        }
    }

    void TrackedDirections::mark(int first_azimuth, int azimuth_span, int low_elevation, int high_elevation, float reach)
    {
        const int low = std::max(0, low_elevation), high = std::min(kElevationBins - 1, high_elevation);
        for (int a = 0; a <= azimuth_span; ++a)
        {
            const int bin = ((first_azimuth + a) % kAzimuthBins + kAzimuthBins) % kAzimuthBins;
            float *column = nearest_.data() + static_cast<std::size_t>(bin) * kElevationBins;
            for (int e = low; e <= high; ++e)
                column[e] = std::min(column[e], reach);
        }
    }

    bool TrackedDirections::mayPass(const octomap::point3d &end) const
    {
        const octomap::point3d offset = end - origin_;
        const double horizontal = std::hypot(offset.x(), offset.y());
        const double length = std::hypot(horizontal, static_cast<double>(offset.z()));
        const int a = azimuthBin(std::atan2(offset.y(), offset.x()));
        const int e = elevationBin(std::atan2(offset.z(), horizontal));
        return length >= nearest_[static_cast<std::size_t>(a) * kElevationBins + static_cast<std::size_t>(e)];
    }
}  // namespace trav::labels::detail
