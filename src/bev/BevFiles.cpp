#include "trav/bev/BevFiles.h"

#include "trav/core/Error.h"
#include "trav/io/ImageFile.h"
#include "trav/io/AtomicFile.h"

#include <opencv2/imgcodecs.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <system_error>
#include <vector>

namespace trav::bev
{
    namespace fs = std::filesystem;

    namespace
    {
        constexpr const char *kRgbFolder = "bev_rgb";
        constexpr const char *kGeomFolder = "bev_geom";
        constexpr int kPngCompression = 3;
        /// Channels of the bev_geom cv::Mat (OpenCV's order B, G, R, A = PNG's B, G, R, A).
        enum GeomChannel
        {
            kHeightMean = 0,
            kHeightMin = 1,
            kHeightMax = 2,
            kFlags = 3
        };

        std::uint16_t encodeHeight(float metres)
        {
            const double units = std::round(static_cast<double>(metres) * kGeomMillimetresPerMetre) + kGeomHeightOffset;
            return static_cast<std::uint16_t>(std::clamp(units, 0.0, 65535.0));
        }

        float decodeHeight(std::uint16_t value)
        {
            return static_cast<float>((static_cast<int>(value) - kGeomHeightOffset) / kGeomMillimetresPerMetre);
        }

        std::uint16_t encodeFlags(bool observed, bool coloured, float density)
        {
            const double clamped = std::clamp(std::round(static_cast<double>(density)), 0.0,
                                              static_cast<double>(kGeomDensityMask));
            return static_cast<std::uint16_t>((observed ? kGeomObservedBit : 0) | (coloured ? kGeomColouredBit : 0) |
                                              static_cast<std::uint16_t>(clamped));
        }

        cv::Mat encodeGeometry(const BevImage &bev)
        {
            cv::Mat geom(bev.geometry.rows(), bev.geometry.cols(), CV_16UC4);
            auto *out = geom.ptr<cv::Vec4w>(0);
            for (std::size_t i = 0; i < bev.geometry.cellCount(); ++i)
            {
                out[i][kHeightMean] = encodeHeight(bev.height_mean.ptr<float>(0)[i]);
                out[i][kHeightMin] = encodeHeight(bev.height_min.ptr<float>(0)[i]);
                out[i][kHeightMax] = encodeHeight(bev.height_max.ptr<float>(0)[i]);
                out[i][kFlags] = encodeFlags(bev.observed.ptr<std::uint8_t>(0)[i] != 0,
                                             bev.coloured.ptr<std::uint8_t>(0)[i] != 0, bev.density.ptr<float>(0)[i]);
            }
            return geom;
        }

        void decodeGeometry(const cv::Mat &geom, BevImage &bev)
        {
            const auto *in = geom.ptr<cv::Vec4w>(0);
            for (std::size_t i = 0; i < bev.geometry.cellCount(); ++i)
            {
                bev.height_mean.ptr<float>(0)[i] = decodeHeight(in[i][kHeightMean]);
                bev.height_min.ptr<float>(0)[i] = decodeHeight(in[i][kHeightMin]);
                bev.height_max.ptr<float>(0)[i] = decodeHeight(in[i][kHeightMax]);
                const std::uint16_t flags = in[i][kFlags];
                bev.observed.ptr<std::uint8_t>(0)[i] = (flags & kGeomObservedBit) != 0 ? 255 : 0;
                bev.coloured.ptr<std::uint8_t>(0)[i] = (flags & kGeomColouredBit) != 0 ? 255 : 0;
                bev.density.ptr<float>(0)[i] = static_cast<float>(flags & kGeomDensityMask);
            }
        }

        void checkStem(const std::string &stem)
        {
            const bool plain = !stem.empty() && stem != "." && stem != ".." &&
                               stem.find_first_of("/\\") == std::string::npos;
            if (!plain)
                throw InputError("BEV files: stem '" + stem + "' is not a plain file name");
        }

        void createFolder(const fs::path &folder)
        {
            std::error_code error;
            fs::create_directories(folder, error);
            if (error)
                throw InputError(folder.string() + ": cannot create the folder: " + error.message());
        }

        io::PendingFile pngFile(const fs::path &path, const cv::Mat &image)
        {
            return {path.string(), [image, path](const std::string &temp_path)
                    {
                        const std::vector<int> parameters = {cv::IMWRITE_PNG_COMPRESSION, kPngCompression};
                        if (!cv::imwrite(temp_path, image, parameters))
                            throw InputError(path.string() + ": cannot write the PNG");
                    }};
        }

        cv::Mat readPng(const fs::path &path, int type)
        {
            const cv::Mat image = io::readImage(path.string(), cv::IMREAD_UNCHANGED, path.string());
            if (image.type() != type)
                throw InputError(path.string() + ": must be " + cv::typeToString(type) + ", got " +
                                 cv::typeToString(image.type()));
            return image;
        }
    }  // namespace

    void writeBevFrame(const BevImage &bev, const std::string &out_dir, const std::string &stem)
    {
        throwIfInvalid(bev, "writeBevFrame: BEV");
        checkStem(stem);
        const fs::path rgb_folder = fs::path(out_dir) / kRgbFolder;
        const fs::path geom_folder = fs::path(out_dir) / kGeomFolder;
        createFolder(rgb_folder);
        createFolder(geom_folder);
        io::writeFilesAtomically({pngFile(rgb_folder / (stem + ".png"), bev.rgb),
                                  pngFile(geom_folder / (stem + ".png"), encodeGeometry(bev))});
    }

    BevImage readBevFrame(const std::string &dir, const std::string &stem, double resolution)
    {
        checkStem(stem);
        if (!std::isfinite(resolution) || resolution <= 0.0)
            throw InputError("readBevFrame: resolution must be finite and > 0, got " + std::to_string(resolution));
        const fs::path rgb_path = fs::path(dir) / kRgbFolder / (stem + ".png");
        const fs::path geom_path = fs::path(dir) / kGeomFolder / (stem + ".png");
        const cv::Mat rgb = readPng(rgb_path, CV_8UC3);
        const cv::Mat geom = readPng(geom_path, CV_16UC4);
        if (rgb.size() != geom.size())
            throw InputError(geom_path.string() + ": " + std::to_string(geom.cols) + " x " + std::to_string(geom.rows) +
                             " px, but " + rgb_path.string() + " is " + std::to_string(rgb.cols) + " x " +
                             std::to_string(rgb.rows));
        BevImage bev = BevImage::empty(BevGeometry(rgb.rows, rgb.cols, resolution));
        rgb.copyTo(bev.rgb);
        decodeGeometry(geom, bev);
        return bev;
    }
}  // namespace trav::bev
