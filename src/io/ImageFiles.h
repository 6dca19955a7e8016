#pragma once
/// \file
/// \brief Internal helpers of trav::io: reading and writing images with OpenCV, and converting between
/// images (row 0 = top) and layers indexed (x, y) with y up.

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include <string>
#include <vector>

namespace trav::io::detail
{
    /// \brief Reads an image file unchanged (bit depth and channels as stored).
    /// \param what a description for messages, e.g. "image 'map.pgm' named by field 'image' of 'map.yaml'"
    /// \throws InputError naming the path when it is missing, unreadable or not a supported image.
    cv::Mat readImageFile(const std::string &path, const std::string &what);

    /// \brief Writes an image with cv::imwrite to `temp_path`, reporting failures against `target`.
    /// \throws InputError naming `target` when OpenCV fails or reports failure.
    void writeImageFile(const std::string &temp_path, const std::string &target, const cv::Mat &image,
                        const std::vector<int> &params = {});

    /// \brief Writes text to `temp_path`, reporting failures against `target`.
    /// \throws InputError naming `target` when the write fails.
    void writeTextFile(const std::string &temp_path, const std::string &target, const std::string &text);

    /// \brief The layer (x, y) of a single-channel image: element (x, y) = image row (rows - 1 - y),
    /// column x.
    template <typename T>
    Eigen::Array<T, Eigen::Dynamic, Eigen::Dynamic> layerFromImage(const cv::Mat &image)
    {
        Eigen::Array<T, Eigen::Dynamic, Eigen::Dynamic> layer(image.cols, image.rows);
        for (int row = 0; row < image.rows; ++row)
        {
            const T *pixels = image.ptr<T>(row);
            const int y = image.rows - 1 - row;
            for (int x = 0; x < image.cols; ++x)
                layer(x, y) = pixels[x];
        }
        return layer;
    }

    /// \brief The single-channel image of a layer (x, y): the inverse of layerFromImage().
    template <typename T>
    cv::Mat imageFromLayer(const Eigen::Array<T, Eigen::Dynamic, Eigen::Dynamic> &layer, int cv_type)
    {
        const int rows = static_cast<int>(layer.cols());
        const int cols = static_cast<int>(layer.rows());
        cv::Mat image(rows, cols, cv_type);
        for (int row = 0; row < rows; ++row)
        {
            T *pixels = image.ptr<T>(row);
            const int y = rows - 1 - row;
            for (int x = 0; x < cols; ++x)
                pixels[x] = layer(x, y);
        }
        return image;
    }

    /// \brief The file's folder ("." for a bare name).
    std::string folderOf(const std::string &path);
    /// \brief `path` itself when absolute, else `path` relative to `folder` (like nav2: folder + '/' + path).
    std::string resolveAgainst(const std::string &folder, const std::string &path);
    /// \brief `path` without its last extension ("maps/a.yaml" -> "maps/a").
    std::string withoutExtension(const std::string &path);
    /// \brief The file name of a path ("maps/a.pgm" -> "a.pgm").
    std::string fileNameOf(const std::string &path);
}  // namespace trav::io::detail
