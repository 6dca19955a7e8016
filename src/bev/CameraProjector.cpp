#include "CameraProjector.h"

#include <cmath>
#include <limits>

namespace trav::bev::detail
{
    namespace
    {
        /// d r_distorted / d r of the radial model at s = r^2: 1 + 3 k1 s + 5 k2 s^2 + 7 k3 s^3.
        double radialSlope(const drive::PlumbBobCoefficients &c, double s)
        {
            return 1.0 + s * (3.0 * c.k1 + s * (5.0 * c.k2 + s * 7.0 * c.k3));
        }

        constexpr double kScanStart = 1e-6;   ///< r^2 of the first sample
        constexpr double kScanEnd = 1e8;      ///< r^2 beyond which no camera sees anything anyway
        constexpr double kScanGrowth = 1.02;  ///< geometric sampling of r^2
        constexpr int kBisections = 80;

        /// The first root of radialSlope in (low, high], given slope(low) > 0 >= slope(high).
        double bisectSlopeRoot(const drive::PlumbBobCoefficients &c, double low, double high)
        {
            for (int i = 0; i < kBisections; ++i)
            {
                const double mid = 0.5 * (low + high);
                (radialSlope(c, mid) > 0.0 ? low : high) = mid;
            }
            return high;
        }
    }  // namespace

    double radialFoldRadius2(const drive::PlumbBobCoefficients &c)
    {
        double previous = 0.0;
        for (double s = kScanStart; s < kScanEnd; s *= kScanGrowth)
        {
            if (radialSlope(c, s) <= 0.0)
                return bisectSlopeRoot(c, previous, s);
            previous = s;
        }
        return std::numeric_limits<double>::infinity();
    }

    CameraProjector::CameraProjector(const drive::CameraModel &camera)
        : R_(camera.T_camera_lidar.linear().cast<float>()),
          t_(camera.T_camera_lidar.translation().cast<float>()),
          fx_(static_cast<float>(camera.K(0, 0))),
          fy_(static_cast<float>(camera.K(1, 1))),
          cx_(static_cast<float>(camera.K(0, 2))),
          cy_(static_cast<float>(camera.K(1, 2))),
          skew_(static_cast<float>(camera.K(0, 1))),
          fold_radius2_(std::numeric_limits<float>::infinity()),
          u_end_(static_cast<float>(camera.width - 0.5)),
          v_end_(static_cast<float>(camera.height - 0.5)),
          width_(camera.width),
          height_(camera.height)
    {
        if (camera.distortion_model != drive::DistortionModel::PlumbBob)
            return;
        const drive::PlumbBobCoefficients &c = camera.distortion;
        distorted_ = true;
        k1_ = static_cast<float>(c.k1);
        k2_ = static_cast<float>(c.k2);
        k3_ = static_cast<float>(c.k3);
        p1_ = static_cast<float>(c.p1);
        p2_ = static_cast<float>(c.p2);
        fold_radius2_ = static_cast<float>(radialFoldRadius2(c));
    }
}  // namespace trav::bev::detail
