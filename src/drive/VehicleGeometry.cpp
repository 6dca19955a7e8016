#include "trav/drive/VehicleGeometry.h"

#include <cmath>

namespace trav::drive
{
    namespace
    {
        std::string positiveProblem(const char *field, double value)
        {
            if (!std::isfinite(value) || value <= 0.0)
                return std::string(field) + ": must be a finite number > 0, got " + std::to_string(value);
            return "";
        }
    }  // namespace

    double VehicleGeometry::rearOverhang() const
    {
        return rear_overhang ? *rear_overhang : (length - wheelbase) / 2.0;
    }

    std::array<Eigen::Vector3d, 4> VehicleGeometry::wheelContactPoints() const
    {
        const double left = track_width / 2.0;
        const double z = -base_to_ground;
        return {Eigen::Vector3d(0.0, left, z), Eigen::Vector3d(0.0, -left, z), Eigen::Vector3d(wheelbase, left, z),
                Eigen::Vector3d(wheelbase, -left, z)};
    }

    std::string VehicleGeometry::validate() const
    {
        const std::pair<const char *, double> positives[] = {{"wheelbase", wheelbase},     {"track_width", track_width},
                                                             {"wheel_width", wheel_width}, {"length", length},
                                                             {"width", width}};
        for (const auto &[field, value] : positives)
            if (std::string problem = positiveProblem(field, value); !problem.empty())
                return problem;
        const double overhang = rearOverhang();
        if (!std::isfinite(overhang) || overhang < 0.0 || overhang > length)
            return "rear_overhang: must lie in [0, length = " + std::to_string(length) + "], got " +
                   std::to_string(overhang) + (rear_overhang ? "" : " (the default (length - wheelbase) / 2)");
        if (!std::isfinite(base_to_ground) || base_to_ground < 0.0)
            return "base_to_ground: must be a finite number >= 0, got " + std::to_string(base_to_ground);
        if (min_turning_radius)
            return positiveProblem("min_turning_radius", *min_turning_radius);
        return "";
    }
}  // namespace trav::drive
