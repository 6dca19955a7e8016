#pragma once
/// \file
/// \brief The three losses of the method paper, section III-C, on rows of unit feature vectors
/// ([N, D] tensors). Equation numbers are the paper's:
///
/// - eq. 5 (InfoNCE): L_contrast = -1/(N(N-1)) sum_{i != j in trav} log( exp(z_i.z_j / tau) /
///   sum_{k in untrav} exp(z_i.z_k / tau) ). As written in the paper the denominator holds only the
///   non-traversable samples (no positive term).
/// - eq. 6: the prototype hierarchies P_trav, P_untrav: M K-means clusterings of each queue (KMeans.h).
/// - eq. 7 (ProtoNCE, Li et al.'s PCL): L_Proto = -1/(NM) sum_i sum_m log( exp(z_i.p_pos / tau) /
///   sum_{j=0..r} exp(z_i.p_j / tau) ); following PCL, term j = 0 of the normalisation is the positive
///   prototype itself and j = 1..r are the r negatives sampled from the other class's prototypes of level m.
/// - eq. 8: L_cluster = L_Proto(F_trav, P) + L_Proto(F_untrav, P).
/// - eq. 9: an unlabelled z is assigned, per level m, the prototype of P_m^trav u P_m^untrav of largest
///   cosine similarity.
/// - eq. 10-11 (PSA): v_i = z_i + sigma eps, eps ~ N(0, I); L_unlabel = 1/(NM) sum_i sum_m ||v_i - p_{s,m}||^2
///   (the first line of eq. 11; one eps per sample, shared by the M levels).
/// - eq. 12: L = L_contrast + lambda (L_cluster + L_unlabel), lambda = min(1, epoch / E) (lossWeight()).
///
/// Each function returns a scalar differentiable with respect to the features (never the prototypes,
/// which come from a queue of detached features); with too few samples (e.g. no non-traversable pixel in a
/// batch) a term is 0, still attached to the graph.

#include <ATen/core/Tensor.h>
#include <ATen/core/Generator.h>

#include <vector>

namespace trav::learning
{
    /// \brief Eq. 5. \param trav [N, D] \param untrav [K, D]. 0 when N < 2 or K < 1.
    at::Tensor contrastLoss(const at::Tensor &trav, const at::Tensor &untrav, double tau);

    /// \brief Eq. 7 with the prototypes chosen: \param features [N, D] \param positives per level m, [N, D]:
    /// p_{s,m}^pos of each sample \param negatives per level m, [r_m, D]: the sampled negative prototypes
    /// (shared by the batch). Levels with r_m = 0 use the positive alone (their term is 0). 0 when N = 0 or
    /// there is no level.
    at::Tensor protoLoss(const at::Tensor &features, const std::vector<at::Tensor> &positives,
                         const std::vector<at::Tensor> &negatives, double tau);

    /// \brief Index of the prototype of largest cosine similarity for each row (eq. 9's argmax; also a
    /// labelled sample's own prototype in eq. 7). \param features [N, D] \param prototypes [k, D] -> [N] long.
    at::Tensor nearestPrototype(const at::Tensor &features, const at::Tensor &prototypes);

    /// \brief Eq. 7 with PCL's sampling: positives = nearestPrototype() in `own[m]`, r negatives drawn
    /// without replacement from `other[m]` (all of them when it has fewer than r).
    at::Tensor sampledProtoLoss(const at::Tensor &features, const std::vector<at::Tensor> &own,
                                const std::vector<at::Tensor> &other, int r, double tau, at::Generator generator);

    /// \brief Eq. 8: sampledProtoLoss(F_trav, P_trav vs P_untrav) + sampledProtoLoss(F_untrav, P_untrav vs P_trav).
    at::Tensor clusterLoss(const at::Tensor &trav, const at::Tensor &untrav, const std::vector<at::Tensor> &trav_prototypes,
                           const std::vector<at::Tensor> &untrav_prototypes, int r, double tau, at::Generator generator);

    /// \brief Eq. 9: per level m, p_{s,m}^unlabel [N, D] for each unlabelled feature (no gradient).
    std::vector<at::Tensor> assignUnlabelled(const at::Tensor &unlabelled, const std::vector<at::Tensor> &trav_prototypes,
                                             const std::vector<at::Tensor> &untrav_prototypes);

    /// \brief Eq. 10-11 with the noise given: v = features + sigma * noise; mean over samples and levels of
    /// ||v - assigned[m]||^2. \param noise [N, D]. 0 when N = 0 or there is no level.
    at::Tensor psaLoss(const at::Tensor &features, const std::vector<at::Tensor> &assigned, const at::Tensor &noise,
                       double sigma);

    /// \brief Eq. 9-11: assignUnlabelled() then psaLoss() with eps ~ N(0, I) drawn from `generator`.
    at::Tensor unlabelLoss(const at::Tensor &unlabelled, const std::vector<at::Tensor> &trav_prototypes,
                           const std::vector<at::Tensor> &untrav_prototypes, double sigma, at::Generator generator);

    /// \brief Eq. 12's weight: lambda = min(1, epoch / warmup_epochs), epoch counted from 0 (the first epoch
    /// trains with L_contrast alone while the queues fill). warmup_epochs <= 0 gives 1.
    double lossWeight(int epoch, int warmup_epochs);
}  // namespace trav::learning
