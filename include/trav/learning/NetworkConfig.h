#pragma once
/// \file
/// \brief The configuration of the traversability network (method paper, section III-C and Implementation
/// Details): encoder, input channels, feature dimension D and the BEV geometry it was made for. A saved model
/// carries it (ModelFiles.h), so that a model is rebuilt from its folder alone.

#include <string>
#include <vector>

namespace trav::learning
{
    /// \brief The ResNet encoder g(.) (BasicBlock ResNets, written here; no torchvision, no pretrained
    /// weights: the network is trained from scratch).
    enum class Backbone
    {
        ResNet18,  ///< blocks 2-2-2-2: the fast variant (CPU default)
        ResNet34   ///< blocks 3-4-6-3: the paper's encoder
    };

    /// \brief Which BEV layers the network reads. The layouts and their order are those of
    /// trav::bev::toNetworkInput (include/trav/bev/BevImage.h), re-implemented by BevDataset.
    enum class InputChannels
    {
        Rgb,            ///< 3: R, G, B in [0, 1] (uncoloured cells 0)
        RgbAndGeometry  ///< 9: R, G, B, height_max, height_min, height_mean [m], log(1 + density), observed, coloured
    };

    /// \brief "resnet18" / "resnet34".
    std::string toString(Backbone backbone);
    /// \brief "rgb" / "rgb+geometry".
    std::string toString(InputChannels channels);
    /// \brief Parses toString(Backbone). \throws InputError naming `what` and listing the choices.
    Backbone parseBackbone(const std::string &text, const std::string &what);
    /// \brief Parses toString(InputChannels). \throws InputError naming `what` and listing the choices.
    InputChannels parseInputChannels(const std::string &text, const std::string &what);
    /// \brief 3 or 9.
    int channelCount(InputChannels channels);
    /// \brief The channel names of a layout, in order ("r", "g", "b", "height_max", ...).
    std::vector<std::string> channelNames(InputChannels channels);
    /// \brief RgbAndGeometry's "coloured" channel (1 where a camera coloured the cell).
    inline constexpr int kColouredChannel = 8;

    /// \brief The largest feature dimension D a network (and a prototype bank read from a file) may have.
    inline constexpr int kMaxFeatureDim = 4096;

    /// \brief Everything that defines the network's shape and what it was trained on.
    struct NetworkConfig
    {
        Backbone backbone = Backbone::ResNet18;       ///< the encoder (paper: ResNet34)
        InputChannels channels = InputChannels::Rgb;  ///< the BEV layers read (paper: RGB)
        /// \brief D, the feature dimension (>= 2; not given in the paper). 16 by measurement: in the training
        /// test's setup the held-out AUROC was 0.98-1.00 for every D in 4..64 after 45 steps and >= 0.999
        /// after 120, and D's inference cost (the last 1 x 1 convolution) was below the noise; 16 keeps room
        /// for the several surface types of real drives. Re-measure on real data.
        int feature_dim = 16;
        /// \brief Channels of the encoder's first stage (>= 4); the stages have 1, 2, 4, 8 times this. 32 by
        /// measurement: the live loop then runs at >= 10 Hz at p95 on a 2-core CPU (docs/BENCHMARKS.md, "The
        /// live loop"); 64 is a standard ResNet, the paper's (configs/paper.yaml). Small values make the tiny
        /// networks of the tests.
        int base_width = 32;
        int bev_rows = 300;        ///< BEV rows the model was trained on (image up = vehicle forward), > 0
        int bev_cols = 300;        ///< BEV columns, > 0
        double resolution = 0.2;   ///< BEV cell edge [m], > 0

        /// \brief channelCount(channels).
        int inputChannels() const;
        /// \brief Empty when valid, else what is wrong, naming the field.
        std::string validate() const;
    };
}  // namespace trav::learning
