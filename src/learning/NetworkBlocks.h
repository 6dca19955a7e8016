#pragma once
/// \file
/// \brief Private building blocks of TraversabilityNet: a convolution with batch normalisation that can be
/// folded for inference, the ResNet BasicBlock, the encoder and the decoder.

#include "trav/learning/DistributedTraining.h"
#include "trav/learning/NetworkConfig.h"

#include <torch/nn/module.h>
#include <torch/nn/modules/batchnorm.h>
#include <torch/nn/modules/container/sequential.h>
#include <torch/nn/modules/conv.h>
#include <torch/nn/pimpl.h>

#include <memory>
#include <vector>

namespace trav::learning
{
    /// \brief conv (no bias) + batch norm; after fuse(), in eval mode, one convolution with folded weights.
    class ConvBnImpl : public torch::nn::Module
    {
    public:
        ConvBnImpl(int in_channels, int out_channels, int kernel, int stride);
        at::Tensor forward(const at::Tensor &x);
        /// \brief w' = w gamma / sqrt(var + eps), b' = beta - mean gamma / sqrt(var + eps).
        void fuse();
        /// \brief In training mode, batch statistics over every rank of `group` (null: this process's batch).
        void synchroniseBatchNorm(std::shared_ptr<TrainingGroup> group);

    private:
        std::shared_ptr<TrainingGroup> sync_group_;
        torch::nn::Conv2d conv_{nullptr};
        torch::nn::BatchNorm2d bn_{nullptr};
        at::Tensor fused_weight_;
        at::Tensor fused_bias_;
        int stride_;
        int padding_;
    };
    TORCH_MODULE(ConvBn);

    /// \brief ResNet's BasicBlock: two 3 x 3 conv-bn, the identity (or a 1 x 1 conv-bn when the shape
    /// changes) added, ReLU.
    class BasicBlockImpl : public torch::nn::Module
    {
    public:
        BasicBlockImpl(int in_channels, int out_channels, int stride);
        at::Tensor forward(const at::Tensor &x);

    private:
        ConvBn first_{nullptr};
        ConvBn second_{nullptr};
        ConvBn shortcut_{nullptr};  ///< null when the identity fits
    };
    TORCH_MODULE(BasicBlock);

    /// \brief The ResNet encoder g: stem (7 x 7 / 2, max pool / 2) and four stages of BasicBlocks.
    class ResNetEncoderImpl : public torch::nn::Module
    {
    public:
        ResNetEncoderImpl(Backbone backbone, int in_channels, int base_width);
        /// \brief {input, stem (1/2), layer1 (1/4), layer2 (1/8), layer3 (1/16), layer4 (1/32)}.
        std::vector<at::Tensor> forward(const at::Tensor &x);
        /// \brief Channels of forward()'s outputs, in its order.
        const std::vector<int> &channels() const
        {
            return channels_;
        }

    private:
        ConvBn stem_{nullptr};
        std::vector<torch::nn::Sequential> stages_;
        std::vector<int> channels_;
    };

    /// \brief The symmetric decoder h: for each encoder level from 1/16 up to the input, upsample
    /// (bilinear) to the skip connection's size, concatenate it, conv-bn-ReLU (twice on the three coarse
    /// levels).
    class SkipDecoderImpl : public torch::nn::Module
    {
    public:
        /// \param encoder_channels ResNetEncoderImpl::channels(). \param base_width the encoder's.
        SkipDecoderImpl(const std::vector<int> &encoder_channels, int base_width);
        /// \brief The encoder's outputs -> features at the input's resolution, outChannels() channels.
        at::Tensor forward(const std::vector<at::Tensor> &skips);
        int outChannels() const
        {
            return out_channels_;
        }

    private:
        std::vector<torch::nn::Sequential> stages_;  ///< stages_[i] ends at the resolution of skips[i]
        int out_channels_ = 0;
    };
}  // namespace trav::learning
