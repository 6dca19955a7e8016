#include "trav/bev/Colouriser.h"

#include "CameraProjector.h"
#include "DepthBuffer.h"

#include "trav/core/Error.h"

#include <opencv2/core/check.hpp>

#include <cmath>
#include <string>

namespace trav::bev
{
    namespace
    {
        constexpr std::size_t kMaxCameras = 254;  // PointColour::camera: 254, 255 are reserved
        constexpr double kPi = 3.14159265358979323846;

        int depthCellPixels(const drive::CameraModel &camera, const BevOptions &options)
        {
            const double pixels = camera.K(0, 0) * options.depth_cell_deg * kPi / 180.0;
            return std::max(1, static_cast<int>(std::lround(pixels)));
        }

        std::string sizeText(int cols, int rows)
        {
            return std::to_string(cols) + " x " + std::to_string(rows);
        }

        void checkImage(const drive::CameraModel &camera, const cv::Mat &image)
        {
            if (image.cols == camera.width && image.rows == camera.height && image.type() == CV_8UC3)
                return;
            throw InputError("camera '" + camera.name + "': image is " + sizeText(image.cols, image.rows) + " " +
                             cv::typeToString(image.type()) + ", expected " + sizeText(camera.width, camera.height) +
                             " CV_8UC3 (BGR)");
        }

        /// The camera that colours a point: the most central one, then the nearest, then the first.
        struct Choice
        {
            int camera = -1;
            detail::ProjectedPoint at;

            bool isBetter(const detail::ProjectedPoint &candidate) const
            {
                if (camera < 0 || candidate.radius2 < at.radius2)
                    return true;
                return candidate.radius2 == at.radius2 && candidate.depth < at.depth;
            }
        };

        PointColour pixelColour(const cv::Mat &image, const detail::ProjectedPoint &at, int camera)
        {
            const int col = std::min(image.cols - 1, static_cast<int>(at.u + 0.5f));
            const int row = std::min(image.rows - 1, static_cast<int>(at.v + 0.5f));
            const cv::Vec3b &bgr = image.ptr<cv::Vec3b>(row)[col];
            return {bgr[0], bgr[1], bgr[2], static_cast<std::uint8_t>(camera)};
        }
    }  // namespace

    struct Colouriser::Impl
    {
        /// One camera's calibration and per-call state.
        struct CameraState
        {
            detail::CameraProjector projector;
            detail::DepthBuffer depth;
            std::vector<detail::ProjectedPoint> projected;  ///< per point; depth 0 = not in the image
        };

        std::vector<drive::CameraModel> cameras;
        BevOptions options;
        std::vector<CameraState> states;

        void projectAll(CameraState &state, const std::vector<Eigen::Vector3f> &xyz) const;
        bool visible(const CameraState &state, const detail::ProjectedPoint &at) const;
        ColourStats chooseColours(const std::vector<cv::Mat> &images, std::vector<PointColour> &colours);
    };

    void Colouriser::Impl::projectAll(CameraState &state, const std::vector<Eigen::Vector3f> &xyz) const
    {
        state.projected.resize(xyz.size());
        state.depth.clear();
        for (std::size_t i = 0; i < xyz.size(); ++i)
        {
            detail::ProjectedPoint &at = state.projected[i];
            if (!state.projector.project(xyz[i], at))
            {
                at.depth = 0.0f;
                continue;
            }
            state.depth.insert(at.u, at.v, at.depth);
        }
        state.depth.finish();
    }

    bool Colouriser::Impl::visible(const CameraState &state, const detail::ProjectedPoint &at) const
    {
        if (!options.depth_test)
            return true;
        const float nearest = state.depth.nearestAround(at.u, at.v);
        const float ratio = static_cast<float>(options.depth_tolerance_ratio);
        const float tolerance = static_cast<float>(options.depth_tolerance_m);
        return at.depth <= nearest * (1.0f + ratio) + tolerance;
    }

    ColourStats Colouriser::Impl::chooseColours(const std::vector<cv::Mat> &images, std::vector<PointColour> &colours)
    {
        ColourStats stats;
        stats.points = colours.size();
        stats.per_camera.assign(cameras.size(), 0);
        std::vector<int> used;  // camera indices with an image (a few, not per point)
        for (std::size_t k = 0; k < images.size(); ++k)
            if (!images[k].empty())
                used.push_back(static_cast<int>(k));
        stats.cameras_used = used.size();
        for (std::size_t i = 0; i < colours.size(); ++i)
        {
            Choice choice;
            bool in_view = false;
            for (const int k : used)
            {
                const detail::ProjectedPoint &at = states[static_cast<std::size_t>(k)].projected[i];
                if (at.depth <= 0.0f)
                    continue;
                in_view = true;
                if (visible(states[static_cast<std::size_t>(k)], at) && choice.isBetter(at))
                    choice = {k, at};
            }
            stats.in_view += in_view ? 1 : 0;
            if (choice.camera < 0)
            {
                stats.hidden += in_view ? 1 : 0;
                continue;
            }
            colours[i] = pixelColour(images[static_cast<std::size_t>(choice.camera)], choice.at, choice.camera);
            ++stats.coloured;
            ++stats.per_camera[static_cast<std::size_t>(choice.camera)];
        }
        return stats;
    }

    Colouriser::Colouriser(std::vector<drive::CameraModel> cameras, const BevOptions &options)
        : impl_(std::make_unique<Impl>())
    {
        throwIfInvalid(options, "BEV options");
        if (cameras.size() > kMaxCameras)
            throw InputError("Colouriser: at most 254 cameras, got " + std::to_string(cameras.size()));
        impl_->options = options;
        for (const drive::CameraModel &camera : cameras)
        {
            if (const std::string problem = camera.validate(); !problem.empty())
                throw InputError("camera '" + camera.name + "': " + problem);
            impl_->states.push_back({detail::CameraProjector(camera),
                                     detail::DepthBuffer(camera.width, camera.height, depthCellPixels(camera, options),
                                                         options.depth_dilation_cells),
                                     {}});
        }
        impl_->cameras = std::move(cameras);
    }

    Colouriser::~Colouriser() = default;
    Colouriser::Colouriser(Colouriser &&) noexcept = default;
    Colouriser &Colouriser::operator=(Colouriser &&) noexcept = default;

    const std::vector<drive::CameraModel> &Colouriser::cameras() const
    {
        return impl_->cameras;
    }

    ColourStats Colouriser::colourise(const std::vector<Eigen::Vector3f> &xyz_lidar, const std::vector<cv::Mat> &images,
                                      std::vector<PointColour> &colours)
    {
        if (images.size() > impl_->cameras.size())
            throw InputError("Colouriser: " + std::to_string(images.size()) + " images for " +
                             std::to_string(impl_->cameras.size()) + " cameras");
        for (std::size_t k = 0; k < images.size(); ++k)
            if (!images[k].empty())
                checkImage(impl_->cameras[k], images[k]);
        colours.assign(xyz_lidar.size(), PointColour{});
        for (std::size_t k = 0; k < images.size(); ++k)
            if (!images[k].empty())
                impl_->projectAll(impl_->states[k], xyz_lidar);
        return impl_->chooseColours(images, colours);
    }
}  // namespace trav::bev
