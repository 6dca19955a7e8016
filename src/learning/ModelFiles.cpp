#include "trav/learning/ModelFiles.h"

#include "trav/learning/DeviceSelection.h"
#include "trav/learning/TraversabilityModel.h"

#include "AtomicWrite.h"
#include "FileHash.h"
#include "ModelFileParts.h"

#include "trav/core/Error.h"

#include <ATen/ATen.h>
#include <c10/core/InferenceMode.h>
#include <torch/cuda.h>
#include <torch/serialize/input-archive.h>
#include <torch/serialize/output-archive.h>
#include <torch/version.h>
#include <yaml-cpp/yaml.h>

#include <filesystem>
#include <sstream>

namespace trav::learning
{
    namespace fs = std::filesystem;

    namespace
    {
        std::string sizesText(const at::Tensor &t)
        {
            std::ostringstream text;
            text << t.sizes();
            return text.str();
        }
    }  // namespace

    c10::Device selectDevice(const std::string &name, const std::string &what)
    {
        if (name == "cpu")
            return c10::Device(c10::kCPU);
        if (name.rfind("cuda", 0) != 0)
            throw InputError(what + ": unknown device '" + name + "' (choices: cpu, cuda, cuda:N)");
        c10::Device device(c10::kCPU);
        try
        {
            device = c10::Device(name);
        }
        catch (const c10::Error &)
        {
            throw InputError(what + ": malformed device '" + name + "' (choices: cpu, cuda, cuda:N)");
        }
        if (!torch::cuda::is_available())
            throw InputError(what + ": '" + name + "' asked for, but this LibTorch (" + TORCH_VERSION +
                             ") sees no CUDA device");
        if (device.has_index() && device.index() >= static_cast<int>(torch::cuda::device_count()))
            throw InputError(what + ": '" + name + "': only " + std::to_string(torch::cuda::device_count()) +
                             " CUDA device(s)");
        return device;
    }

    namespace
    {
        void writeWeightsFile(torch::nn::Module &module, const std::string &weights)
    {
        torch::serialize::OutputArchive archive;
        at::NoGradGuard no_grad;
        for (const auto &p : module.named_parameters())
            archive.write(p.key(), p.value().detach().to(at::kCPU));
        for (const auto &b : module.named_buffers())
            archive.write(b.key(), b.value().detach().to(at::kCPU), /*is_buffer=*/true);
        writeTextAtomically(weights, serialisedBytes([&](std::ostream &out) { archive.save_to(out); }));
    }

    void checkWeightsFile(const std::string &weights, unsigned long long bytes, const std::string &fnv1a64)
    {
        if (!fs::is_regular_file(weights))
            throw InputError(weights + ": missing");
        if (fs::file_size(weights) != bytes)
            throw InputError(weights + ": truncated or corrupted (" + std::to_string(fs::file_size(weights)) +
                             " bytes, the model file says " + std::to_string(bytes) + ")");
        if (fnv1a64File(weights) != fnv1a64)
            throw InputError(weights + ": corrupted (its hash differs from the model file's)");
    }

    void readWeightsFile(torch::nn::Module &module, const std::string &weights)
    {
        torch::serialize::InputArchive archive;
        try
        {
            archive.load_from(weights, c10::Device(c10::kCPU));
        }
        catch (const c10::Error &e)
        {
            throw InputError(weights + ": unreadable (" + e.what_without_backtrace() + ")");
        }
        at::NoGradGuard no_grad;
        const auto copyInto = [&](const std::string &name, at::Tensor &target, bool is_buffer) {
            at::Tensor stored;
            bool found = false;
            try
            {
                found = archive.try_read(name, stored, is_buffer);
            }
            catch (const c10::Error &e)
            {
                throw InputError(weights + ": unreadable tensor '" + name + "' (" + e.what_without_backtrace() + ")");
            }
            if (!found)
                throw InputError(weights + ": has no tensor '" + name + "' (weights of another network than the model file's)");
            if (!stored.sizes().equals(target.sizes()))
                throw InputError(weights + ": tensor '" + name + "' is " + sizesText(stored) +
                                 ", the network of the model file needs " + sizesText(target));
            target.copy_(stored);
        };
        for (auto &p : module.named_parameters())
            copyInto(p.key(), p.value(), false);
        for (auto &b : module.named_buffers())
            copyInto(b.key(), b.value(), true);
    }

    }  // namespace

