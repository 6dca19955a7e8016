#pragma once
/// \file
/// \brief (private) drive::CameraModel::projectWithDepth() in float with the calibration precomputed: the
/// inner loop of the Colouriser.

#include "trav/drive/CameraModel.h"

#include <Eigen/Core>

namespace trav::bev::detail
{
    /// \brief Where a point lands in an image [px], its depth [m] and its squared undistorted radius.
    struct ProjectedPoint
    {
        float u = 0.0f;
        float v = 0.0f;
        float depth = 0.0f;    ///< camera z [m]
        float radius2 = 0.0f;  ///< (x / z)^2 + (y / z)^2 before distortion: 0 on the optical axis
    };

    /// \brief The smallest r^2 > 0 at which plumb_bob's radial distortion stops growing with r
    /// (d r_distorted / d r <= 0), +infinity when it never does. CameraModel rejects points from there on.
    double radialFoldRadius2(const drive::PlumbBobCoefficients &c);

    /// \brief One camera's projection (eq. 1), the same as CameraModel::projectWithDepth().
    class CameraProjector
    {
    public:
        explicit CameraProjector(const drive::CameraModel &camera);

        int width() const
        {
            return width_;
        }
        int height() const
        {
            return height_;
        }

        /// \brief Projects a LiDAR-frame point [m]; false when CameraModel::projectWithDepth() gives nullopt.
        bool project(const Eigen::Vector3f &p, ProjectedPoint &out) const
        {
            const float z = R_(2, 0) * p.x() + R_(2, 1) * p.y() + R_(2, 2) * p.z() + t_.z();
            if (!(z > kMinDepth))
                return false;
            const float inv_z = 1.0f / z;
            const float x = (R_(0, 0) * p.x() + R_(0, 1) * p.y() + R_(0, 2) * p.z() + t_.x()) * inv_z;
            const float y = (R_(1, 0) * p.x() + R_(1, 1) * p.y() + R_(1, 2) * p.z() + t_.y()) * inv_z;
            const float r2 = x * x + y * y;
            if (!(r2 < fold_radius2_))
                return false;
            float xd = x;
            float yd = y;
            if (distorted_)
            {
                const float radial = 1.0f + r2 * (k1_ + r2 * (k2_ + r2 * k3_));
                xd = x * radial + 2.0f * p1_ * x * y + p2_ * (r2 + 2.0f * x * x);
                yd = y * radial + p1_ * (r2 + 2.0f * y * y) + 2.0f * p2_ * x * y;
            }
            const float u = fx_ * xd + skew_ * yd + cx_;
            const float v = fy_ * yd + cy_;
            if (!(u >= -0.5f && u < u_end_ && v >= -0.5f && v < v_end_))
                return false;
            out = {u, v, z, r2};
            return true;
        }

    private:
        static constexpr float kMinDepth = 1e-6f;  ///< CameraModel's: closer points are behind the camera

        Eigen::Matrix3f R_;
        Eigen::Vector3f t_;
        float fx_, fy_, cx_, cy_, skew_;
        float k1_ = 0.0f, k2_ = 0.0f, k3_ = 0.0f, p1_ = 0.0f, p2_ = 0.0f;
        bool distorted_ = false;
        float fold_radius2_;
        float u_end_, v_end_;  ///< width - 0.5, height - 0.5
        int width_, height_;
    };
}  // namespace trav::bev::detail
