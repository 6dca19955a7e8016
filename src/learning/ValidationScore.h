#pragma once
/// \file
/// \brief Private: the per-epoch validation of a training run (Trainer.cpp): how well the similarity to the
/// traversable prototypes separates the validation frames' own self-supervised labels.

#include "trav/learning/BevDataset.h"
#include "trav/learning/TraversabilityNet.h"

#include <ATen/core/Tensor.h>
#include <c10/core/Device.h>

#include <cstddef>
#include <vector>

namespace trav::learning
{
    /// \brief Area under the ROC curve of `positives` against `negatives` (the Mann-Whitney statistic: the
    /// chance that a random positive scores above a random negative, ties counting one half); NaN when
    /// either is empty. O(n log n).
    double rankAuroc(const std::vector<float> &positives, const std::vector<float> &negatives);

    /// \brief What one validation pass measured.
    struct ValidationScore
    {
        double auroc = 0;  ///< NaN when the frames hold no traversable or no non-traversable label
        std::size_t frames = 0;
        std::size_t traversable = 0;      ///< labelled pixels scored
        std::size_t non_traversable = 0;
    };

    /// \brief Validation AUROC: each frame's pixels scored by the maximum cosine similarity of their features to
    /// the rows of `prototypes` ([K, D], unit rows; any device), the traversable (255) against the
    /// non-traversable (0) labels. The network runs in eval mode without gradients; its mode is restored.
    ValidationScore validate(TraversabilityNet &net, const BevDataset &dataset, const std::vector<std::size_t> &frames,
                             const at::Tensor &prototypes, const c10::Device &device);

    /// \brief At most `most` of `frames`, evenly spaced (all of them when there are no more).
    std::vector<std::size_t> evenlySpaced(const std::vector<std::size_t> &frames, std::size_t most);
}  // namespace trav::learning
