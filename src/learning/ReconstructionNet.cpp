#include "trav/learning/ReconstructionNet.h"

#include "trav/learning/DeviceSelection.h"
#include "trav/learning/ModelFiles.h"

#include "NetworkBlocks.h"
#include "ModelFileParts.h"

#include "trav/core/Error.h"

#include <ATen/ATen.h>
#include <c10/core/InferenceMode.h>
#include <torch/nn/functional/upsampling.h>
#include <torch/nn/modules/activation.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <filesystem>

namespace trav::learning
{
    namespace fs = std::filesystem;

    namespace
    {
        constexpr std::size_t kBottleneckLevel = 4;  ///< encoder output 4 = layer3, 1/16 of the input

        at::Tensor resizeTo(const at::Tensor &x, int64_t rows, int64_t cols)
        {
            if (x.size(2) == rows && x.size(3) == cols)
                return x;
            namespace F = torch::nn::functional;
            return F::interpolate(x, F::InterpolateFuncOptions()
                                         .size(std::vector<int64_t>{rows, cols})
                                         .mode(torch::kBilinear)
                                         .align_corners(false));
        }

    }  // namespace

    ReconstructionNetImpl::ReconstructionNetImpl(const NetworkConfig &config) : config_(config)
    {
        throwIfInvalid(config, "network config");
        encoder_ = register_module(
            "encoder", std::make_shared<ResNetEncoderImpl>(config.backbone, config.inputChannels(), config.base_width));
        const int b = config.base_width;
        int channels = encoder_->channels()[kBottleneckLevel];
        for (int width : {2 * b, b, b, std::max(4, b / 2)})
        {
            torch::nn::Sequential stage;
            stage->push_back(ConvBn(channels, width, 3, 1));
            stage->push_back(torch::nn::ReLU(torch::nn::ReLUOptions().inplace(true)));
            decoder_.push_back(register_module("up" + std::to_string(decoder_.size()), stage));
            channels = width;
        }
        head_ = register_module("head", torch::nn::Conv2d(torch::nn::Conv2dOptions(channels, config.inputChannels(), 1)));
    }

    at::Tensor ReconstructionNetImpl::forward(const at::Tensor &bev)
    {
        if (bev.dim() != 4 || bev.size(1) != config_.inputChannels())
            throw InputError("ReconstructionNet: input must be [B, " + std::to_string(config_.inputChannels()) +
                             ", H, W] (" + toString(config_.channels) + ")");
        const std::vector<at::Tensor> levels = encoder_->forward(bev);
        at::Tensor y = levels[kBottleneckLevel];
        // Back up through the sizes of layer2, layer1, the stem and the input: no skip is concatenated.
        for (std::size_t stage = 0; stage < decoder_.size(); ++stage)
        {
            const at::Tensor &like = levels[kBottleneckLevel - 1 - stage];
            y = decoder_[stage]->forward(resizeTo(y, like.size(2), like.size(3)));
        }
        return head_->forward(y);
    }

    at::Tensor reconstructionError(const at::Tensor &reconstruction, const at::Tensor &input)
    {
        if (!reconstruction.sizes().equals(input.sizes()) || (input.dim() != 3 && input.dim() != 4))
            throw InputError("reconstructionError: reconstruction and input must both be [C, H, W] or [B, C, H, W]");
        return (reconstruction - input).square().mean(input.dim() == 4 ? 1 : 0);
    }

    // --- ErrorSurvival ----------------------------------------------------------------------------------------
    ErrorSurvival ErrorSurvival::fromSamples(std::vector<float> errors)
    {
        if (errors.empty())
            throw InputError("error mapping: no traversed cell to learn the reconstruction errors from");
        for (float e : errors)
            if (!std::isfinite(e))
                throw InputError("error mapping: a reconstruction error is not finite");
        std::sort(errors.begin(), errors.end());
        std::vector<float> quantiles(kQuantiles);
        const double last = static_cast<double>(errors.size() - 1);
        for (int i = 0; i < kQuantiles; ++i)
        {
            const double position = last * i / (kQuantiles - 1);
            const auto below = static_cast<std::size_t>(std::floor(position));
            const std::size_t above = std::min(errors.size() - 1, below + 1);
            const double t = position - static_cast<double>(below);
            quantiles[static_cast<std::size_t>(i)] = static_cast<float>((1.0 - t) * errors[below] + t * errors[above]);
        }
        return fromQuantiles(std::move(quantiles), "error mapping");
    }

    ErrorSurvival ErrorSurvival::fromQuantiles(std::vector<float> quantiles, const std::string &what)
    {
        if (quantiles.size() != static_cast<std::size_t>(kQuantiles))
            throw InputError(what + ": needs " + std::to_string(kQuantiles) + " error quantiles, got " +
                             std::to_string(quantiles.size()));
        for (std::size_t i = 0; i < quantiles.size(); ++i)
            if (!std::isfinite(quantiles[i]) || (i > 0 && quantiles[i] < quantiles[i - 1]))
                throw InputError(what + ": error quantile " + std::to_string(i) + " is not finite or decreases");
        ErrorSurvival mapping;
        mapping.quantiles_ = std::move(quantiles);
        return mapping;
    }

