#pragma once
/// \file
/// \brief Private: the pieces of a training step that the paper's method (Trainer.cpp) and the autoencoder
/// baseline (AutoencoderTraining.cpp) share.

#include "trav/learning/BevDataset.h"
#include "trav/learning/Trainer.h"
#include "trav/learning/TrainingConfig.h"
#include "trav/learning/TraversabilityNet.h"

#include <ATen/core/Generator.h>
#include <ATen/core/Tensor.h>
#include <c10/core/Device.h>
#include <torch/optim/adam.h>

#include <random>
#include <string>
#include <vector>

namespace trav::learning
{
    /// \brief Flips / turns (image and label together) and colour jitter (RGB only, coloured cells only).
    void augment(BevSample &sample, const AugmentationConfig &a, std::mt19937_64 &rng);

    /// \brief Up to `most` rows of `features` [P, D] where `mask` [P] holds, drawn without replacement.
    at::Tensor samplePixels(const at::Tensor &features, const at::Tensor &mask, int most, at::Generator &generator);

    /// \brief LossConfig::colour_invariance's term for a batch: `input` [B, C, H, W] (rgb+geometry) is run again
    /// through `net` with the colour of one random box per frame removed (each side 30-100 % of the frame's);
    /// at up to `most` cells of the boxes that had colour, 1 - cosine between those features and `features`
    /// (the full input's, [B H W, D], unit rows; not differentiated through). 0 (attached) without such cells.
    at::Tensor colourInvarianceLoss(TraversabilityNet &net, const at::Tensor &input, const at::Tensor &features,
                                    int most, at::Generator &generator);

    /// \brief Sets Adam's rate in every parameter group; returns it.
    double setLearningRate(torch::optim::Adam &optimizer, double lr);

    /// \brief The autoencoder baseline's run (TrainingMethod::SchmidAutoencoder): Adam with the config's
    /// polynomial decay on the mean squared reconstruction error of the traversed cells; then the error mapping
    /// from the training frames; writes the model (ReconstructionNet.h), training.yaml, losses.csv
    /// (epoch,step,l_reconstruction,lr) and loss_curve.png into `out_dir`. No resume (\throws InputError).
    TrainingResult trainAutoencoder(const TrainingConfig &config, const BevDataset &dataset,
                                    const std::vector<std::size_t> &train_frames, const std::string &out_dir,
                                    const c10::Device &device, bool resume, const ProgressCallback &progress);
}  // namespace trav::learning
