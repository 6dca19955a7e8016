#include "trav/learning/NetworkConfig.h"

#include "trav/core/Error.h"

#include <cmath>
#include <sstream>

namespace trav::learning
{
    namespace
    {
        constexpr int kMaxCellsPerSide = 20000;
        constexpr int kMaxBaseWidth = 512;

        template <typename T>
        std::string problem(const char *field, const char *requirement, T value)
        {
            std::ostringstream text;
            text << field << ": must be " << requirement << ", got " << value;
            return text.str();
        }
    }  // namespace

    std::string toString(Backbone backbone)
    {
        return backbone == Backbone::ResNet34 ? "resnet34" : "resnet18";
    }

    std::string toString(InputChannels channels)
    {
        return channels == InputChannels::RgbAndGeometry ? "rgb+geometry" : "rgb";
    }

    Backbone parseBackbone(const std::string &text, const std::string &what)
    {
        if (text == "resnet18")
            return Backbone::ResNet18;
        if (text == "resnet34")
            return Backbone::ResNet34;
        throw InputError(what + ": unknown backbone '" + text + "' (choices: resnet18, resnet34)");
    }

    InputChannels parseInputChannels(const std::string &text, const std::string &what)
    {
        if (text == "rgb")
            return InputChannels::Rgb;
        if (text == "rgb+geometry")
            return InputChannels::RgbAndGeometry;
        throw InputError(what + ": unknown input channels '" + text + "' (choices: rgb, rgb+geometry)");
    }

    int channelCount(InputChannels channels)
    {
        return channels == InputChannels::RgbAndGeometry ? 9 : 3;
    }

    std::vector<std::string> channelNames(InputChannels channels)
    {
        std::vector<std::string> names = {"r", "g", "b"};
        if (channels == InputChannels::RgbAndGeometry)
            names.insert(names.end(),
                         {"height_max", "height_min", "height_mean", "log_density", "observed", "coloured"});
        return names;
    }

    int NetworkConfig::inputChannels() const
    {
        return channelCount(channels);
    }

    std::string NetworkConfig::validate() const
    {
        if (feature_dim < 2 || feature_dim > kMaxFeatureDim)
            return problem("feature_dim", "in [2, 4096]", feature_dim);
        if (base_width < 4 || base_width > kMaxBaseWidth)
            return problem("base_width", "in [4, 512]", base_width);
        if (bev_rows <= 0 || bev_rows > kMaxCellsPerSide)
            return problem("bev_rows", "in [1, 20000]", bev_rows);
        if (bev_cols <= 0 || bev_cols > kMaxCellsPerSide)
            return problem("bev_cols", "in [1, 20000]", bev_cols);
        if (!std::isfinite(resolution) || resolution <= 0.0)
            return problem("resolution", "finite and > 0", resolution);
        return "";
    }
}  // namespace trav::learning
