#include "trav/bev/BevImage.h"

#include "trav/core/Error.h"

#include <cmath>
#include <utility>

namespace trav::bev
{
    namespace
    {
        std::string layerProblem(const char *name, const cv::Mat &layer, const BevGeometry &geometry, int type)
        {
            if (layer.rows == geometry.rows() && layer.cols == geometry.cols() && layer.type() == type &&
                layer.isContinuous())
                return "";
            return std::string(name) + ": must be a continuous " + cv::typeToString(type) + " of " +
                   std::to_string(geometry.rows()) + " x " + std::to_string(geometry.cols()) + " cells, got " +
                   std::to_string(layer.rows) + " x " + std::to_string(layer.cols) + " " +
                   cv::typeToString(layer.type());
        }

        /// Writes one channel of the CHW tensor from a per-cell function.
        template <typename CellValue>
        void writeChannel(BevTensor &tensor, int channel, CellValue value_of)
        {
            const std::size_t cells = static_cast<std::size_t>(tensor.rows) * static_cast<std::size_t>(tensor.cols);
            float *out = tensor.values.data() + static_cast<std::size_t>(channel) * cells;
            for (std::size_t i = 0; i < cells; ++i)
                out[i] = value_of(i);
        }

        constexpr float kInv255 = 1.0f / 255.0f;
    }  // namespace

    BevImage BevImage::empty(const BevGeometry &geometry)
    {
        BevImage bev;
        bev.geometry = geometry;
        const int rows = geometry.rows();
        const int cols = geometry.cols();
        bev.rgb = cv::Mat::zeros(rows, cols, CV_8UC3);
        bev.height_max = cv::Mat::zeros(rows, cols, CV_32F);
        bev.height_min = cv::Mat::zeros(rows, cols, CV_32F);
        bev.height_mean = cv::Mat::zeros(rows, cols, CV_32F);
        bev.density = cv::Mat::zeros(rows, cols, CV_32F);
        bev.observed = cv::Mat::zeros(rows, cols, CV_8U);
        bev.coloured = cv::Mat::zeros(rows, cols, CV_8U);
        return bev;
    }

    std::size_t BevImage::observedCells() const
    {
        return static_cast<std::size_t>(cv::countNonZero(observed));
    }

    std::size_t BevImage::colouredCells() const
    {
        return static_cast<std::size_t>(cv::countNonZero(coloured));
    }

    double BevImage::observedFraction() const
    {
        return static_cast<double>(observedCells()) / static_cast<double>(geometry.cellCount());
    }

    double BevImage::colouredFraction() const
    {
        const std::size_t seen = observedCells();
        return seen == 0 ? 0.0 : static_cast<double>(colouredCells()) / static_cast<double>(seen);
    }

    std::string BevImage::validate() const
    {
        const std::pair<const char *, std::pair<const cv::Mat *, int>> layers[] = {
            {"rgb", {&rgb, CV_8UC3}},           {"height_max", {&height_max, CV_32F}},
            {"height_min", {&height_min, CV_32F}}, {"height_mean", {&height_mean, CV_32F}},
            {"density", {&density, CV_32F}},    {"observed", {&observed, CV_8U}},
            {"coloured", {&coloured, CV_8U}}};
        for (const auto &[name, layer] : layers)
            if (std::string problem = layerProblem(name, *layer.first, geometry, layer.second); !problem.empty())
                return problem;
        return "";
    }

    std::vector<std::string> channelNames(BevChannels channels)
    {
        std::vector<std::string> names = {"r", "g", "b"};
        if (channels == BevChannels::RgbAndGeometry)
            names.insert(names.end(),
                         {"height_max", "height_min", "height_mean", "log_density", "observed", "coloured"});
        return names;
    }

    BevTensor toNetworkInput(const BevImage &bev, BevChannels channels)
    {
        throwIfInvalid(bev, "toNetworkInput: BEV");
        BevTensor tensor;
        tensor.names = channelNames(channels);
        tensor.channels = static_cast<int>(tensor.names.size());
        tensor.rows = bev.geometry.rows();
        tensor.cols = bev.geometry.cols();
        tensor.values.resize(static_cast<std::size_t>(tensor.channels) * bev.geometry.cellCount());
        const auto *rgb = bev.rgb.ptr<cv::Vec3b>(0);
        for (int c = 0; c < 3; ++c)  // OpenCV's B, G, R -> R, G, B
            writeChannel(tensor, c, [&](std::size_t i) { return rgb[i][2 - c] * kInv255; });
        if (channels == BevChannels::Rgb)
            return tensor;
        const cv::Mat *heights[] = {&bev.height_max, &bev.height_min, &bev.height_mean};
        for (int c = 0; c < 3; ++c)
        {
            const float *height = heights[c]->ptr<float>(0);
            writeChannel(tensor, 3 + c, [height](std::size_t i) { return height[i]; });
        }
        const auto *density = bev.density.ptr<float>(0);
        writeChannel(tensor, 6, [&](std::size_t i) { return std::log1p(density[i]); });
        const auto *observed = bev.observed.ptr<std::uint8_t>(0);
        writeChannel(tensor, 7, [&](std::size_t i) { return observed[i] != 0 ? 1.0f : 0.0f; });
        const auto *coloured = bev.coloured.ptr<std::uint8_t>(0);
        writeChannel(tensor, 8, [&](std::size_t i) { return coloured[i] != 0 ? 1.0f : 0.0f; });
        return tensor;
    }
}  // namespace trav::bev
