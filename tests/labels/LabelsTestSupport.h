#pragma once
/// \file
/// \brief Helpers of the trav::labels tests: the shared data folder, a temporary folder, and a small
/// synthetic LiDAR that casts rays into a scene of a ground surface and boxes.

#include "TempDir.h"

#include <Eigen/Geometry>
#include <opencv2/core.hpp>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <functional>
#include <limits>
#include <optional>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

namespace trav::labels::test
{
    namespace fs = std::filesystem;

    /// \brief The shared data folder (TRAV_SHARED_DATA_DIR), or "" when it does not exist.
    inline std::string sharedDataDir()
    {
        const char *from_environment = std::getenv("TRAV_SHARED_DATA_DIR");
        const std::string folder = from_environment ? from_environment : TRAV_SHARED_DATA_DIR;
        return fs::is_directory(folder) ? folder : "";
    }

    /// \brief The drive `name` in the shared data folder, or "" when it is absent.
    inline std::string sharedDrive(const std::string &name)
    {
        const std::string data = sharedDataDir();
        if (data.empty())
            return "";
        const fs::path folder = fs::path(data) / name;
        return fs::is_directory(folder) ? folder.string() : "";
    }

    /// \brief A fresh folder under the system's temp folder, removed with its contents at the end.
    using TempDir = trav::test::TempDir;

    /// \brief An axis-aligned box in the world frame [m].
    struct Box
    {
        Eigen::Vector3d min;
        Eigen::Vector3d max;
    };

    /// \brief A world: the ground z = ground(x, y) and boxes standing on it.
    struct Scene
    {
        std::function<double(double, double)> ground = [](double, double) { return 0.0; };
        std::vector<Box> boxes;
    };

    /// \brief A spinning LiDAR: `beams` rings evenly between the elevation limits, `columns` azimuths.
    struct LidarModel
    {
        int beams = 32;
        int columns = 900;
        double lowest_elevation_deg = -25.0;
        double highest_elevation_deg = 15.0;
        double max_range = 40.0;
        double noise_sigma = 0.01;  ///< range noise [m]
        unsigned seed = 1;
    };

    /// \brief A box placed on the scene's ground at (x, y) [m] with the given size, bottom at the lowest
    /// ground height under its corners minus a little (so it stands in the slope).
    inline Box boxOnGround(const Scene &scene, double x, double y, double size_x, double size_y, double height)
    {
        double lowest = std::numeric_limits<double>::infinity();
        for (double dx : {-0.5, 0.5})
            for (double dy : {-0.5, 0.5})
                lowest = std::min(lowest, scene.ground(x + dx * size_x, y + dy * size_y));
        return Box{Eigen::Vector3d(x - size_x / 2, y - size_y / 2, lowest - 0.2),
                   Eigen::Vector3d(x + size_x / 2, y + size_y / 2, lowest + height)};
    }

    /// \brief The ray parameter where origin + t dir enters `box`, if it does within (0, t_max].
    inline std::optional<double> hitBox(const Box &box, const Eigen::Vector3d &origin, const Eigen::Vector3d &dir,
                                        double t_max)
    {
        double t0 = 0.0, t1 = t_max;
        for (int axis = 0; axis < 3; ++axis)
        {
            if (std::abs(dir[axis]) < 1e-12)
            {
                if (origin[axis] < box.min[axis] || origin[axis] > box.max[axis])
                    return std::nullopt;
                continue;
            }
            double a = (box.min[axis] - origin[axis]) / dir[axis];
            double b = (box.max[axis] - origin[axis]) / dir[axis];
            if (a > b)
                std::swap(a, b);
            t0 = std::max(t0, a);
            t1 = std::min(t1, b);
            if (t0 > t1)
                return std::nullopt;
        }
        return t0 > 0.0 ? std::optional<double>(t0) : std::nullopt;
    }

    /// \brief The ray parameter where origin + t dir first goes below the ground, if within t_max.
    inline std::optional<double> hitGround(const Scene &scene, const Eigen::Vector3d &origin, const Eigen::Vector3d &dir,
                                           double t_max)
    {
        constexpr double kStep = 0.05;
        const auto above = [&](double t) {
            const Eigen::Vector3d p = origin + t * dir;
            return p.z() - scene.ground(p.x(), p.y());
        };
        double previous = 0.0;
        for (double t = kStep; t <= t_max; t += kStep)
        {
            if (above(t) > 0.0)
            {
                previous = t;
                continue;
            }
            double lo = previous, hi = t;
            for (int i = 0; i < 20; ++i)
            {
                const double mid = 0.5 * (lo + hi);
                (above(mid) > 0.0 ? lo : hi) = mid;
            }
            return 0.5 * (lo + hi);
        }
        return std::nullopt;
    }

