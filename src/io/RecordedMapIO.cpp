#include "trav/io/RecordedMapIO.h"

#include "ImageFiles.h"
#include "MapServerDetail.h"
#include "YamlFields.h"

#include "trav/core/Error.h"
#include "trav/io/AtomicFile.h"
#include "trav/io/MapServerIO.h"
#include "trav/io/MovingAiIO.h"

#include <opencv2/imgcodecs.hpp>

#include <algorithm>
#include <cctype>
#include <cmath>

namespace trav::io
{
    namespace
    {
        constexpr std::uint16_t kUnobservedValue = 65535;
        constexpr double kProbabilityScale = 65534.0;
        constexpr std::uint8_t kLethalValue = 255;

        using Uint16Layer = Eigen::Array<std::uint16_t, Eigen::Dynamic, Eigen::Dynamic>;

        Uint16Layer encodedProbability(const TraversabilityMap &map)
        {
            const FloatLayer &p = map.probabilityLayer();
            Uint16Layer encoded(p.rows(), p.cols());
            for (Eigen::Index y = 0; y < p.cols(); ++y)
                for (Eigen::Index x = 0; x < p.rows(); ++x)
                    encoded(x, y) = map.observedLayer()(x, y) == 0
                                        ? kUnobservedValue
                                        : static_cast<std::uint16_t>(std::lround(p(x, y) * kProbabilityScale));
            return encoded;
        }

        std::string recordedYamlText(const TraversabilityMap &map, const std::string &trinary,
                                     const std::string &probability, const std::string &lethal)
        {
            return detail::mapServerYamlText(detail::fileNameOf(trinary), map.geometry(), MapMode::Trinary, false,
                                             detail::kTrinaryOccupiedThresh, detail::kTrinaryFreeThresh) +
                   "trav:\n  format: " + kRecordedMapFormat +
                   "\n  probability: " + detail::quoted(detail::fileNameOf(probability)) +
                   "\n  lethal: " + detail::quoted(detail::fileNameOf(lethal)) + '\n';
        }

        PendingFile imageFile(const std::string &path, const cv::Mat &image)
        {
            return {path, [path, image](const std::string &temp) {
                        detail::writeImageFile(temp, path, image, {cv::IMWRITE_PNG_COMPRESSION, 9});
                    }};
        }

        /// The trav: block's fields, with the images it names resolved against the YAML's folder.
        struct RecordedFields
        {
            std::string probability;
            std::string lethal;
        };

        RecordedFields readTravBlock(const YAML::Node &document, const std::string &yaml_path)
        {
            const detail::YamlFields top(document, yaml_path);
            if (!top.has("trav"))
                top.fail("trav", "missing (a recorded map needs a 'trav:' block)");
            const detail::YamlFields trav = top.requireMapping("trav");
            const std::string format = trav.requireString("format");
            if (format != kRecordedMapFormat)
                trav.fail("format",
                          "unsupported format '" + format + "' (this version reads " + kRecordedMapFormat + ")");
            const std::string folder = detail::folderOf(yaml_path);
            return {detail::resolveAgainst(folder, trav.requireString("probability")),
                    detail::resolveAgainst(folder, trav.requireString("lethal"))};
        }

        cv::Mat readSingleChannel(const std::string &path, const std::string &field, const std::string &yaml_path,
                                  int depth, const char *depth_name)
        {
            const std::string what = detail::describeImage(path, field, yaml_path);
            const cv::Mat image = detail::readImageFile(path, what);
            if (image.channels() != 1 || image.depth() != depth)
                throw InputError(what + ": must be a " + depth_name + " single-channel (grey) image");
            return image;
        }

        void requireSameSize(const cv::Mat &probability, const cv::Mat &lethal, const RecordedFields &files)
        {
            if (probability.size() != lethal.size())
                throw InputError("image '" + files.lethal + "' is " + std::to_string(lethal.cols) + " x " +
                                 std::to_string(lethal.rows) + " pixels but '" + files.probability + "' is " +
                                 std::to_string(probability.cols) + " x " + std::to_string(probability.rows));
        }

        std::string pixelName(const std::string &image, Eigen::Index x, Eigen::Index y, Eigen::Index rows)
        {
            return "image '" + image + "': pixel (column " + std::to_string(x) + ", row " +
                   std::to_string(rows - 1 - y) + ") = cell (" + std::to_string(x) + ", " + std::to_string(y) + ")";
        }

