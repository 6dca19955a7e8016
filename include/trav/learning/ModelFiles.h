#pragma once
/// \file
/// \brief The saved model: a folder with
/// - `weights.pt`: the network's parameters and buffers (torch::serialize::OutputArchive, LibTorch's zip
///   format; readable by any LibTorch >= 1.13);
/// - `model.yaml` (written last): `format: trav-model/1`, the NetworkConfig (backbone, input channels and
///   their names, feature_dim, base_width, bev rows / cols / resolution [m]), the weights file's size
///   [bytes] and FNV-1a 64 hash, the LibTorch version that wrote it.
///
/// loadNetwork() rebuilds the network from model.yaml alone and loads the weights: no training code is
/// needed (TraversabilityModel.h wraps it for inference).

#include "trav/learning/NetworkConfig.h"
#include "trav/learning/TraversabilityNet.h"

#include <c10/core/Device.h>

#include <string>

namespace trav::learning
{
    constexpr const char *kModelFormat = "trav-model/1";  ///< model.yaml's `format`
    constexpr const char *kModelConfigFile = "model.yaml";
    constexpr const char *kModelWeightsFile = "weights.pt";

    /// \brief Writes `net` into `dir` (created with its parents): weights.pt, then model.yaml, each
    /// atomically (temporary file + rename). \throws InputError naming the file when it cannot be written.
    void saveModel(TraversabilityNet &net, const std::string &dir);

    /// \brief Reads `dir`/model.yaml. \throws InputError naming the file and field when it is missing,
    /// malformed, of another format, or its config is invalid.
    NetworkConfig readModelConfig(const std::string &dir);

    /// \brief Rebuilds the network of `dir` on `device` (eval mode) with its weights.
    /// \throws InputError naming the file when model.yaml is bad (readModelConfig()), or weights.pt is
    /// missing, truncated, corrupted (size or hash differs from model.yaml's) or does not fit the config.
    TraversabilityNet loadNetwork(const std::string &dir, const c10::Device &device);
}  // namespace trav::learning
