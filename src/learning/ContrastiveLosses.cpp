#include "trav/learning/ContrastiveLosses.h"

#include "trav/core/Error.h"

#include <ATen/ATen.h>

#include <algorithm>
#include <string>

namespace trav::learning
{
    namespace
    {
        /// A zero that keeps `features` in the autograd graph (so backward() works on any combination).
        at::Tensor attachedZero(const at::Tensor &features)
        {
            return features.sum() * 0.0;
        }

        void requireRows(const at::Tensor &t, const char *what)
        {
            if (t.dim() != 2)
                throw InputError(std::string("loss: ") + what + " must be [N, D], got " + std::to_string(t.dim()) +
                                 " dimensions");
        }

        at::Tensor unit(const at::Tensor &t)
        {
            return t / t.norm(2, {1}, /*keepdim=*/true).clamp_min(1e-12);
        }
    }  // namespace

    at::Tensor contrastLoss(const at::Tensor &trav, const at::Tensor &untrav, double tau)
    {
        requireRows(trav, "F_trav");
        requireRows(untrav, "F_untrav");
        const int64_t n = trav.size(0);
        if (n < 2 || untrav.size(0) < 1)
            return attachedZero(trav) + attachedZero(untrav);
        // Eq. 5: log( exp(z_i.z_j/tau) / sum_k exp(z_i.z_k/tau) ) = z_i.z_j/tau - logsumexp_k(z_i.z_k/tau).
        const at::Tensor positive = at::matmul(trav, trav.t()) / tau;                        // [N, N]
        const at::Tensor normaliser = at::logsumexp(at::matmul(trav, untrav.t()) / tau, {1}, true);  // [N, 1]
        const at::Tensor off_diagonal = 1.0 - at::eye(n, trav.options());
        const at::Tensor log_ratio = (positive - normaliser) * off_diagonal;
        return -log_ratio.sum() / static_cast<double>(n * (n - 1));
    }

    at::Tensor protoLoss(const at::Tensor &features, const std::vector<at::Tensor> &positives,
                         const std::vector<at::Tensor> &negatives, double tau)
    {
        requireRows(features, "features");
        if (positives.size() != negatives.size())
            throw InputError("protoLoss: " + std::to_string(positives.size()) + " positive levels but " +
                             std::to_string(negatives.size()) + " negative levels");
        const int64_t n = features.size(0);
        if (n == 0 || positives.empty())
            return attachedZero(features);
        at::Tensor total = attachedZero(features);
        for (std::size_t m = 0; m < positives.size(); ++m)
        {
            // Eq. 7, level m: the normalisation runs over j = 0 (the positive, as in PCL) .. r (the negatives).
            const at::Tensor pos = (features * positives[m]).sum(1, true) / tau;  // [N, 1]
            at::Tensor logits = pos;
            if (negatives[m].size(0) > 0)
                logits = at::cat({pos, at::matmul(features, negatives[m].t()) / tau}, 1);  // [N, 1 + r]
            total = total + (at::logsumexp(logits, {1}) - pos.squeeze(1)).sum();
        }
        return total / static_cast<double>(n * static_cast<int64_t>(positives.size()));
    }

    at::Tensor nearestPrototype(const at::Tensor &features, const at::Tensor &prototypes)
    {
        at::NoGradGuard no_grad;
        return at::matmul(unit(features), unit(prototypes).t()).argmax(1);
    }

    at::Tensor sampledProtoLoss(const at::Tensor &features, const std::vector<at::Tensor> &own,
                                const std::vector<at::Tensor> &other, int r, double tau, at::Generator generator)
    {
        if (own.size() != other.size())
            throw InputError("sampledProtoLoss: the two prototype hierarchies have different numbers of levels");
        requireRows(features, "features");
        if (features.size(0) == 0 || own.empty())
            return attachedZero(features);
        std::vector<at::Tensor> positives;
        std::vector<at::Tensor> negatives;
        for (std::size_t m = 0; m < own.size(); ++m)
        {
            positives.push_back(own[m].index_select(0, nearestPrototype(features, own[m])));
            const int64_t available = other[m].size(0);
            const int64_t count = std::min<int64_t>(r, available);
            const at::Tensor pick = at::randperm(available, generator, at::TensorOptions().dtype(at::kLong))
                                        .slice(0, 0, count)
                                        .to(other[m].device());
            negatives.push_back(other[m].index_select(0, pick));
        }
        return protoLoss(features, positives, negatives, tau);
    }

    at::Tensor clusterLoss(const at::Tensor &trav, const at::Tensor &untrav, const std::vector<at::Tensor> &trav_prototypes,
                           const std::vector<at::Tensor> &untrav_prototypes, int r, double tau, at::Generator generator)
    {
        // Eq. 8.
        return sampledProtoLoss(trav, trav_prototypes, untrav_prototypes, r, tau, generator) +
               sampledProtoLoss(untrav, untrav_prototypes, trav_prototypes, r, tau, generator);
    }

    std::vector<at::Tensor> assignUnlabelled(const at::Tensor &unlabelled, const std::vector<at::Tensor> &trav_prototypes,
                                             const std::vector<at::Tensor> &untrav_prototypes)
    {
        if (trav_prototypes.size() != untrav_prototypes.size())
            throw InputError("assignUnlabelled: the two prototype hierarchies have different numbers of levels");
        at::NoGradGuard no_grad;
        std::vector<at::Tensor> assigned;
        for (std::size_t m = 0; m < trav_prototypes.size(); ++m)
        {
            // Eq. 9: argmax of the cosine similarity over P_m = P_m^trav u P_m^untrav.
            const at::Tensor all = at::cat({trav_prototypes[m], untrav_prototypes[m]}, 0);
            assigned.push_back(all.index_select(0, nearestPrototype(unlabelled, all)));
        }
        return assigned;
    }

    at::Tensor psaLoss(const at::Tensor &features, const std::vector<at::Tensor> &assigned, const at::Tensor &noise,
                       double sigma)
    {
        requireRows(features, "F_unlabel");
        const int64_t n = features.size(0);
        if (n == 0 || assigned.empty())
            return attachedZero(features);
        const at::Tensor v = features + sigma * noise;  // eq. 10
        at::Tensor total = attachedZero(features);
        for (const auto &p : assigned)
            total = total + (v - p).pow(2).sum();  // eq. 11, first line
        return total / static_cast<double>(n * static_cast<int64_t>(assigned.size()));
    }

    at::Tensor unlabelLoss(const at::Tensor &unlabelled, const std::vector<at::Tensor> &trav_prototypes,
                           const std::vector<at::Tensor> &untrav_prototypes, double sigma, at::Generator generator)
    {
        requireRows(unlabelled, "F_unlabel");
        if (unlabelled.size(0) == 0 || trav_prototypes.empty())
            return attachedZero(unlabelled);
        const std::vector<at::Tensor> assigned = assignUnlabelled(unlabelled, trav_prototypes, untrav_prototypes);
        const at::Tensor noise =
            at::randn(unlabelled.sizes(), generator, at::TensorOptions().dtype(unlabelled.scalar_type()))
                .to(unlabelled.device());
        return psaLoss(unlabelled, assigned, noise, sigma);
    }

    double lossWeight(int epoch, int warmup_epochs)
    {
        if (warmup_epochs <= 0)
            return 1.0;
        return std::min(1.0, static_cast<double>(std::max(epoch, 0)) / static_cast<double>(warmup_epochs));
    }
}  // namespace trav::learning