        TraversabilityMap decodeLayers(const GridGeometry &geometry, const Uint16Layer &encoded,
                                       const MaskLayer &lethal_pixels, const RecordedFields &files)
        {
            FloatLayer probability = FloatLayer::Zero(geometry.sizeX(), geometry.sizeY());
            MaskLayer observed = MaskLayer::Zero(geometry.sizeX(), geometry.sizeY());
            MaskLayer lethal = MaskLayer::Zero(geometry.sizeX(), geometry.sizeY());
            for (Eigen::Index y = 0; y < encoded.cols(); ++y)
                for (Eigen::Index x = 0; x < encoded.rows(); ++x)
                {
                    const std::uint8_t mark = lethal_pixels(x, y);
                    if (mark != 0 && mark != kLethalValue)
                        throw InputError(pixelName(files.lethal, x, y, encoded.cols()) + " is " + std::to_string(mark) +
                                         ", expected 0 or 255");
                    if (encoded(x, y) == kUnobservedValue)
                    {
                        if (mark != 0)
                            throw InputError(pixelName(files.lethal, x, y, encoded.cols()) +
                                             " is lethal but the cell is unobserved in '" + files.probability + "'");
                        continue;
                    }
                    observed(x, y) = 1;
                    lethal(x, y) = mark != 0 ? 1 : 0;
                    probability(x, y) = static_cast<float>(encoded(x, y) / kProbabilityScale);
                }
            TraversabilityMap map(geometry);
            map.setLayers(std::move(probability), std::move(observed), std::move(lethal));
            return map;
        }

        bool endsWithMapSuffix(const std::string &path)
        {
            if (path.size() < 4)
                return false;
            std::string suffix = path.substr(path.size() - 4);
            std::transform(suffix.begin(), suffix.end(), suffix.begin(),
                           [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
            return suffix == ".map";
        }
    }  // namespace

    void saveRecordedMap(const TraversabilityMap &map, const std::string &yaml_path, const RecordedMapSave &options)
    {
        const std::string stem = detail::withoutExtension(yaml_path);
        const std::string trinary = stem + (options.trinary_png ? ".png" : ".pgm");
        const std::string probability = stem + "_probability.png";
        const std::string lethal = stem + "_lethal.png";
        const MaskLayer lethal_pixels = map.lethalLayer() * kLethalValue;
        const std::string yaml = recordedYamlText(map, trinary, probability, lethal);
        writeFilesAtomically({
            imageFile(trinary, detail::trinaryImage(map)),
            imageFile(probability, detail::imageFromLayer<std::uint16_t>(encodedProbability(map), CV_16UC1)),
            imageFile(lethal, detail::imageFromLayer<std::uint8_t>(lethal_pixels, CV_8UC1)),
            {yaml_path, [&](const std::string &temp) { detail::writeTextFile(temp, yaml_path, yaml); }},
        });
    }

    TraversabilityMap loadRecordedMap(const std::string &yaml_path)
    {
        const MapServerMetadata metadata = loadMapServerYaml(yaml_path);
        const RecordedFields files = readTravBlock(detail::loadYamlFile(yaml_path, "map YAML"), yaml_path);
        const cv::Mat probability =
            readSingleChannel(files.probability, "trav.probability", yaml_path, CV_16U, "16-bit");
        const cv::Mat lethal = readSingleChannel(files.lethal, "trav.lethal", yaml_path, CV_8U, "8-bit");
        requireSameSize(probability, lethal, files);
        const GridGeometry geometry = detail::geometryOf(metadata, probability.cols, probability.rows);
        return decodeLayers(geometry, detail::layerFromImage<std::uint16_t>(probability),
                            detail::layerFromImage<std::uint8_t>(lethal), files);
    }

    bool isRecordedMap(const std::string &yaml_path)
    {
        const YAML::Node document = detail::loadYamlFile(yaml_path, "map YAML");
        return document.IsMap() && document["trav"].IsDefined();
    }

    TraversabilityMap loadMap(const std::string &path)
    {
        if (endsWithMapSuffix(path))
            return loadMovingAiMap(path);
        if (isRecordedMap(path))
            return loadRecordedMap(path);
        return loadMapServerMap(path);
    }
}  // namespace trav::io
