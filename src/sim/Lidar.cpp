#include "trav/sim/Sensors.h"

#include "Units.h"
#include "Noise.h"
#include "RigidCheck.h"

#include "trav/core/Error.h"

#include <cmath>
#include <limits>

namespace trav::sim
{
    namespace
    {
        using detail::kDegree;
        using detail::kTwoPi;

        double dropoutProbability(const LidarOptions &options, SurfaceClass surface)
        {
            if (surface == SurfaceClass::Water)
                return std::max(options.dropout_probability, 0.7);
            if (surface == SurfaceClass::Ice)
                return std::max(options.dropout_probability, 0.3);
            return options.dropout_probability;
        }

        std::vector<double> beamElevations(const LidarOptions &options)
        {
            std::vector<double> elevations;
            for (int beam = 0; beam < options.beams; ++beam)
            {
                const double fraction = options.beams > 1 ? static_cast<double>(beam) / (options.beams - 1) : 0.0;
                elevations.push_back(
                    (options.min_elevation_deg + fraction * (options.max_elevation_deg - options.min_elevation_deg)) *
                    kDegree);
            }
            return elevations;
        }

        drive::PointCloud pointsWhere(const SimulatedSweep &sweep, bool finite_only)
        {
            drive::PointCloud cloud;
            for (std::size_t i = 0; i < sweep.xyz.size(); ++i)
            {
                if (finite_only && !sweep.xyz[i].allFinite())
                    continue;
                cloud.xyz.push_back(sweep.xyz[i]);
                cloud.intensity.push_back(sweep.intensity[i]);
                cloud.source_index.push_back(static_cast<std::uint32_t>(i));
            }
            cloud.raw_point_count = sweep.xyz.size();
            cloud.skipped_non_finite = sweep.xyz.size() - cloud.xyz.size();
            return cloud;
        }
    }  // namespace

    std::string LidarOptions::validate() const
    {
        if (beams < 1 || beams > 128)
            return "beams: must lie in [1, 128], got " + std::to_string(beams);
        if (columns < 16 || columns > 4096)
            return "columns: must lie in [16, 4096], got " + std::to_string(columns);
        if (!std::isfinite(min_elevation_deg) || !std::isfinite(max_elevation_deg) || min_elevation_deg < -90.0 ||
            max_elevation_deg > 90.0 || !(min_elevation_deg < max_elevation_deg))
            return "min_elevation_deg / max_elevation_deg: need -90 <= min < max <= 90, got " +
                   std::to_string(min_elevation_deg) + " / " + std::to_string(max_elevation_deg);
        if (!std::isfinite(min_range) || min_range < 0.0)
            return "min_range: must be >= 0, got " + std::to_string(min_range);
        if (!std::isfinite(max_range) || max_range <= min_range || max_range > 1000.0)
            return "max_range: must lie in (min_range, 1000] m, got " + std::to_string(max_range);
        if (!std::isfinite(range_noise_sigma) || range_noise_sigma < 0.0)
            return "range_noise_sigma: must be >= 0, got " + std::to_string(range_noise_sigma);
        if (!std::isfinite(dropout_probability) || dropout_probability < 0.0 || dropout_probability >= 1.0)
            return "dropout_probability: must lie in [0, 1), got " + std::to_string(dropout_probability);
        return detail::rigidProblem("T_vehicle_lidar", T_vehicle_lidar);
    }

    drive::PointCloud SimulatedSweep::finitePoints() const
    {
        return pointsWhere(*this, true);
    }

    drive::PointCloud SimulatedSweep::allPoints() const
    {
        return pointsWhere(*this, false);
    }

    SimulatedSweep simulateSweep(const World &world, const Eigen::Isometry3d &T_world_lidar,
                                 const LidarOptions &options, std::uint64_t seed)
    {
        throwIfInvalid(options, "LidarOptions");
        SimulatedSweep sweep;
        sweep.beams = options.beams;
        sweep.columns = options.columns;
        const std::size_t count = static_cast<std::size_t>(options.beams) * static_cast<std::size_t>(options.columns);
        const float nan = std::numeric_limits<float>::quiet_NaN();
        sweep.xyz.assign(count, Eigen::Vector3f(nan, nan, nan));
        sweep.intensity.assign(count, 0.0f);
        sweep.surface.assign(count, SurfaceClass::Dirt);
        const std::vector<double> elevations = beamElevations(options);
        const Eigen::Matrix3d R = T_world_lidar.linear();
        const Eigen::Vector3d origin = T_world_lidar.translation();
        detail::Random random(detail::streamSeed(seed, 11));
        RaycastOptions ray;
        ray.colour = false;
        for (int beam = 0; beam < options.beams; ++beam)
            for (int column = 0; column < options.columns; ++column)
            {
                const double azimuth = kTwoPi * column / options.columns;
                const double elevation = elevations[static_cast<std::size_t>(beam)];
                const Eigen::Vector3d local(std::cos(elevation) * std::cos(azimuth),
                                            std::cos(elevation) * std::sin(azimuth), std::sin(elevation));
                const Eigen::Vector3d direction = R * local;
                ray.seed = detail::hash3(seed, beam, column);
                const double lost = random.uniform();
                const double noise = random.normal();
                const double speckle = random.normal();
                const auto hit = world.raycast(origin, direction, options.max_range, ray);
                if (!hit || hit->distance < options.min_range || lost < dropoutProbability(options, hit->surface))
                    continue;
                const std::size_t index = static_cast<std::size_t>(beam) * static_cast<std::size_t>(options.columns) +
                                          static_cast<std::size_t>(column);
                const double range = std::max(0.0, hit->distance + options.range_noise_sigma * noise);
                sweep.xyz[index] = (local * range).cast<float>();
                const double incidence = std::abs(hit->normal.dot(direction));
                const double intensity =
                    lidarReflectivity(hit->surface) * (0.35 + 0.65 * incidence) * (1.0 + 0.05 * speckle);
                sweep.intensity[index] = static_cast<float>(std::clamp(intensity, 0.0, 1.0));
                sweep.surface[index] = hit->surface;
            }
        return sweep;
    }
}  // namespace trav::sim
