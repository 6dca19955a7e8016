#include "trav/sim/Sensors.h"

#include "Units.h"
#include "Noise.h"
#include "RigidCheck.h"

#include "trav/core/Error.h"

#include <opencv2/imgproc.hpp>

#include <cmath>

namespace trav::sim
{
    namespace
    {
        using detail::kDegree;
        constexpr double kCameraMaxRange = 300.0;  ///< [m]
        constexpr double kGamma = 2.2;

        using Colour = Eigen::Vector3f;

        Colour mix(const Colour &a, const Colour &b, double t)
        {
            return a + static_cast<float>(std::clamp(t, 0.0, 1.0)) * (b - a);
        }

        Colour skyRadiance(const Lighting &lighting, const Eigen::Vector3d &direction)
        {
            const double elevation = std::max(0.0, direction.z());
            Colour sky = mix(lighting.sky_horizon, lighting.sky_zenith, std::sqrt(elevation));
            const double towards_sun = std::max(0.0, direction.dot(lighting.sun_direction));
            sky += lighting.sun_colour * static_cast<float>(0.5 * std::pow(towards_sun, 64.0));
            if (towards_sun > 0.9995)
                sky += lighting.sun_colour * 6.0f;
            return sky;
        }

        /// Reflection of the sky (Fresnel) and a sun glint on water and ice (weaker on shallow-looking water,
        /// a faint wet sheen on deep mud).
        Colour specular(const Lighting &lighting, const RayHit &hit, const Eigen::Vector3d &direction,
                        const Colour &lit)
        {
            const Eigen::Vector3d reflected = direction - 2.0 * direction.dot(hit.normal) * hit.normal;
            const double cosine = std::abs(direction.dot(hit.normal));
            const double strength = hit.surface == SurfaceClass::DeepMud ? 0.25
                                    : hit.colour.maxCoeff() > 0.08f      ? 0.5
                                                                         : 1.0;
            const double fresnel = strength * (0.04 + 0.96 * std::pow(1.0 - cosine, 5.0));
            const double glint = std::pow(std::max(0.0, reflected.dot(lighting.sun_direction)), 300.0);
            return mix(lit, skyRadiance(lighting, reflected), fresnel) +
                   lighting.sun_colour * static_cast<float>(3.0 * glint * strength);
        }

        /// Irradiance of the headlights (a lamp at the camera along `axis`, unit) on a surface hit along the unit
        /// `direction` from the camera: 1 / d^2, Lambert, and a beam that fades out over its outer half angle.
        Colour headlightIrradiance(const Lighting &lighting, const RayHit &hit, const Eigen::Vector3d &direction,
                                   const Eigen::Vector3d &axis)
        {
            if (lighting.headlight_colour.isZero())
                return Colour::Zero();
            const double cos_edge = std::cos(lighting.headlight_half_angle_deg * kDegree);
            const double cos_core = std::cos(0.5 * lighting.headlight_half_angle_deg * kDegree);
            const double t = std::clamp((direction.dot(axis) - cos_edge) / (cos_core - cos_edge), 0.0, 1.0);
            const double beam = t * t * (3.0 - 2.0 * t);
            const double incidence = std::max(0.0, -direction.dot(hit.normal));
            const double distance2 = std::max(0.25, hit.distance * hit.distance);
            return lighting.headlight_colour * static_cast<float>(beam * incidence / distance2);
        }

        Colour surfaceRadiance(const Lighting &lighting, const RayHit &hit, const Eigen::Vector3d &direction,
                               const Eigen::Vector3d &camera_axis)
        {
            const double diffuse = std::max(0.0, hit.normal.dot(lighting.sun_direction));
            const double sky_view = 0.65 + 0.35 * std::max(0.0, hit.normal.z());
            const Colour irradiance = lighting.ambient_colour * static_cast<float>(sky_view) +
                                      lighting.sun_colour * static_cast<float>(diffuse) +
                                      headlightIrradiance(lighting, hit, direction, camera_axis);
            Colour radiance = hit.colour.cwiseProduct(irradiance);
            if (hit.surface == SurfaceClass::Water || hit.surface == SurfaceClass::Ice ||
                hit.surface == SurfaceClass::DeepMud)
                radiance = specular(lighting, hit, direction, radiance);
            const double haze = 1.0 - std::exp(-hit.distance / lighting.haze_distance);
            return mix(radiance, lighting.sky_horizon, haze);
        }

        /// Linear radiance of each ray of a (rows x cols) grid covering the full image.
        cv::Mat castRays(const World &world, const Eigen::Isometry3d &T_world_camera, const CameraOptions &options,
                         int cols, int rows, std::uint64_t seed)
        {
            cv::Mat radiance(rows, cols, CV_32FC3);
            const double cx = (options.width - 1) / 2.0;
            const double cy = (options.height - 1) / 2.0;
            const double scale_u = static_cast<double>(options.width) / cols;
            const double scale_v = static_cast<double>(options.height) / rows;
            const Eigen::Matrix3d R = T_world_camera.linear();
            const Eigen::Vector3d origin = T_world_camera.translation();
            const Lighting &lighting = world.lighting();
            const Eigen::Vector3d camera_axis = R.col(2);
            RaycastOptions ray;
            for (int j = 0; j < rows; ++j)
            {
                auto *row = radiance.ptr<cv::Vec3f>(j);
                for (int i = 0; i < cols; ++i)
                {
                    const double u = (i + 0.5) * scale_u - 0.5;
                    const double v = (j + 0.5) * scale_v - 0.5;
                    const Eigen::Vector3d direction =
                        (R * Eigen::Vector3d((u - cx) / options.fx, (v - cy) / options.fy, 1.0)).normalized();
                    ray.seed = detail::hash3(seed, i, j);
                    const auto hit = world.raycast(origin, direction, kCameraMaxRange, ray);
                    const Colour c = hit ? surfaceRadiance(lighting, *hit, direction, camera_axis)
                                         : skyRadiance(lighting, direction);
                    row[i] = cv::Vec3f(c.z(), c.y(), c.x());  // BGR
                }
            }
            return radiance;
        }

