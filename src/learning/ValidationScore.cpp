#include "ValidationScore.h"

#include <ATen/ATen.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

namespace trav::learning
{
    double rankAuroc(const std::vector<float> &positives, const std::vector<float> &negatives)
    {
        if (positives.empty() || negatives.empty())
            return std::numeric_limits<double>::quiet_NaN();
        std::vector<std::pair<float, bool>> all;
        all.reserve(positives.size() + negatives.size());
        for (const float s : positives)
            all.emplace_back(s, true);
        for (const float s : negatives)
            all.emplace_back(s, false);
        std::sort(all.begin(), all.end(), [](const auto &a, const auto &b) { return a.first < b.first; });
        double positive_rank_sum = 0;  // 1-based ranks, a tie's mean rank for each of its members
        for (std::size_t i = 0; i < all.size();)
        {
            std::size_t j = i;
            std::size_t tie_positives = 0;
            for (; j < all.size() && all[j].first == all[i].first; ++j)
                tie_positives += all[j].second ? 1 : 0;
            positive_rank_sum += static_cast<double>(tie_positives) * 0.5 * static_cast<double>(i + 1 + j);
            i = j;
        }
        const double p = static_cast<double>(positives.size());
        const double n = static_cast<double>(negatives.size());
        return (positive_rank_sum - p * (p + 1.0) / 2.0) / (p * n);
    }

    ValidationScore validate(TraversabilityNet &net, const BevDataset &dataset, const std::vector<std::size_t> &frames,
                             const at::Tensor &prototypes, const c10::Device &device)
    {
        const bool was_training = net->is_training();
        net->eval();
        at::NoGradGuard no_grad;
        const at::Tensor bank = prototypes.to(device, at::kFloat).t().contiguous();  // [D, K]
        std::vector<float> traversable, non_traversable;
        for (const std::size_t index : frames)
        {
            const BevSample sample = dataset.load(index);
            const at::Tensor features = net->forward(sample.input.unsqueeze(0).to(device));  // [1, D, H, W]
            const int64_t d = features.size(1);
            const at::Tensor pixels = features.reshape({d, -1}).t();                         // [P, D]
            const at::Tensor score = std::get<0>(at::matmul(pixels, bank).max(1)).to(c10::kCPU).contiguous();
            const at::Tensor label = sample.label.reshape({-1}).contiguous();
            const float *s = score.data_ptr<float>();
            const auto *l = label.data_ptr<std::uint8_t>();
            for (int64_t k = 0; k < label.numel(); ++k)
            {
                if (l[k] == kLabelTraversable)
                    traversable.push_back(s[k]);
                else if (l[k] == kLabelNonTraversable)
                    non_traversable.push_back(s[k]);
            }
        }
        if (was_training)
            net->train();
        ValidationScore result;
        result.auroc = rankAuroc(traversable, non_traversable);
        result.frames = frames.size();
        result.traversable = traversable.size();
        result.non_traversable = non_traversable.size();
        return result;
    }

    std::vector<std::size_t> evenlySpaced(const std::vector<std::size_t> &frames, std::size_t most)
    {
        if (frames.size() <= most)
            return frames;
        std::vector<std::size_t> picked;
        picked.reserve(most);
        for (std::size_t i = 0; i < most; ++i)
            picked.push_back(frames[i * frames.size() / most]);
        return picked;
    }
}  // namespace trav::learning
