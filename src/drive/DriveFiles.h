#pragma once
/// \file
/// \brief Internal helpers of trav::drive: checks of per-frame images and label files shared by Drive
/// (reading) and DriveWriter (writing).

#include "trav/drive/CameraModel.h"

#include <opencv2/core.hpp>

#include <cstdint>
#include <string>
#include <vector>

namespace trav::drive::detail
{
    /// \brief Empty when `image` is CV_8UC3 of the camera's size, else why not.
    std::string cameraImageProblem(const cv::Mat &image, const CameraModel &camera);

    /// \brief Empty when `image` is standard-BEV ground truth (kBevCells square, CV_8UC1, values 0 / 128 /
    /// 255 only), else why not.
    std::string groundTruthProblem(const cv::Mat &image);

    /// \brief Whether a regular file exists at `path`.
    bool isFile(const std::string &path);

    /// \brief Reads a SemanticKITTI .label file (uint32 per point). \throws InputError naming the file
    /// when missing or not a multiple of 4 bytes.
    std::vector<std::uint32_t> readLabelFile(const std::string &path);

    /// \brief Writes labels as uint32 to `temp_path`; errors name `target`.
    void writeLabelFile(const std::string &temp_path, const std::string &target,
                        const std::vector<std::uint32_t> &labels);

    /// \brief Writes a PNG to `temp_path` with cv::imwrite; errors name `target`.
    void writePng(const std::string &temp_path, const std::string &target, const cv::Mat &image, int compression);
}  // namespace trav::drive::detail