        /// Exposure, white balance (gains R, G, B), gamma, sensor noise and quantisation to 8-bit BGR.
        cv::Mat develop(const cv::Mat &radiance, double exposure, const Eigen::Vector3d &white_balance,
                        double noise_sigma, std::uint64_t seed)
        {
            const double gain[3] = {exposure * white_balance.z(), exposure * white_balance.y(),
                                    exposure * white_balance.x()};  // B, G, R: the radiance's channel order
            cv::Mat image(radiance.rows, radiance.cols, CV_8UC3);
            detail::Random random(detail::streamSeed(seed, 23));
            for (int j = 0; j < radiance.rows; ++j)
            {
                const auto *in = radiance.ptr<cv::Vec3f>(j);
                auto *out = image.ptr<cv::Vec3b>(j);
                for (int i = 0; i < radiance.cols; ++i)
                    for (int k = 0; k < 3; ++k)
                    {
                        const double linear = std::clamp(static_cast<double>(in[i][k]) * gain[k], 0.0, 1.0);
                        const double value = 255.0 * std::pow(linear, 1.0 / kGamma) + noise_sigma * random.normal();
                        out[i][k] = static_cast<std::uint8_t>(std::clamp(std::lround(value), 0L, 255L));
                    }
            }
            return image;
        }
    }  // namespace

    Eigen::Isometry3d CameraOptions::defaultMount()
    {
        const double pitch = 6.0 * kDegree;
        const Eigen::Vector3d forward(std::cos(pitch), 0.0, -std::sin(pitch));
        const Eigen::Vector3d right(0.0, -1.0, 0.0);
        const Eigen::Vector3d down = forward.cross(right);
        Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
        T.linear().col(0) = right;
        T.linear().col(1) = down;
        T.linear().col(2) = forward;
        T.translation() = Eigen::Vector3d(1.9, 0.0, 1.6);
        return T;
    }

    std::string CameraOptions::validate() const
    {
        if (std::string problem = detail::nameProblem("name", name); !problem.empty())
            return problem;
        if (width < 16 || width > 4096 || height < 16 || height > 4096)
            return "width / height: must lie in [16, 4096] px, got " + std::to_string(width) + " x " +
                   std::to_string(height);
        if (!std::isfinite(fx) || !std::isfinite(fy) || fx <= 0.0 || fy <= 0.0)
            return "fx / fy: must be > 0, got " + std::to_string(fx) + " / " + std::to_string(fy);
        if (!std::isfinite(render_scale) || render_scale <= 0.0 || render_scale > 1.0)
            return "render_scale: must lie in (0, 1], got " + std::to_string(render_scale);
        if (!std::isfinite(exposure) || exposure <= 0.0)
            return "exposure: must be > 0, got " + std::to_string(exposure);
        if (!white_balance.allFinite() || (white_balance.array() <= 0.0).any())
            return "white_balance: every gain must be > 0, got " + std::to_string(white_balance.x()) + ", " +
                   std::to_string(white_balance.y()) + ", " + std::to_string(white_balance.z());
        if (!std::isfinite(noise_sigma) || noise_sigma < 0.0)
            return "noise_sigma: must be >= 0, got " + std::to_string(noise_sigma);
        return detail::rigidProblem("T_vehicle_camera", T_vehicle_camera);
    }

    void CameraOptions::setHorizontalFieldOfView(double degrees)
    {
        if (!(degrees > 0.0 && degrees < 180.0))
            throw InputError("camera field of view: must lie in (0, 180) deg, got " + std::to_string(degrees));
        fx = fy = 0.5 * width / std::tan(0.5 * degrees * kDegree);
    }

    drive::CameraModel cameraModel(const CameraOptions &camera, const LidarOptions &lidar)
    {
        drive::CameraModel model;
        model.name = camera.name;
        model.folder = "camera_" + camera.name;
        model.width = camera.width;
        model.height = camera.height;
        model.K << camera.fx, 0.0, (camera.width - 1) / 2.0, 0.0, camera.fy, (camera.height - 1) / 2.0, 0.0, 0.0, 1.0;
        model.distortion_model = drive::DistortionModel::None;
        model.T_camera_lidar = camera.T_vehicle_camera.inverse(Eigen::Isometry) * lidar.T_vehicle_lidar;
        return model;
    }

    cv::Mat renderCamera(const World &world, const Eigen::Isometry3d &T_world_camera, const CameraOptions &options,
                         std::uint64_t seed)
    {
        throwIfInvalid(options, "CameraOptions");
        const int cols = std::max(1, static_cast<int>(std::lround(options.width * options.render_scale)));
        const int rows = std::max(1, static_cast<int>(std::lround(options.height * options.render_scale)));
        cv::Mat radiance = castRays(world, T_world_camera, options, cols, rows, seed);
        if (cols != options.width || rows != options.height)
            cv::resize(radiance, radiance, cv::Size(options.width, options.height), 0.0, 0.0, cv::INTER_LINEAR);
        return develop(radiance, world.lighting().exposure * options.exposure, options.white_balance,
                       options.noise_sigma * world.lighting().noise_gain, seed);
    }
}  // namespace trav::sim