    void writeModelFolder(torch::nn::Module &module, const std::string &dir, const char *format, const std::string &comment,
                          const NetworkConfig &c, const std::function<void(YAML::Emitter &)> &extra)
    {
        std::error_code error;
        fs::create_directories(dir, error);
        if (error)
            throw InputError(dir + ": cannot create the model folder (" + error.message() + ")");
        const std::string weights = (fs::path(dir) / kModelWeightsFile).string();
        writeWeightsFile(module, weights);
        YAML::Emitter yaml;
        yaml.SetDoublePrecision(15);  // 0.2 stays 0.2 and reads back to the same double
        yaml.SetFloatPrecision(9);
        yaml << YAML::Comment(comment + "; weights in " + std::string(kModelWeightsFile));
        yaml << YAML::BeginMap;
        yaml << YAML::Key << "format" << YAML::Value << format;
        yaml << YAML::Key << "backbone" << YAML::Value << toString(c.backbone);
        yaml << YAML::Key << "input_channels" << YAML::Value << toString(c.channels);
        yaml << YAML::Key << "channel_names" << YAML::Value << YAML::Flow << channelNames(c.channels);
        yaml << YAML::Key << "feature_dim" << YAML::Value << c.feature_dim;
        yaml << YAML::Key << "base_width" << YAML::Value << c.base_width;
        yaml << YAML::Key << "bev_rows" << YAML::Value << c.bev_rows;
        yaml << YAML::Key << "bev_cols" << YAML::Value << c.bev_cols;
        yaml << YAML::Key << "resolution" << YAML::Value << c.resolution;
        if (extra)
            extra(yaml);
        yaml << YAML::Key << "weights" << YAML::Value << kModelWeightsFile;
        yaml << YAML::Key << "weights_bytes" << YAML::Value << static_cast<unsigned long long>(fs::file_size(weights));
        yaml << YAML::Key << "weights_fnv1a64" << YAML::Value << fnv1a64File(weights);
        yaml << YAML::Key << "torch_version" << YAML::Value << TORCH_VERSION;
        yaml << YAML::EndMap;
        writeTextAtomically((fs::path(dir) / kModelConfigFile).string(), std::string(yaml.c_str()) + "\n");
    }

    void loadWeights(torch::nn::Module &module, const std::string &dir, const YAML::Node &root, const std::string &file)
    {
        const std::string weights = (fs::path(dir) / kModelWeightsFile).string();
        checkWeightsFile(weights, modelField<unsigned long long>(root, "weights_bytes", file),
                         modelField<std::string>(root, "weights_fnv1a64", file));
        readWeightsFile(module, weights);
    }

    void saveModel(TraversabilityNet &net, const std::string &dir)
    {
        writeModelFolder(*net, dir, kModelFormat, "trav traversability model (trav::learning)", net->config());
    }

    TraversabilityNet loadNetwork(const std::string &dir, const c10::Device &device)
    {
        std::string file;
        const YAML::Node root = readModelFile(dir, kModelFormat, file);
        TraversabilityNet net(readNetworkFields(root, file));
        loadWeights(*net, dir, root, file);
        net->to(device);
        net->eval();
        return net;
    }

    // --- TraversabilityModel --------------------------------------------------------------------------------
    std::string InferenceOptions::validate() const
    {
        if (device != "cpu" && device.rfind("cuda", 0) != 0)
            return "device: must be cpu, cuda or cuda:N, got " + device;
        return "";
    }

    TraversabilityModel::TraversabilityModel(TraversabilityNet net, const InferenceOptions &options,
                                             const c10::Device &device)
        : net_(std::move(net)), config_(net_->config()), options_(options), device_(device)
    {
    }

    TraversabilityModel TraversabilityModel::load(const std::string &dir, const InferenceOptions &options)
    {
        throwIfInvalid(options, "inference options");
        const c10::Device device = selectDevice(options.device, "inference options: device");
        TraversabilityNet net = loadNetwork(dir, device);
        if (options.fuse_batch_norm)
            net->fuseBatchNorm();
        return TraversabilityModel(std::move(net), options, device);
    }

    at::Tensor TraversabilityModel::features(const at::Tensor &bev) const
    {
        const bool single = bev.dim() == 3;
        if (!single && bev.dim() != 4)
            throw InputError("TraversabilityModel: BEV must be [C, H, W] or [B, C, H, W], got " +
                             std::to_string(bev.dim()) + " dimensions");
        const int64_t c = bev.size(single ? 0 : 1), h = bev.size(single ? 1 : 2), w = bev.size(single ? 2 : 3);
        if (c != config_.inputChannels() || h != config_.bev_rows || w != config_.bev_cols)
            throw InputError("TraversabilityModel: BEV is " + std::to_string(c) + " x " + std::to_string(h) + " x " +
                             std::to_string(w) + ", the model takes " + std::to_string(config_.inputChannels()) +
                             " (" + toString(config_.channels) + ") x " + std::to_string(config_.bev_rows) + " x " +
                             std::to_string(config_.bev_cols));
        c10::InferenceMode guard;
        at::Tensor x = bev.to(device_, at::kFloat);
        if (single)
            x = x.unsqueeze(0);
        if (options_.channels_last)
            x = x.contiguous(at::MemoryFormat::ChannelsLast);
        at::Tensor y = net_->forward(x);
        y = y.contiguous();
        return single ? y.squeeze(0) : y;
    }

    void TraversabilityModel::requireBev(int rows, int cols, double resolution, InputChannels channels) const
    {
        if (rows != config_.bev_rows || cols != config_.bev_cols || std::abs(resolution - config_.resolution) > 1e-9 ||
            channels != config_.channels)
        {
            std::ostringstream text;
            text << "model trained on BEVs of " << config_.bev_rows << " x " << config_.bev_cols << " cells of "
                 << config_.resolution << " m with " << toString(config_.channels) << " channels, given " << rows
                 << " x " << cols << " cells of " << resolution << " m with " << toString(channels);
            throw InputError(text.str());
        }
    }
}  // namespace trav::learning
