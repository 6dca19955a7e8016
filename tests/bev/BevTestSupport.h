#pragma once
/// \file
/// \brief Helpers of the trav::bev tests: a temporary folder, the shared data folder, cameras and images
/// that make projections checkable, InputError checks.

#include "TempDir.h"

#include "trav/core/Error.h"
#include "trav/drive/CameraModel.h"

#include <gtest/gtest.h>
#include <opencv2/core.hpp>

#include <cstdlib>
#include <filesystem>
#include <functional>
#include <initializer_list>
#include <stdexcept>
#include <string>

namespace trav::bev::test
{
    namespace fs = std::filesystem;

    /// \brief A fresh folder under the system's temp folder, removed with its contents at the end.
    using TempDir = trav::test::TempDir;

    /// \brief The folder of a real drive under shared/data; empty when absent.
    inline std::string realDrive(const std::string &name)
    {
#ifdef TRAV_SHARED_DATA_DIR
        const fs::path folder = fs::path(TRAV_SHARED_DATA_DIR) / name;
        std::error_code error;
        if (fs::is_directory(folder, error))
            return folder.string();
#endif
        return "";
    }

    /// \brief Expects `call` to throw InputError whose message contains every one of `parts`.
    inline void expectInputError(const std::function<void()> &call, std::initializer_list<std::string> parts)
    {
        try
        {
            call();
            ADD_FAILURE() << "expected an InputError";
        }
        catch (const InputError &e)
        {
            const std::string message = e.what();
            for (const std::string &part : parts)
                EXPECT_NE(message.find(part), std::string::npos) << "message '" << message << "' lacks '" << part << "'";
        }
    }

    /// \brief The rotation that makes a camera look along the LiDAR's +x (camera z), with camera x = LiDAR -y
    /// and camera y = LiDAR -z (an upright forward camera).
    inline Eigen::Matrix3d forwardLooking()
    {
        Eigen::Matrix3d R;
        R << 0, -1, 0, 0, 0, -1, 1, 0, 0;
        return R;
    }

    /// \brief A forward-looking camera at the LiDAR's origin, `width` x `height` px, focal length `f` [px],
    /// principal point at the centre, optionally yawed by `yaw` [rad] to the left (about the LiDAR's z).
    inline drive::CameraModel forwardCamera(const std::string &name, int width, int height, double f, double yaw = 0.0)
    {
        drive::CameraModel camera;
        camera.name = name;
        camera.folder = "camera_" + name;
        camera.width = width;
        camera.height = height;
        camera.K << f, 0.0, (width - 1) / 2.0, 0.0, f, (height - 1) / 2.0, 0.0, 0.0, 1.0;
        camera.T_camera_lidar.linear() =
            forwardLooking() * Eigen::AngleAxisd(-yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
        return camera;
    }

    /// \brief An image whose every pixel says where it is: B = col & 255, G = row & 255,
    /// R = (col >> 8) | ((row >> 8) << 4) (so up to 4096 x 4096 px).
    inline cv::Mat coordinateImage(int width, int height)
    {
        cv::Mat image(height, width, CV_8UC3);
        for (int row = 0; row < height; ++row)
            for (int col = 0; col < width; ++col)
                image.at<cv::Vec3b>(row, col) = cv::Vec3b(static_cast<std::uint8_t>(col & 255),
                                                          static_cast<std::uint8_t>(row & 255),
                                                          static_cast<std::uint8_t>((col >> 8) | ((row >> 8) << 4)));
        return image;
    }

    /// \brief The pixel (col, row) a coordinateImage() colour came from.
    inline cv::Point pixelOfColour(std::uint8_t b, std::uint8_t g, std::uint8_t r)
    {
        return {b | ((r & 15) << 8), g | ((r >> 4) << 8)};
    }

    inline cv::Mat uniformImage(int width, int height, const cv::Vec3b &bgr)
    {
        return cv::Mat(height, width, CV_8UC3, cv::Scalar(bgr[0], bgr[1], bgr[2]));
    }
}  // namespace trav::bev::test