    /// \brief One sweep of `lidar` at T_world_sensor into `scene`, in the frame T_world_output (e.g. the
    /// vehicle's). Rays that hit nothing within range give no point.
    inline std::vector<Eigen::Vector3f> scanScene(const Scene &scene, const Eigen::Isometry3d &T_world_sensor,
                                                  const Eigen::Isometry3d &T_world_output, const LidarModel &lidar = {})
    {
        std::mt19937 random(lidar.seed);
        std::normal_distribution<double> noise(0.0, lidar.noise_sigma);
        const Eigen::Isometry3d T_output_world = T_world_output.inverse();
        const Eigen::Vector3d origin = T_world_sensor.translation();
        std::vector<Eigen::Vector3f> points;
        constexpr double kDeg = 3.14159265358979323846 / 180.0;
        for (int beam = 0; beam < lidar.beams; ++beam)
        {
            const double elevation =
                (lidar.lowest_elevation_deg +
                 (lidar.highest_elevation_deg - lidar.lowest_elevation_deg) * beam / std::max(1, lidar.beams - 1)) *
                kDeg;
            for (int column = 0; column < lidar.columns; ++column)
            {
                const double azimuth = 2.0 * 3.14159265358979323846 * column / lidar.columns;
                const Eigen::Vector3d dir_sensor(std::cos(elevation) * std::cos(azimuth),
                                                 std::cos(elevation) * std::sin(azimuth), std::sin(elevation));
                const Eigen::Vector3d dir = T_world_sensor.linear() * dir_sensor;
                double t = lidar.max_range + 1.0;
                if (const auto ground = hitGround(scene, origin, dir, lidar.max_range))
                    t = *ground;
                for (const Box &box : scene.boxes)
                    if (const auto hit = hitBox(box, origin, dir, t))
                        t = std::min(t, *hit);
                if (t > lidar.max_range)
                    continue;
                const Eigen::Vector3d p = origin + (t + noise(random)) * dir;
                points.push_back((T_output_world * p).cast<float>());
            }
        }
        return points;
    }

    /// \brief A pose at (x, y) on the scene's ground (z = ground), yawed by `yaw` [rad], pitched and rolled to
    /// follow the ground's slope.
    inline Eigen::Isometry3d poseOnGround(const Scene &scene, double x, double y, double yaw)
    {
        constexpr double h = 0.5;
        const Eigen::Vector3d gx((2 * h), 0.0, scene.ground(x + h, y) - scene.ground(x - h, y));
        const Eigen::Vector3d gy(0.0, (2 * h), scene.ground(x, y + h) - scene.ground(x, y - h));
        const Eigen::Vector3d up = gx.cross(gy).normalized();
        const Eigen::Vector3d heading(std::cos(yaw), std::sin(yaw), 0.0);
        const Eigen::Vector3d forward = (heading - heading.dot(up) * up).normalized();
        Eigen::Matrix3d R;
        R.col(0) = forward;
        R.col(1) = up.cross(forward);
        R.col(2) = up;
        Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
        pose.linear() = R;
        pose.translation() = Eigen::Vector3d(x, y, scene.ground(x, y));
        return pose;
    }

    /// \brief The scene's truth in the standard BEV of a vehicle at T_world_vehicle: 0 where the ground point
    /// on the cell centre's vertical (the vehicle's z axis through it) lies in a box's footprint, 255 elsewhere.
    inline cv::Mat sceneTruth(const Scene &scene, const Eigen::Isometry3d &T_world_vehicle, int cells = 300,
                              double resolution = 0.2)
    {
        cv::Mat truth(cells, cells, CV_8UC1, cv::Scalar(255));
        for (int row = 0; row < cells; ++row)
            for (int col = 0; col < cells; ++col)
            {
                Eigen::Vector3d centre((cells / 2.0 - row - 0.5) * resolution, (cells / 2.0 - col - 0.5) * resolution,
                                       0.0);
                Eigen::Vector3d world = T_world_vehicle * centre;
                for (int iteration = 0; iteration < 4; ++iteration)  // the ground point on the centre's vertical
                {
                    const Eigen::Vector3d up = T_world_vehicle.linear().col(2);
                    centre.z() -= (world.z() - scene.ground(world.x(), world.y())) / up.z();
                    world = T_world_vehicle * centre;
                }
                for (const Box &box : scene.boxes)
                    if (world.x() >= box.min.x() && world.x() <= box.max.x() && world.y() >= box.min.y() &&
                        world.y() <= box.max.y())
                        truth.at<std::uint8_t>(row, col) = 0;
            }
        return truth;
    }
}  // namespace trav::labels::test
