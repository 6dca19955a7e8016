#include "trav/learning/TraversabilityNet.h"

#include "DataParallel.h"
#include "NetworkBlocks.h"

#include "trav/core/Error.h"

#include <ATen/ATen.h>
#include <torch/nn/functional/normalization.h>
#include <torch/nn/functional/upsampling.h>
#include <torch/nn/modules/activation.h>
#include <torch/nn/modules/pooling.h>

#include <algorithm>
#include <string>

namespace trav::learning
{
    namespace
    {
        torch::nn::ReLU relu()
        {
            return torch::nn::ReLU(torch::nn::ReLUOptions().inplace(true));
        }

        std::vector<int> blocksPerStage(Backbone backbone)
        {
            return backbone == Backbone::ResNet34 ? std::vector<int>{3, 4, 6, 3} : std::vector<int>{2, 2, 2, 2};
        }

        at::Tensor resizeTo(const at::Tensor &x, const at::Tensor &like)
        {
            if (x.size(2) == like.size(2) && x.size(3) == like.size(3))
                return x;
            // The public functional API (stable across LibTorch 1.13 and 2.x, unlike the ATen overloads).
            namespace F = torch::nn::functional;
            return F::interpolate(x, F::InterpolateFuncOptions()
                                         .size(std::vector<int64_t>{like.size(2), like.size(3)})
                                         .mode(torch::kBilinear)
                                         .align_corners(false));
        }
    }  // namespace

    // --- ConvBn ---------------------------------------------------------------------------------------------
    ConvBnImpl::ConvBnImpl(int in_channels, int out_channels, int kernel, int stride)
        : stride_(stride), padding_(kernel / 2)
    {
        conv_ = register_module(
            "conv", torch::nn::Conv2d(torch::nn::Conv2dOptions(in_channels, out_channels, kernel)
                                          .stride(stride)
                                          .padding(kernel / 2)
                                          .bias(false)));
        bn_ = register_module("bn", torch::nn::BatchNorm2d(out_channels));
    }

    at::Tensor ConvBnImpl::forward(const at::Tensor &x)
    {
        if (!is_training() && fused_weight_.defined())
            return at::conv2d(x, fused_weight_, fused_bias_, {stride_, stride_}, {padding_, padding_});
        if (is_training() && sync_group_)
            return synchronisedBatchNorm(conv_->forward(x), *bn_, *sync_group_);
        return bn_->forward(conv_->forward(x));
    }

    void ConvBnImpl::synchroniseBatchNorm(std::shared_ptr<TrainingGroup> group)
    {
        sync_group_ = std::move(group);
    }

    void ConvBnImpl::fuse()
    {
        at::NoGradGuard no_grad;
        const double eps = bn_->options.eps();
        const at::Tensor scale = bn_->weight / at::sqrt(bn_->running_var + eps);
        fused_weight_ = (conv_->weight * scale.view({-1, 1, 1, 1})).contiguous();
        fused_bias_ = (bn_->bias - bn_->running_mean * scale).contiguous();
    }

    // --- BasicBlock -----------------------------------------------------------------------------------------
    BasicBlockImpl::BasicBlockImpl(int in_channels, int out_channels, int stride)
    {
        first_ = register_module("first", ConvBn(in_channels, out_channels, 3, stride));
        second_ = register_module("second", ConvBn(out_channels, out_channels, 3, 1));
        if (stride != 1 || in_channels != out_channels)
            shortcut_ = register_module("shortcut", ConvBn(in_channels, out_channels, 1, stride));
    }

    at::Tensor BasicBlockImpl::forward(const at::Tensor &x)
    {
        at::Tensor y = first_->forward(x);
        y.relu_();
        y = second_->forward(y);
        y.add_(shortcut_ ? shortcut_->forward(x) : x);
        return y.relu_();
    }

    // --- ResNetEncoder --------------------------------------------------------------------------------------
    ResNetEncoderImpl::ResNetEncoderImpl(Backbone backbone, int in_channels, int base_width)
    {
        stem_ = register_module("stem", ConvBn(in_channels, base_width, 7, 2));
        channels_ = {in_channels, base_width};
        const std::vector<int> blocks = blocksPerStage(backbone);
        int channels = base_width;
        for (std::size_t s = 0; s < blocks.size(); ++s)
        {
            const int out = base_width << s;
            torch::nn::Sequential stage;
            for (int b = 0; b < blocks[s]; ++b)
            {
                const int stride = (b == 0 && s > 0) ? 2 : 1;
                stage->push_back(BasicBlock(b == 0 ? channels : out, out, stride));
            }
            channels = out;
            stages_.push_back(register_module("layer" + std::to_string(s + 1), stage));
            channels_.push_back(out);
        }
    }