    float ErrorSurvival::operator()(float error) const
    {
        const std::vector<float> &q = quantiles_;
        if (!(error >= q.front()))
            return std::isnan(error) ? 0.0f : 1.0f;
        if (error >= q.back())
            return 0.0f;
        // The last quantile <= error: F(e) = (i + fraction) / 100.
        const auto upper = std::upper_bound(q.begin(), q.end(), error);
        const auto i = static_cast<std::size_t>(upper - q.begin()) - 1;
        const float span = q[i + 1] - q[i];
        const float fraction = span > 0.0f ? (error - q[i]) / span : 1.0f;
        const float cdf = (static_cast<float>(i) + fraction) / static_cast<float>(kQuantiles - 1);
        return std::clamp(1.0f - cdf, 0.0f, 1.0f);
    }

    at::Tensor ErrorSurvival::operator()(const at::Tensor &errors) const
    {
        at::Tensor flat = errors.detach().to(at::kCPU).to(at::kFloat).contiguous();
        at::Tensor out = at::empty_like(flat);
        const float *in = flat.data_ptr<float>();
        float *dst = out.data_ptr<float>();
        for (int64_t i = 0; i < flat.numel(); ++i)
            dst[i] = (*this)(in[i]);
        return out;
    }

    // --- files ------------------------------------------------------------------------------------------------
    void saveReconstructionModel(ReconstructionNet &net, const ErrorSurvival &mapping, const std::string &dir)
    {
        writeModelFolder(*net, dir, kAutoencoderFormat, "trav autoencoder baseline (Schmid et al. 2022, trav::learning)",
                         net->config(), [&](YAML::Emitter &yaml) {
                             yaml << YAML::Key << "method" << YAML::Value << "schmid-autoencoder";
                             yaml << YAML::Key << "error_quantiles" << YAML::Value << YAML::Flow << mapping.quantiles();
                         });
    }

    bool isReconstructionModel(const std::string &dir)
    {
        const std::string file = (fs::path(dir) / kModelConfigFile).string();
        if (!fs::is_regular_file(file))
            return false;
        try
        {
            const YAML::Node root = YAML::LoadFile(file);
            return root.IsMap() && root["format"] && root["format"].as<std::string>() == kAutoencoderFormat;
        }
        catch (const YAML::Exception &)
        {
            return false;
        }
    }

    ReconstructionModel::ReconstructionModel(ReconstructionNet net, NetworkConfig config, ErrorSurvival mapping,
                                             c10::Device device)
        : net_(std::move(net)), config_(std::move(config)), mapping_(std::move(mapping)), device_(device)
    {
    }

    ReconstructionModel ReconstructionModel::load(const std::string &dir, const InferenceOptions &options)
    {
        throwIfInvalid(options, "inference options");
        const c10::Device device = selectDevice(options.device, "inference device");
        std::string file;
        const YAML::Node root = readModelFile(dir, kAutoencoderFormat, file);
        const NetworkConfig config = readNetworkFields(root, file);
        ErrorSurvival mapping = ErrorSurvival::fromQuantiles(modelField<std::vector<float>>(root, "error_quantiles", file),
                                                             file + ": error_quantiles");
        ReconstructionNet net(config);
        loadWeights(*net, dir, root, file);
        net->to(device);
        net->eval();
        return ReconstructionModel(std::move(net), config, std::move(mapping), device);
    }

    at::Tensor ReconstructionModel::errors(const at::Tensor &bev) const
    {
        const bool single = bev.dim() == 3;
        if ((!single && bev.dim() != 4) || bev.size(single ? 0 : 1) != config_.inputChannels() ||
            bev.size(single ? 1 : 2) != config_.bev_rows || bev.size(single ? 2 : 3) != config_.bev_cols)
            throw InputError("autoencoder model: BEV must be [" + std::to_string(config_.inputChannels()) + ", " +
                             std::to_string(config_.bev_rows) + ", " + std::to_string(config_.bev_cols) + "] (" +
                             toString(config_.channels) + "), optionally batched");
        c10::InferenceMode guard;
        at::Tensor x = bev.to(device_, at::kFloat);
        if (single)
            x = x.unsqueeze(0);
        at::Tensor e = reconstructionError(net_->forward(x), x).to(at::kCPU);
        return single ? e.squeeze(0) : e;
    }

    at::Tensor ReconstructionModel::traversability(const at::Tensor &bev) const
    {
        return mapping_(errors(bev));
    }
}  // namespace trav::learning
