#pragma once
/// \file
/// \brief Inference with a saved model (ModelFiles.h): BEV tensor -> per-pixel features [D, H, W], no
/// training code involved. Runs under c10::InferenceMode with batch normalisation folded into the
/// convolutions.

#include "trav/learning/NetworkConfig.h"
#include "trav/learning/TraversabilityNet.h"

#include <ATen/core/Tensor.h>
#include <c10/core/Device.h>

#include <string>

namespace trav::learning
{
    /// \brief How a model is loaded for inference.
    struct InferenceOptions
    {
        std::string device = "cpu";    ///< "cpu", "cuda", "cuda:N" (DeviceSelection.h)
        bool fuse_batch_norm = true;   ///< fold batch norm into the convolutions (same result, faster)
        /// \brief Feed the network in channels-last memory format (oneDNN's preferred layout on the CPU;
        /// measured in docs/BENCHMARKS.md: about 1.5x faster on the 2-core CPU). Same result.
        bool channels_last = true;

        std::string validate() const;
    };

    /// \brief A loaded model.
    class TraversabilityModel
    {
    public:
        /// \brief loadNetwork(dir) on options.device, prepared for inference.
        /// \throws InputError as loadNetwork() does, or for bad options.
        static TraversabilityModel load(const std::string &dir, const InferenceOptions &options = {});

        /// \brief BEV [C, H, W] -> features [D, H, W]; or a batch [B, C, H, W] -> [B, D, H, W]. Float input
        /// on any device (moved to the model's). \throws InputError when C, H or W differ from the model's
        /// config (a BEV of another configuration).
        at::Tensor features(const at::Tensor &bev) const;

        /// \brief \throws InputError (naming both) when a BEV of rows x cols cells of `resolution` [m] with
        /// `channels` is not what the model was trained on.
        void requireBev(int rows, int cols, double resolution, InputChannels channels) const;

        const NetworkConfig &config() const
        {
            return config_;
        }
        const c10::Device &device() const
        {
            return device_;
        }

    private:
        TraversabilityModel(TraversabilityNet net, const InferenceOptions &options, const c10::Device &device);

        mutable TraversabilityNet net_;  ///< forward() is not const in LibTorch; inference does not change it
        NetworkConfig config_;
        InferenceOptions options_;
        c10::Device device_;
    };
}  // namespace trav::learning