    std::vector<at::Tensor> ResNetEncoderImpl::forward(const at::Tensor &x)
    {
        std::vector<at::Tensor> out = {x};
        at::Tensor y = stem_->forward(x);
        y.relu_();
        out.push_back(y);
        y = at::max_pool2d(y, {3, 3}, {2, 2}, {1, 1});
        for (auto &stage : stages_)
        {
            y = stage->forward(y);
            out.push_back(y);
        }
        return out;
    }

    // --- SkipDecoder ----------------------------------------------------------------------------------------
    SkipDecoderImpl::SkipDecoderImpl(const std::vector<int> &encoder_channels, int base_width)
    {
        // Widths at 1/16, 1/8, 1/4, 1/2, 1/1 (the encoder's mirror; the two finest kept narrow because they
        // dominate the cost at full resolution).
        const int widths[] = {4 * base_width, 2 * base_width, base_width, std::max(4, base_width / 2),
                              std::max(4, base_width / 4)};
        const int levels = static_cast<int>(encoder_channels.size()) - 1;  // skips below the bottom
        int channels = encoder_channels.back();
        stages_.resize(static_cast<std::size_t>(levels));
        for (int level = levels - 1, w = 0; level >= 0; --level, ++w)
        {
            const int width = widths[w];
            torch::nn::Sequential stage;
            stage->push_back(ConvBn(channels + encoder_channels[static_cast<std::size_t>(level)], width, 3, 1));
            stage->push_back(relu());
            if (w < 3)
            {
                stage->push_back(ConvBn(width, width, 3, 1));
                stage->push_back(relu());
            }
            stages_[static_cast<std::size_t>(level)] = register_module("up" + std::to_string(level), stage);
            channels = width;
        }
        out_channels_ = channels;
    }

    at::Tensor SkipDecoderImpl::forward(const std::vector<at::Tensor> &skips)
    {
        at::Tensor y = skips.back();
        for (int level = static_cast<int>(skips.size()) - 2; level >= 0; --level)
        {
            const at::Tensor &skip = skips[static_cast<std::size_t>(level)];
            y = stages_[static_cast<std::size_t>(level)]->forward(at::cat({resizeTo(y, skip), skip}, 1));
        }
        return y;
    }

    // --- TraversabilityNet ----------------------------------------------------------------------------------
    TraversabilityNetImpl::TraversabilityNetImpl(const NetworkConfig &config) : config_(config)
    {
        throwIfInvalid(config, "network config");
        encoder_ = register_module(
            "encoder", std::make_shared<ResNetEncoderImpl>(config.backbone, config.inputChannels(), config.base_width));
        decoder_ = register_module("decoder",
                                   std::make_shared<SkipDecoderImpl>(encoder_->channels(), config.base_width));
        head_ = register_module(
            "head", torch::nn::Conv2d(torch::nn::Conv2dOptions(decoder_->outChannels(), config.feature_dim, 1)));
    }

    at::Tensor TraversabilityNetImpl::forward(const at::Tensor &bev)
    {
        if (bev.dim() != 4 || bev.size(1) != config_.inputChannels())
            throw InputError("TraversabilityNet: input must be [B, " + std::to_string(config_.inputChannels()) +
                             ", H, W] (" + toString(config_.channels) + "), got " + std::to_string(bev.dim()) +
                             " dimensions" + (bev.dim() >= 2 ? " with " + std::to_string(bev.size(1)) + " channels" : ""));
        at::Tensor y = decoder_->forward(encoder_->forward(bev));
        y = head_->forward(y);
        // The features of eq. 5-11 are unit vectors: z / max(||z||, eps) over D.
        return torch::nn::functional::normalize(y, torch::nn::functional::NormalizeFuncOptions().p(2).dim(1).eps(1e-12));
    }

    void TraversabilityNetImpl::fuseBatchNorm()
    {
        for (const auto &module : modules(/*include_self=*/false))
            if (auto conv_bn = std::dynamic_pointer_cast<ConvBnImpl>(module))
                conv_bn->fuse();
    }

    void TraversabilityNetImpl::synchroniseBatchNorm(const std::shared_ptr<TrainingGroup> &group)
    {
        for (const auto &module : modules(/*include_self=*/false))
            if (auto conv_bn = std::dynamic_pointer_cast<ConvBnImpl>(module))
                conv_bn->synchroniseBatchNorm(group);
    }
}  // namespace trav::learning
