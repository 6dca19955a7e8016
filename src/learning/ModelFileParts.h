#pragma once
/// \file
/// \brief Private: the parts of a saved model folder that the traversability model (ModelFiles.h) and the
/// autoencoder baseline (ReconstructionNet.h) share: `weights.pt` (a module's parameters and buffers,
/// torch::serialize archives, LibTorch's zip format) and `model.yaml` (written last: format, the NetworkConfig
/// fields, method-specific fields, the weights' size and FNV-1a 64 hash, the LibTorch version).

#include "trav/learning/NetworkConfig.h"

#include "trav/core/Error.h"

#include <torch/nn/module.h>
#include <yaml-cpp/yaml.h>

#include <functional>
#include <string>

namespace trav::learning
{
    /// \brief A field of a model file. \throws InputError naming the file and field when missing or of a wrong type.
    template <typename T>
    T modelField(const YAML::Node &node, const char *key, const std::string &file)
    {
        const YAML::Node value = node[key];
        if (!value)
            throw InputError(file + ": missing field '" + key + "'");
        try
        {
            return value.as<T>();
        }
        catch (const YAML::Exception &)
        {
            throw InputError(file + ": field '" + key + "' has a wrong value '" +
                             (value.IsScalar() ? value.Scalar() : std::string("(not a scalar)")) + "'");
        }
    }

    /// \brief Writes `module`'s weights to `dir`/weights.pt, then `dir`/model.yaml (format, `comment`, the network
    /// fields of `config`, whatever `extra` emits into the map, the weights' size and hash), each atomically.
    /// \throws InputError naming the file when it cannot be written.
    void writeModelFolder(torch::nn::Module &module, const std::string &dir, const char *format, const std::string &comment,
                          const NetworkConfig &config, const std::function<void(YAML::Emitter &)> &extra = {});

    /// \brief `dir`/model.yaml of `format`. \throws InputError naming the file when it is missing, malformed or of
    /// another format; `file` receives its path.
    YAML::Node readModelFile(const std::string &dir, const char *format, std::string &file);

    /// \brief The NetworkConfig fields of a model.yaml. \throws InputError naming the file and field.
    NetworkConfig readNetworkFields(const YAML::Node &root, const std::string &file);

    /// \brief Checks `dir`/weights.pt against model.yaml's size and hash, then copies its tensors into `module`
    /// (same names and shapes). \throws InputError naming the file (and tensor) otherwise.
    void loadWeights(torch::nn::Module &module, const std::string &dir, const YAML::Node &root, const std::string &file);
}  // namespace trav::learning
