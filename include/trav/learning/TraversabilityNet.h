#pragma once
/// \file
/// \brief The traversability feature network f = h o g (method paper, section III-C): a BasicBlock ResNet-18
/// or ResNet-34 encoder g and a symmetric decoder h with skip connections that restores the input's full
/// resolution (any size: each decoder stage is resized to its skip connection, so 300 x 300 works), ending in
/// a 1 x 1 convolution to D channels and an L2 normalisation per pixel.
///
/// Stage sizes for a 300 x 300 BEV: stem 150, layer1 75, layer2 38, layer3 19, layer4 10; the decoder goes
/// back 19 -> 38 -> 75 -> 150 -> 300, concatenating the encoder's features (and, last, the input itself).

#include "trav/learning/NetworkConfig.h"

#include <torch/nn/module.h>
#include <torch/nn/modules/conv.h>
#include <torch/nn/pimpl.h>

#include <memory>

namespace trav::learning
{
    class ResNetEncoderImpl;
    class SkipDecoderImpl;
    class ConvBnImpl;
    class TrainingGroup;

    /// \brief The network. Build it with a NetworkConfig; forward() maps [B, C, H, W] to [B, D, H, W].
    class TraversabilityNetImpl : public torch::nn::Module
    {
    public:
        /// \throws InputError when config.validate() fails.
        explicit TraversabilityNetImpl(const NetworkConfig &config);

        /// \brief BEV batch [B, C, H, W] (float, C = config().inputChannels()) -> per-pixel features
        /// [B, D, H, W], each of unit L2 norm over D. \throws InputError on a wrong rank or channel count.
        at::Tensor forward(const at::Tensor &bev);

        /// \brief Folds every batch normalisation into its convolution (for inference, in eval mode; call
        /// it after moving the module to its device, and again after changing the weights). Training mode
        /// ignores the folded weights.
        void fuseBatchNorm();

        /// \brief In training mode, every batch normalisation takes its statistics over the global batch of
        /// `group`'s ranks (a collective in forward and backward: all ranks run the same steps); null: over
        /// this process's batch (the default).
        void synchroniseBatchNorm(const std::shared_ptr<TrainingGroup> &group);

        const NetworkConfig &config() const
        {
            return config_;
        }

    private:
        NetworkConfig config_;
        std::shared_ptr<ResNetEncoderImpl> encoder_;
        std::shared_ptr<SkipDecoderImpl> decoder_;
        torch::nn::Conv2d head_{nullptr};  ///< the 1 x 1 convolution to D channels
    };
    TORCH_MODULE(TraversabilityNet);
}  // namespace trav::learning
