#include "trav/io/MapServerIO.h"

#include "ImageFiles.h"
#include "MapServerDetail.h"
#include "YamlFields.h"

#include "trav/core/Error.h"
#include "trav/io/AtomicFile.h"

#include <opencv2/imgcodecs.hpp>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <sstream>

namespace trav::io
{
    namespace
    {
        /// GraphicsMagick's 16-bit quantum range: nav2 sees every channel on this scale.
        constexpr double kMaxQuantum = 65535.0;

        MapMode parseMode(const detail::YamlFields &fields)
        {
            if (!fields.node("mode").IsDefined())
                return MapMode::Trinary;
            if (fields.node("mode").IsNull())
                fields.fail("mode", "has no value (leave the key out for the default, trinary)");
            std::string name = fields.requireString("mode");
            std::transform(name.begin(), name.end(), name.begin(),
                           [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
            if (name == "trinary")
                return MapMode::Trinary;
            if (name == "scale")
                return MapMode::Scale;
            if (name == "raw")
                return MapMode::Raw;
            fields.fail("mode", "unknown mode '" + fields.node("mode").Scalar() + "' (expected trinary, scale or raw)");
        }

        void readOrigin(const detail::YamlFields &fields, MapServerMetadata &metadata)
        {
            const std::vector<double> origin = fields.requireNumberList("origin", 3);
            metadata.origin = Eigen::Vector2d(origin[0], origin[1]);
            metadata.origin_yaw = origin[2];
            if (origin[2] != 0.0)
                fields.fail("origin",
                            "yaw " + detail::formatNumber(origin[2]) + " rad is not 0: rotated maps are not supported");
        }

        void readThresholds(const detail::YamlFields &fields, MapServerMetadata &metadata)
        {
            metadata.occupied_thresh = fields.requireNumber("occupied_thresh");
            metadata.free_thresh = fields.requireNumber("free_thresh");
            const auto requireUnit = [&](const char *key, double value) {
                if (value < 0.0 || value > 1.0)
                    fields.fail(key, "must lie in [0, 1], got " + detail::formatNumber(value));
            };
            requireUnit("occupied_thresh", metadata.occupied_thresh);
            requireUnit("free_thresh", metadata.free_thresh);
            if (metadata.free_thresh >= metadata.occupied_thresh)
                fields.fail("free_thresh", "must be smaller than occupied_thresh (" +
                                               detail::formatNumber(metadata.occupied_thresh) + "), got " +
                                               detail::formatNumber(metadata.free_thresh));
        }

        /// The channel values of one pixel on GraphicsMagick's 16-bit quantum scale.
        struct PixelQuanta
        {
            double red_green_blue_sum = 0.0;
            double alpha = kMaxQuantum;
        };

        template <typename T>
        PixelQuanta quantaOf(const cv::Mat &image, int row, int col, double to_quantum)
        {
            const T *pixel = image.ptr<T>(row) + static_cast<std::ptrdiff_t>(col) * image.channels();
            PixelQuanta quanta;
            switch (image.channels())
            {
                case 1:
                case 2:
                    quanta.red_green_blue_sum = 3.0 * pixel[0] * to_quantum;
                    break;
                default:
                    quanta.red_green_blue_sum = (double(pixel[0]) + pixel[1] + pixel[2]) * to_quantum;
            }
            if (image.channels() == 2 || image.channels() == 4)
                quanta.alpha = pixel[image.channels() - 1] * to_quantum;
            return quanta;
        }

        PixelQuanta quantaOf(const cv::Mat &image, int row, int col)
        {
            if (image.depth() == CV_16U)
                return quantaOf<std::uint16_t>(image, row, col, 1.0);
            return quantaOf<std::uint8_t>(image, row, col, kMaxQuantum / 255.0);
        }

        bool hasAlpha(const cv::Mat &image)
        {
            return image.channels() == 2 || image.channels() == 4;
        }

        /// nav2's shade: the channel mean (alpha averaged in for Trinary images with alpha) / MaxRGB.
        double shadeOf(const PixelQuanta &quanta, bool average_alpha)
        {
            if (average_alpha)
                return (quanta.red_green_blue_sum + quanta.alpha) / 4.0 / kMaxQuantum;
            return quanta.red_green_blue_sum / 3.0 / kMaxQuantum;
        }

        OccupancyLayer occupancyOfImage(const cv::Mat &image, const MapServerMetadata &metadata)
        {
            const bool average_alpha = metadata.mode == MapMode::Trinary && hasAlpha(image);
            OccupancyLayer values(image.cols, image.rows);
            for (int row = 0; row < image.rows; ++row)
                for (int col = 0; col < image.cols; ++col)
                {
                    const PixelQuanta quanta = quantaOf(image, row, col);
                    const bool opaque = quanta.alpha == kMaxQuantum;
                    values(col, image.rows - 1 - row) =
                        occupancyFromShade(shadeOf(quanta, average_alpha), opaque, metadata);
                }
            return values;
        }

        cv::Mat readMapImage(const MapServerMetadata &metadata)
        {
            return detail::readImageFile(metadata.image,
                                         detail::describeImage(metadata.image, "image", metadata.yaml_path));
        }

        std::uint8_t scaleGrey(std::int8_t value)
        {
            return static_cast<std::uint8_t>(std::lround(255.0 * (100 - value) / 100.0));
        }

        cv::Mat scaleImage(const TraversabilityMap &map)
        {
            const OccupancyGrid grid = occupancyFromTraversability(map);
            const int rows = map.geometry().sizeY();
            const int cols = map.geometry().sizeX();
            cv::Mat image(rows, cols, CV_8UC4);
            for (int row = 0; row < rows; ++row)
                for (int col = 0; col < cols; ++col)
                {
                    const std::int8_t value = grid.values(col, rows - 1 - row);
                    const bool unknown = value == kOccupancyUnknown;
                    const std::uint8_t grey = unknown ? 128 : scaleGrey(value);
                    image.at<cv::Vec4b>(row, col) = cv::Vec4b(grey, grey, grey, unknown ? 0 : 255);
                }
            return image;
        }
    }  // namespace

    const char *toString(MapMode mode)
    {
        switch (mode)
        {
            case MapMode::Trinary:
                return "trinary";
            case MapMode::Scale:
                return "scale";
            case MapMode::Raw:
                return "raw";
        }
        return "unknown";
    }

    MapServerMetadata loadMapServerYaml(const std::string &yaml_path)
    {
        const detail::YamlFields fields(detail::loadYamlFile(yaml_path, "map YAML"), yaml_path);
        MapServerMetadata metadata;
        metadata.yaml_path = yaml_path;
        metadata.image = detail::resolveAgainst(detail::folderOf(yaml_path), fields.requireString("image"));
        metadata.resolution = fields.requireNumber("resolution");
        if (metadata.resolution <= 0.0)
            fields.fail("resolution", "must be > 0 [m per cell], got " + detail::formatNumber(metadata.resolution));
        readOrigin(fields, metadata);
        metadata.negate = fields.requireIntOrBool("negate");
        readThresholds(fields, metadata);
        metadata.mode = parseMode(fields);
        return metadata;
    }

    std::int8_t occupancyFromShade(double shade, bool opaque, const MapServerMetadata &metadata)
    {
        const double occ = metadata.negate ? shade : 1.0 - shade;
        const double occupied = metadata.occupied_thresh;
        const double free = metadata.free_thresh;
        switch (metadata.mode)
        {
            case MapMode::Trinary:
                if (occupied < occ)
                    return kOccupancyOccupied;
                return occ < free ? kOccupancyFree : kOccupancyUnknown;
            case MapMode::Scale:
                if (!opaque)
                    return kOccupancyUnknown;
                if (occupied < occ)
                    return kOccupancyOccupied;
                if (occ < free)
                    return kOccupancyFree;
                return static_cast<std::int8_t>(std::rint((occ - free) / (occupied - free) * 100.0));
            case MapMode::Raw:
            {
                const double value = std::round(shade * 255.0);
                return (value >= 0.0 && value <= 100.0) ? static_cast<std::int8_t>(value) : kOccupancyUnknown;
            }
        }
        return kOccupancyUnknown;
    }

    OccupancyGrid loadMapServerOccupancy(const std::string &yaml_path)
    {
        const MapServerMetadata metadata = loadMapServerYaml(yaml_path);
        const cv::Mat image = readMapImage(metadata);
        return {detail::geometryOf(metadata, image.cols, image.rows), occupancyOfImage(image, metadata)};
    }

    std::string MapServerImport::validate() const
    {
        if (lethal_threshold < 1 || lethal_threshold > 100)
            return "lethal_threshold must lie in 1..100, got " + std::to_string(lethal_threshold);
        return {};
    }

    TraversabilityMap occupancyToTraversability(const OccupancyGrid &grid, const MapServerImport &import)
    {
        throwIfInvalid(import, "MapServerImport");
        const GridGeometry &geometry = grid.geometry;
        FloatLayer probability = FloatLayer::Zero(geometry.sizeX(), geometry.sizeY());
        MaskLayer observed = MaskLayer::Zero(geometry.sizeX(), geometry.sizeY());
        MaskLayer lethal = MaskLayer::Zero(geometry.sizeX(), geometry.sizeY());
        for (int y = 0; y < geometry.sizeY(); ++y)
            for (int x = 0; x < geometry.sizeX(); ++x)
            {
                const int value = grid.values(x, y);
                if (value < kOccupancyUnknown || value > kOccupancyOccupied)
                    throw InputError("occupancyToTraversability: cell (" + std::to_string(x) + ", " +
                                     std::to_string(y) + ") has occupancy " + std::to_string(value) +
                                     ", expected -1..100");
                if (value == kOccupancyUnknown && import.track_unknown)
                    continue;
                const int occupancy = std::max(value, 0);
                observed(x, y) = 1;
                lethal(x, y) = occupancy >= import.lethal_threshold ? 1 : 0;
                probability(x, y) = lethal(x, y) != 0 ? 0.0F : 1.0F - static_cast<float>(occupancy) / 100.0F;
            }
        TraversabilityMap map(geometry);
        map.setLayers(std::move(probability), std::move(observed), std::move(lethal));
        return map;
    }

    TraversabilityMap loadMapServerMap(const std::string &yaml_path, const MapServerImport &import)
    {
        throwIfInvalid(import, "loadMapServerMap('" + yaml_path + "')");
        return occupancyToTraversability(loadMapServerOccupancy(yaml_path), import);
    }

    OccupancyGrid occupancyFromTraversability(const TraversabilityMap &map)
    {
        const GridGeometry &geometry = map.geometry();
        OccupancyGrid grid{geometry, OccupancyLayer::Constant(geometry.sizeX(), geometry.sizeY(), kOccupancyUnknown)};
        for (int y = 0; y < geometry.sizeY(); ++y)
            for (int x = 0; x < geometry.sizeX(); ++x)
            {
                if (map.observedLayer()(x, y) == 0)
                    continue;
                if (map.lethalLayer()(x, y) != 0)
                {
                    grid.values(x, y) = kOccupancyOccupied;
                    continue;
                }
                const long value = std::lround(100.0 * (1.0 - map.probabilityLayer()(x, y)));
                grid.values(x, y) = static_cast<std::int8_t>(std::clamp(value, 0L, 99L));
            }
        return grid;
    }

    std::string MapServerSave::validate() const
    {
        if (mode == MapMode::Raw)
            return "mode raw cannot be written (use trinary or scale)";
        return {};
    }

    void saveMapServerMap(const TraversabilityMap &map, const std::string &yaml_path, const MapServerSave &options)
    {
        throwIfInvalid(options, "saveMapServerMap('" + yaml_path + "')");
        const bool scale = options.mode == MapMode::Scale;
        const std::string image_path = detail::withoutExtension(yaml_path) + (scale ? ".png" : ".pgm");
        const cv::Mat image = scale ? scaleImage(map) : detail::trinaryImage(map);
        const std::string yaml =
            scale ? detail::mapServerYamlText(detail::fileNameOf(image_path), map.geometry(), MapMode::Scale, false,
                                              1.0, 0.0)
                  : detail::mapServerYamlText(detail::fileNameOf(image_path), map.geometry(), MapMode::Trinary, false,
                                              detail::kTrinaryOccupiedThresh, detail::kTrinaryFreeThresh);
        writeFilesAtomically({
            {image_path,
             [&](const std::string &temp) {
                 detail::writeImageFile(temp, image_path, image, {cv::IMWRITE_PNG_COMPRESSION, 9});
             }},
            {yaml_path, [&](const std::string &temp) { detail::writeTextFile(temp, yaml_path, yaml); }},
        });
    }

    RawImageLayer loadRawImageLayer(const std::string &yaml_path)
    {
        RawImageLayer layer;
        layer.metadata = loadMapServerYaml(yaml_path);
        const cv::Mat image = readMapImage(layer.metadata);
        if (image.depth() != CV_8U)
            throw InputError(detail::describeImage(layer.metadata.image, "image", yaml_path) +
                             ": a raw image layer must be 8-bit");
        layer.geometry = detail::geometryOf(layer.metadata, image.cols, image.rows);
        layer.values.resize(image.cols, image.rows);
        for (int row = 0; row < image.rows; ++row)
            for (int col = 0; col < image.cols; ++col)
            {
                const double sum = quantaOf<std::uint8_t>(image, row, col, 1.0).red_green_blue_sum;
                layer.values(col, image.rows - 1 - row) = static_cast<std::uint8_t>(std::lround(sum / 3.0));
            }
        return layer;
    }

    namespace detail
    {
        cv::Mat trinaryImage(const TraversabilityMap &map)
        {
            MaskLayer pixels = MaskLayer::Constant(map.geometry().sizeX(), map.geometry().sizeY(), kTrinaryFreePixel);
            for (int y = 0; y < map.geometry().sizeY(); ++y)
                for (int x = 0; x < map.geometry().sizeX(); ++x)
                {
                    if (map.observedLayer()(x, y) == 0)
                        pixels(x, y) = kTrinaryUnknownPixel;
                    else if (map.lethalLayer()(x, y) != 0)
                        pixels(x, y) = kTrinaryOccupiedPixel;
                }
            return imageFromLayer<std::uint8_t>(pixels, CV_8UC1);
        }

        std::string mapServerYamlText(const std::string &image_name, const GridGeometry &geometry, MapMode mode,
                                      bool negate, double occupied_thresh, double free_thresh)
        {
            std::ostringstream yaml;
            yaml << "image: " << quoted(image_name) << '\n'
                 << "mode: " << toString(mode) << '\n'
                 << "resolution: " << formatNumber(geometry.resolution()) << '\n'
                 << "origin: [" << formatNumber(geometry.origin().x()) << ", " << formatNumber(geometry.origin().y())
                 << ", 0.0]\n"
                 << "negate: " << (negate ? 1 : 0) << '\n'
                 << "occupied_thresh: " << formatNumber(occupied_thresh) << '\n'
                 << "free_thresh: " << formatNumber(free_thresh) << '\n';
            return yaml.str();
        }

        GridGeometry geometryOf(const MapServerMetadata &metadata, int cols, int rows)
        {
            try
            {
                return GridGeometry(metadata.resolution, metadata.origin, cols, rows);
            }
            catch (const InputError &e)
            {
                throw InputError("map YAML '" + metadata.yaml_path + "': " + e.what());
            }
        }

        std::string describeImage(const std::string &image, const std::string &field, const std::string &yaml)
        {
            return "image '" + image + "' named by field '" + field + "' of '" + yaml + "'";
        }
    }  // namespace detail
}  // namespace trav::io
