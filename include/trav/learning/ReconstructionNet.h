#pragma once
/// \file
/// \brief The autoencoder baseline (Schmid et al. 2022, "Self-supervised traversability prediction by learning to
/// reconstruct safe terrain"; the method paper's Table I), re-implemented on the BEV as the paper did: an
/// encoder-decoder WITHOUT skip connections (an identity shortcut would reconstruct anything) trained to
/// reconstruct only the traversed (wheel-labelled) cells, so terrain unlike what was driven on reconstructs
/// badly.
///
/// Network: the ResNet encoder of TraversabilityNet (NetworkConfig's backbone, channels, base width) down to
/// layer3 (1/16: 19 x 19 for a 300 x 300 BEV), then four stages of bilinear upsampling + 3 x 3 conv-bn-ReLU
/// back to the input's size and a 1 x 1 convolution to the input channels.
///
/// Reconstruction error of a cell: e = mean over the input channels of (reconstruction - input)^2 [channel
/// units^2]. Traversability (the documented mapping): T(e) = the fraction of the training set's traversed
/// cells whose error is >= e (the survival function of those errors, kept as 101 quantiles and interpolated
/// linearly): T = 1 for errors below every training error, 0 above all of them, monotone non-increasing.
///
/// Saved model: a folder with `weights.pt` and `model.yaml` (written last): `format: trav-autoencoder/1`, the
/// network fields of trav-model/1 (feature_dim unused), `error_quantiles` (101 values), weights size and hash.

#include "trav/learning/NetworkConfig.h"
#include "trav/learning/TraversabilityModel.h"

#include <ATen/core/Tensor.h>
#include <torch/nn/module.h>
#include <torch/nn/modules/container/sequential.h>
#include <torch/nn/modules/conv.h>
#include <torch/nn/pimpl.h>

#include <memory>
#include <string>
#include <vector>

namespace trav::learning
{
    class ResNetEncoderImpl;

    constexpr const char *kAutoencoderFormat = "trav-autoencoder/1";  ///< its model.yaml's `format`

    /// \brief The autoencoder: [B, C, H, W] -> its reconstruction [B, C, H, W].
    class ReconstructionNetImpl : public torch::nn::Module
    {
    public:
        /// \throws InputError when config.validate() fails.
        explicit ReconstructionNetImpl(const NetworkConfig &config);
        at::Tensor forward(const at::Tensor &bev);
        const NetworkConfig &config() const
        {
            return config_;
        }

    private:
        NetworkConfig config_;
        std::shared_ptr<ResNetEncoderImpl> encoder_;
        std::vector<torch::nn::Sequential> decoder_;
        torch::nn::Conv2d head_{nullptr};
    };
    TORCH_MODULE(ReconstructionNet);

    /// \brief Per-cell reconstruction error: mean over channels of the squared difference. [B, C, H, W] (or
    /// [C, H, W]) twice -> [B, H, W] (or [H, W]).
    at::Tensor reconstructionError(const at::Tensor &reconstruction, const at::Tensor &input);

    /// \brief The documented error -> traversability mapping (the file comment): the survival function of the
    /// training set's traversed-cell errors.
    class ErrorSurvival
    {
    public:
        static constexpr int kQuantiles = 101;
        /// \brief From sample errors (any number >= 1, finite). \throws InputError otherwise.
        static ErrorSurvival fromSamples(std::vector<float> errors);
        /// \brief From kQuantiles non-decreasing finite quantiles. \throws InputError otherwise (naming `what`).
        static ErrorSurvival fromQuantiles(std::vector<float> quantiles, const std::string &what);
        /// \brief T(e) in [0, 1], elementwise on a float tensor of errors.
        at::Tensor operator()(const at::Tensor &errors) const;
        /// \brief T(e) of one error.
        float operator()(float error) const;
        const std::vector<float> &quantiles() const
        {
            return quantiles_;
        }

    private:
        std::vector<float> quantiles_;  ///< q_i = the (i / 100)-quantile, i = 0..100
    };

    /// \brief Writes `net` and `mapping` into `dir` (created): weights.pt, then model.yaml, each atomically.
    /// \throws InputError naming the file when it cannot be written.
    void saveReconstructionModel(ReconstructionNet &net, const ErrorSurvival &mapping, const std::string &dir);

    /// \brief Whether `dir`/model.yaml is an autoencoder model (format trav-autoencoder/1); false when it is
    /// missing or of another format.
    bool isReconstructionModel(const std::string &dir);

    /// \brief A loaded autoencoder baseline, for inference (c10::InferenceMode).
    class ReconstructionModel
    {
    public:
        /// \throws InputError naming the file: missing / malformed model.yaml, another format, a weights file
        /// that is missing, corrupted or of another network; bad options.
        static ReconstructionModel load(const std::string &dir, const InferenceOptions &options = {});
        /// \brief BEV [C, H, W] or [B, C, H, W] -> per-cell error [H, W] / [B, H, W] (float, CPU).
        /// \throws InputError when C, H or W differ from the model's.
        at::Tensor errors(const at::Tensor &bev) const;
        /// \brief ErrorSurvival of errors(bev): T in [0, 1].
        at::Tensor traversability(const at::Tensor &bev) const;
        const NetworkConfig &config() const
        {
            return config_;
        }
        const ErrorSurvival &mapping() const
        {
            return mapping_;
        }

    private:
        ReconstructionModel(ReconstructionNet net, NetworkConfig config, ErrorSurvival mapping, c10::Device device);
        mutable ReconstructionNet net_;
        NetworkConfig config_;
        ErrorSurvival mapping_;
        c10::Device device_;
    };
}  // namespace trav::learning
