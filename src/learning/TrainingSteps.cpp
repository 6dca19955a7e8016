#include "TrainingSteps.h"

#include <ATen/ATen.h>

#include <algorithm>
#include <cmath>

namespace trav::learning
{
    /// Flips / turns (image, label and observed mask together), colour jitter (RGB only, coloured cells only) and
    /// colour dropout (a box loses its colour; rgb+geometry input only).
    void augment(BevSample &sample, const AugmentationConfig &a, std::mt19937_64 &rng)
    {
        std::uniform_real_distribution<double> unit(0.0, 1.0);
        if (a.flips && unit(rng) < 0.5)
        {
            sample.input = at::flip(sample.input, {2});
            sample.label = at::flip(sample.label, {1});
            sample.observed = at::flip(sample.observed, {1});
        }
        if (a.flips && unit(rng) < 0.5)
        {
            sample.input = at::flip(sample.input, {1});
            sample.label = at::flip(sample.label, {0});
            sample.observed = at::flip(sample.observed, {0});
        }
        if (a.rotations)
        {
            const bool square = sample.input.size(1) == sample.input.size(2);
            const int turns = square ? static_cast<int>(rng() % 4) : 2 * static_cast<int>(rng() % 2);
            if (turns != 0)
            {
                sample.input = at::rot90(sample.input, turns, {1, 2});
                sample.label = at::rot90(sample.label, turns, {0, 1});
                sample.observed = at::rot90(sample.observed, turns, {0, 1});
            }
        }
        if (a.brightness > 0.0 || a.contrast > 0.0)
        {
            const double brightness = 1.0 + a.brightness * (2.0 * unit(rng) - 1.0);
            const double contrast = 1.0 + a.contrast * (2.0 * unit(rng) - 1.0);
            at::Tensor rgb = sample.input.slice(0, 0, 3);
            const at::Tensor coloured = rgb.sum(0, true).gt(0).to(rgb.scalar_type());
            const double count = std::max(1.0, coloured.sum().item<double>() * 3.0);
            const double mean = (rgb * coloured).sum().item<double>() / count;
            at::Tensor jittered = ((rgb - mean) * contrast + mean) * brightness;
            sample.input = sample.input.clone();
            sample.input.slice(0, 0, 3).copy_(jittered.clamp(0.0, 1.0) * coloured);
        }
        if (a.colour_dropout > 0.0 && sample.input.size(0) > kColouredChannel && unit(rng) < a.colour_dropout)
        {
            const int64_t rows = sample.input.size(1), cols = sample.input.size(2);
            const auto side = [&](int64_t n) { return std::max<int64_t>(1, std::llround(n * (0.3 + 0.7 * unit(rng)))); };
            const int64_t box_rows = side(rows), box_cols = side(cols);
            const int64_t row0 = static_cast<int64_t>(unit(rng) * static_cast<double>(rows - box_rows + 1));
            const int64_t col0 = static_cast<int64_t>(unit(rng) * static_cast<double>(cols - box_cols + 1));
            sample.input = sample.input.clone();
            const at::Tensor box = sample.input.slice(1, row0, row0 + box_rows).slice(2, col0, col0 + box_cols);
            box.slice(0, 0, 3).zero_();
            box.select(0, kColouredChannel).zero_();
        }
        sample.input = sample.input.contiguous();
        sample.label = sample.label.contiguous();
        sample.observed = sample.observed.contiguous();
    }

    /// Up to `most` rows of `features` [P, D] where `mask` [P] holds, drawn without replacement.
    at::Tensor samplePixels(const at::Tensor &features, const at::Tensor &mask, int most, at::Generator &generator)
    {
        const at::Tensor ids = mask.nonzero().squeeze(1);
        const int64_t n = ids.size(0);
        if (n <= most)
            return features.index_select(0, ids.to(features.device()));
        const at::Tensor pick = at::randperm(n, generator, at::TensorOptions().dtype(at::kLong)).slice(0, 0, most);
        return features.index_select(0, ids.index_select(0, pick).to(features.device()));
    }

    at::Tensor colourInvarianceLoss(TraversabilityNet &net, const at::Tensor &input, const at::Tensor &features,
                                    int most, at::Generator &generator)
    {
        const int64_t batch = input.size(0), rows = input.size(2), cols = input.size(3);
        at::Tensor stripped = input.clone();
        at::Tensor in_box = at::zeros({batch, rows, cols}, at::TensorOptions().dtype(at::kBool));  // on the CPU
        const auto uniform = [&generator]() { return at::rand({1}, generator, at::TensorOptions().dtype(at::kDouble)).item<double>(); };
        for (int64_t b = 0; b < batch; ++b)
        {
            const auto side = [&](int64_t n) { return std::max<int64_t>(1, std::llround(n * (0.3 + 0.7 * uniform()))); };
            const int64_t box_rows = side(rows), box_cols = side(cols);
            const int64_t row0 = static_cast<int64_t>(uniform() * static_cast<double>(rows - box_rows + 1));
            const int64_t col0 = static_cast<int64_t>(uniform() * static_cast<double>(cols - box_cols + 1));
            at::Tensor box = stripped.select(0, b).slice(1, row0, row0 + box_rows).slice(2, col0, col0 + box_cols);
            box.slice(0, 0, 3).zero_();
            box.select(0, kColouredChannel).zero_();
            in_box.select(0, b).slice(0, row0, row0 + box_rows).slice(1, col0, col0 + box_cols).fill_(true);
        }
        const at::Tensor was_coloured = input.select(1, kColouredChannel).gt(0.5).cpu();
        const at::Tensor ids = in_box.logical_and(was_coloured).reshape({-1}).nonzero().squeeze(1);
        if (ids.size(0) == 0)
            return features.sum() * 0.0;
        at::Tensor pick = ids;
        if (ids.size(0) > most)
            pick = ids.index_select(0, at::randperm(ids.size(0), generator, at::TensorOptions().dtype(at::kLong)).slice(0, 0, most));
        pick = pick.to(features.device());
        const int64_t d = features.size(1);
        const at::Tensor target = features.index_select(0, pick).detach();
        const at::Tensor colourless = net->forward(stripped).permute({0, 2, 3, 1}).reshape({-1, d}).index_select(0, pick);
        return (1.0 - (colourless * target).sum(1)).mean();
    }

    double setLearningRate(torch::optim::Adam &optimizer, double lr)
    {
        for (auto &group : optimizer.param_groups())
            static_cast<torch::optim::AdamOptions &>(group.options()).lr(lr);
        return lr;
    }

}  // namespace trav::learning
