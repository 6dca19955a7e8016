#include "trav/online/OdomMapProjection.h"

#include "trav/core/Error.h"

#include <cmath>

namespace trav::online
{
    namespace
    {
        void requireLayer(const cv::Mat &image, int type, const bev::BevGeometry &bev, const char *what)
        {
            if (image.rows != bev.rows() || image.cols != bev.cols() || image.type() != type)
                throw InputError(std::string("odom map projection: ") + what + " must be " +
                                 std::to_string(bev.rows()) + " x " + std::to_string(bev.cols()) +
                                 (type == CV_32F ? " CV_32F" : " CV_8UC1") + " (the BEV's layout), got " +
                                 std::to_string(image.rows) + " x " + std::to_string(image.cols) + " of type " +
                                 std::to_string(image.type()));
        }
    }  // namespace

    std::string OdomMapOptions::validate() const
    {
        if (!(resolution > 0.0) || !std::isfinite(resolution))
            return "resolution: must be > 0 [m] (got " + std::to_string(resolution) + ")";
        if (cells < 1)
            return "cells: must be >= 1 (got " + std::to_string(cells) + ")";
        return {};
    }

    TraversabilityMap projectToOdom(const cv::Mat &traversability, const cv::Mat &observed, const cv::Mat &lethal,
                                    const bev::BevGeometry &bev, const Eigen::Isometry3d &T_odom_vehicle,
                                    const OdomMapOptions &options)
    {
        throwIfInvalid(options, "odom map");
        requireLayer(traversability, CV_32F, bev, "traversability");
        requireLayer(observed, CV_8UC1, bev, "observed");
        if (!lethal.empty())
            requireLayer(lethal, CV_8UC1, bev, "lethal");
        if (!T_odom_vehicle.matrix().allFinite())
            throw InputError("odom map projection: the vehicle pose is not finite");

        // Origin snapped to whole cells: consecutive maps of a moving vehicle share cell boundaries.
        const Eigen::Vector2d position = T_odom_vehicle.translation().head<2>();
        const double half = 0.5 * options.cells * options.resolution;
        const Eigen::Vector2d origin = ((position.array() - half) / options.resolution).floor() * options.resolution;
        TraversabilityMap map(GridGeometry(options.resolution, origin, options.cells, options.cells));

        // Planar transform odom -> vehicle (yaw only: the BEV is the vehicle's ground plane).
        const Eigen::Vector3d forward = T_odom_vehicle.linear().col(0);
        const double yaw = std::atan2(forward.y(), forward.x());
        const double c = std::cos(yaw), s = std::sin(yaw);
        for (int y = 0; y < options.cells; ++y)
            for (int x = 0; x < options.cells; ++x)
            {
                const CellIndex cell{x, y};
                const Eigen::Vector2d d = map.geometry().cellCenter(cell) - position;
                const bev::BevCell source = bev.cellOf(c * d.x() + s * d.y(), -s * d.x() + c * d.y());
                if (!bev.contains(source) || observed.at<std::uint8_t>(source.row, source.col) == 0)
                    continue;
                const float p = traversability.at<float>(source.row, source.col);
                if (!(p >= 0.0F && p <= 1.0F))
                    throw InputError("odom map projection: traversability " + std::to_string(p) + " at BEV cell (" +
                                     std::to_string(source.row) + ", " + std::to_string(source.col) +
                                     ") is not in [0, 1]");
                const bool blocked = !lethal.empty() && lethal.at<std::uint8_t>(source.row, source.col) != 0;
                map.setObserved(cell, p, blocked);
            }
        return map;
    }
}  // namespace trav::online
