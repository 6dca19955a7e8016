#pragma once
/// \file
/// \brief Private: a module's parameters and buffers in a weights file (torch::serialize archives, LibTorch's zip
/// format), shared by the saved traversability model (ModelFiles.h) and the autoencoder baseline
/// (ReconstructionNet.h). The model file beside it records the size and FNV-1a 64 hash (FileHash.h).

#include <torch/nn/module.h>

#include <string>

namespace trav::learning
{
    /// \brief Writes every parameter and buffer of `module` (on the CPU) to `weights`, atomically.
    /// \throws InputError naming the file when it cannot be written.
    void writeWeightsFile(torch::nn::Module &module, const std::string &weights);
    /// \brief \throws InputError naming the file when it is missing, of another size or hash.
    void checkWeightsFile(const std::string &weights, unsigned long long bytes, const std::string &fnv1a64);
    /// \brief Copies the tensors of `weights` into `module`'s parameters and buffers (same names and shapes).
    /// \throws InputError naming the file and tensor when it is unreadable, lacks a tensor or has another shape.
    void readWeightsFile(torch::nn::Module &module, const std::string &weights);
}  // namespace trav::learning
