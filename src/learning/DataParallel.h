#pragma once
/// \file
/// \brief Private: the pieces of a data-parallel training step (DistributedTraining.h says what a distributed
/// Trainer does with them). Every function here is a collective: all ranks call it in the same order with
/// tensors of the same shapes. With a null group each reduces to the one-process step.

#include "trav/learning/DistributedTraining.h"

#include <ATen/core/Generator.h>
#include <ATen/core/Tensor.h>
#include <torch/nn/module.h>
#include <torch/nn/modules/batchnorm.h>
#include <torch/optim/adam.h>

#include <cstddef>
#include <vector>

namespace trav::learning
{
    /// \brief Positions [first, last) in an epoch's (padded) frame order that this rank loads for a step.
    struct BatchShard
    {
        std::size_t first = 0;
        std::size_t last = 0;
    };

    /// \brief The epoch order padded as PyTorch's DistributedSampler pads it: repeated from its start up to a
    /// multiple of `world_size`, so every rank has as many frames in every step.
    std::vector<std::size_t> padToWorld(std::vector<std::size_t> order, int world_size);

    /// \brief Steps of an epoch of `frames` (padded) positions in global batches of `world_size * batch_size`.
    std::size_t stepsPerEpoch(std::size_t frames, int world_size, int batch_size);

    /// \brief This rank's part of step `step`: the global batch is positions [step * W * b, ...) of the padded
    /// order, and rank r loads the r-th of its W equal parts (contiguous, so the global batch is the
    /// concatenation of the ranks' batches in rank order, as one process with batch W * b would see it).
    BatchShard shardOfStep(std::size_t frames, int world_size, int rank, int batch_size, std::size_t step);

    /// \brief samplePixels over the global batch: up to `most` rows of the ranks' `features` [P_r, D] where their
    /// `mask` [P_r] holds, drawn without replacement over all ranks' candidates in rank order by the same
    /// `generator` on every rank, in the order one process would draw them. Every rank gets the same rows; its
    /// own carry the gradient, the others' are constants, so back-propagating the global loss on every rank and
    /// summing the gradients gives the gradient of the global loss.
    at::Tensor sampleGlobalPixels(const at::Tensor &features, const at::Tensor &mask, int most, at::Generator &generator,
                                  TrainingGroup *group);

    /// \brief Sums every parameter's gradient over the ranks (a missing gradient counts as zeros), in flat
    /// buckets of about `bucket_bytes`, the last parameters (whose gradients backward computes first) first,
    /// all buckets in flight together.
    void allreduceGradients(const std::vector<at::Tensor> &parameters, TrainingGroup &group, std::size_t bucket_bytes);

    /// \brief Every rank's parameters and buffers become rank 0's.
    void broadcastModule(torch::nn::Module &module, TrainingGroup &group);

    /// \brief Every rank's Adam state (moments, step counts, rates) becomes rank 0's (serialised on rank 0 as
    /// torch::save writes it; for a resumed run that only rank 0 read from disk).
    void broadcastOptimizer(torch::optim::Adam &optimizer, TrainingGroup &group);

    /// \brief Rank 0's `values` on every rank (doubles).
    std::vector<double> broadcastValues(std::vector<double> values, TrainingGroup &group);

    /// \brief Batch normalisation in training mode with the statistics of the global batch (the mean and
    /// variance over all ranks' [N, H, W]; the running statistics updated from them as BatchNorm2d does); its
    /// backward all-reduces the two per-channel sums it needs. Forward and backward are collectives.
    at::Tensor synchronisedBatchNorm(const at::Tensor &x, torch::nn::BatchNorm2dImpl &norm, TrainingGroup &group);
}  // namespace trav::learning
