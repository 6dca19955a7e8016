#include "trav/drive/CameraModel.h"

#include "trav/drive/RigidTransform.h"

#include "Text.h"

#include <cmath>

namespace trav::drive
{
    namespace
    {
        constexpr double kMinDepth = 1e-6;                   ///< [m]: closer points are "behind" the camera

        /// d r_distorted / d r of the radial model, as a function of x = r^2: 1 + 3 k1 x + 5 k2 x^2 + 7 k3 x^3.
        double radialSlope(const PlumbBobCoefficients &c, double x)
        {
            return 1.0 + x * (3.0 * c.k1 + x * (5.0 * c.k2 + x * 7.0 * c.k3));
        }

        /// Whether the radial distortion grows with r on all of [0, sqrt(x)], i.e. radialSlope > 0 on [0, x]:
        /// checked at x and at the slope's extrema inside (0, x) (roots of 3 k1 + 10 k2 s + 21 k3 s^2).
        bool radialStaysMonotonic(const PlumbBobCoefficients &c, double x)
        {
            if (radialSlope(c, x) <= 0.0)
                return false;
            const double a = 21.0 * c.k3;
            const double b = 10.0 * c.k2;
            const double d = 3.0 * c.k1;
            const auto positiveAt = [&](double s) { return !(s > 0.0 && s < x) || radialSlope(c, s) > 0.0; };
            if (a == 0.0)
                return b == 0.0 || positiveAt(-d / b);
            const double discriminant = b * b - 4.0 * a * d;
            if (discriminant < 0.0)
                return true;
            const double root = std::sqrt(discriminant);
            return positiveAt((-b - root) / (2.0 * a)) && positiveAt((-b + root) / (2.0 * a));
        }

        Eigen::Vector2d distortPlumbBob(const PlumbBobCoefficients &c, const Eigen::Vector2d &p)
        {
            const double x = p.x();
            const double y = p.y();
            const double r2 = x * x + y * y;
            const double radial = 1.0 + r2 * (c.k1 + r2 * (c.k2 + r2 * c.k3));
            return {x * radial + 2.0 * c.p1 * x * y + c.p2 * (r2 + 2.0 * x * x),
                    y * radial + c.p1 * (r2 + 2.0 * y * y) + 2.0 * c.p2 * x * y};
        }

        bool allZero(const PlumbBobCoefficients &c)
        {
            return c.k1 == 0.0 && c.k2 == 0.0 && c.p1 == 0.0 && c.p2 == 0.0 && c.k3 == 0.0;
        }

        bool allFinite(const PlumbBobCoefficients &c)
        {
            return std::isfinite(c.k1) && std::isfinite(c.k2) && std::isfinite(c.p1) && std::isfinite(c.p2) &&
                   std::isfinite(c.k3);
        }

        std::string intrinsicsProblem(const Eigen::Matrix3d &K)
        {
            if (!K.allFinite())
                return "K: must be finite";
            if (!(K(0, 0) > 0.0) || !(K(1, 1) > 0.0))
                return "K: fx and fy must be > 0";
            if (K(1, 0) != 0.0 || K(2, 0) != 0.0 || K(2, 1) != 0.0 || K(2, 2) != 1.0)
                return "K: must be [fx, s, cx, 0, fy, cy, 0, 0, 1]";
            return "";
        }
    }  // namespace

    const char *toString(DistortionModel model)
    {
        return model == DistortionModel::PlumbBob ? "plumb_bob" : "none";
    }

    std::optional<CameraPixel> CameraModel::projectWithDepth(const Eigen::Vector3d &p_lidar) const
    {
        const Eigen::Vector3d p_camera = T_camera_lidar * p_lidar;
        if (!(p_camera.z() > kMinDepth))
            return std::nullopt;
        Eigen::Vector2d normalised = p_camera.head<2>() / p_camera.z();
        if (distortion_model == DistortionModel::PlumbBob)
        {
            if (!radialStaysMonotonic(distortion, normalised.squaredNorm()))
                return std::nullopt;
            normalised = distortPlumbBob(distortion, normalised);
        }
        const Eigen::Vector3d uv = K * normalised.homogeneous();
        const bool inside = uv.x() >= -0.5 && uv.x() < width - 0.5 && uv.y() >= -0.5 && uv.y() < height - 0.5;
        if (!inside)
            return std::nullopt;
        return CameraPixel{uv.head<2>(), p_camera.z()};
    }

    std::optional<Eigen::Vector2d> CameraModel::project(const Eigen::Vector3d &p_lidar) const
    {
        const std::optional<CameraPixel> pixel = projectWithDepth(p_lidar);
        if (!pixel)
            return std::nullopt;
        return pixel->uv;
    }

    std::string CameraModel::validate() const
    {
        if (!detail::isSafeName(name))
            return "name: must be letters, digits, '.', '_' or '-', got '" + name + "'";
        if (const std::string problem = detail::relativePathProblem(folder); !problem.empty())
            return "folder: " + problem;
        if (width <= 0 || height <= 0)
            return "width, height: must be > 0, got " + std::to_string(width) + " x " + std::to_string(height);
        if (const std::string problem = intrinsicsProblem(K); !problem.empty())
            return problem;
        if (!allFinite(distortion))
            return "distortion: must be finite";
        if (distortion_model == DistortionModel::None && !allZero(distortion))
            return "distortion: must be all zero with distortion_model none";
        if (!isRigid(T_camera_lidar))
            return "T_camera_lidar: not a rigid transform";
        return "";
    }
}  // namespace trav::drive
