#include "DriveFiles.h"

#include "trav/core/Error.h"
#include "trav/drive/DriveSpec.h"

#include <opencv2/imgcodecs.hpp>

#include <filesystem>
#include <fstream>

namespace trav::drive::detail
{
    namespace
    {
        std::string sizeText(const cv::Mat &image)
        {
            return std::to_string(image.cols) + " x " + std::to_string(image.rows);
        }

        bool onlyGroundTruthValues(const cv::Mat &image)
        {
            for (int row = 0; row < image.rows; ++row)
            {
                const std::uint8_t *pixels = image.ptr<std::uint8_t>(row);
                for (int col = 0; col < image.cols; ++col)
                    if (pixels[col] != kGtTraversable && pixels[col] != kGtNonTraversable && pixels[col] != kGtUnknown)
                        return false;
            }
            return true;
        }
    }  // namespace

    std::string cameraImageProblem(const cv::Mat &image, const CameraModel &camera)
    {
        if (image.cols != camera.width || image.rows != camera.height)
            return "the image is " + sizeText(image) + " px, but camera '" + camera.name + "' is " +
                   std::to_string(camera.width) + " x " + std::to_string(camera.height) + " px (drive.yaml)";
        if (image.type() != CV_8UC3)
            return "the image must be 8-bit BGR (CV_8UC3)";
        return "";
    }

    std::string groundTruthProblem(const cv::Mat &image)
    {
        if (image.cols != kBevCells || image.rows != kBevCells)
            return "ground truth is " + sizeText(image) + " cells, must be " + std::to_string(kBevCells) + " x " +
                   std::to_string(kBevCells) + " (the standard BEV)";
        if (image.type() != CV_8UC1)
            return "ground truth must be 8-bit single channel";
        if (!onlyGroundTruthValues(image))
            return "ground truth may only hold 0 (non-traversable), 128 (unknown) and 255 (traversable)";
        return "";
    }

    bool isFile(const std::string &path)
    {
        std::error_code error;
        return std::filesystem::is_regular_file(path, error);
    }

    std::vector<std::uint32_t> readLabelFile(const std::string &path)
    {
        if (!isFile(path))
            throw InputError(path + ": missing point label file");
        std::error_code error;
        const std::uintmax_t size = std::filesystem::file_size(path, error);
        if (error || size % sizeof(std::uint32_t) != 0)
            throw InputError(path + ": truncated point label file: " + std::to_string(size) +
                             " bytes is not a multiple of 4 (uint32 per point)");
        std::vector<std::uint32_t> labels(static_cast<std::size_t>(size / sizeof(std::uint32_t)));
        std::ifstream in(path, std::ios::binary);
        in.read(reinterpret_cast<char *>(labels.data()), static_cast<std::streamsize>(size));
        if (!in)
            throw InputError(path + ": cannot read the point label file");
        return labels;
    }

    void writeLabelFile(const std::string &temp_path, const std::string &target,
                        const std::vector<std::uint32_t> &labels)
    {
        std::ofstream out(temp_path, std::ios::binary | std::ios::trunc);
        out.write(reinterpret_cast<const char *>(labels.data()),
                  static_cast<std::streamsize>(labels.size() * sizeof(std::uint32_t)));
        out.close();
        if (!out)
            throw InputError(target + ": cannot write the point label file");
    }

    void writePng(const std::string &temp_path, const std::string &target, const cv::Mat &image, int compression)
    {
        bool written = false;
        try
        {
            written = cv::imwrite(temp_path, image, {cv::IMWRITE_PNG_COMPRESSION, compression});
        }
        catch (const cv::Exception &e)
        {
            throw InputError(target + ": cannot write the image: " + e.what());
        }
        if (!written)
            throw InputError(target + ": cannot write the image");
    }
}  // namespace trav::drive::detail
