#pragma once
/// \file
/// \brief K-means on tensors (k-means++ seeding, Lloyd iterations) and the hierarchical prototypes of the
/// method paper's eq. 6: M independent clusterings of a feature queue with growing k (paper: 50, 100, 500).

#include <ATen/core/Generator.h>
#include <ATen/core/Tensor.h>

#include <string>
#include <vector>

namespace trav::learning
{
    /// \brief Options of one K-means run.
    struct KMeansOptions
    {
        int iterations = 20;       ///< Lloyd iterations at most (>= 1); stops early when no label changes
        /// \brief Whether the centroids are L2-normalised at the end (prototypes of unit features live on the
        /// sphere, as in PCL). The clustering itself is Euclidean.
        bool normalise = true;

        std::string validate() const;
    };

    /// \brief A clustering: centroids [k, D] and each sample's cluster [N] (long).
    struct KMeansResult
    {
        at::Tensor centroids;
        at::Tensor labels;
    };

    /// \brief K-means of the rows of `samples` ([N, D], any device, float or double) into k clusters:
    /// k-means++ seeding (each next seed drawn with probability proportional to the squared distance to the
    /// nearest seed), then Lloyd iterations; an emptied cluster is re-seeded at the sample farthest from its
    /// centroid. Deterministic for a given generator state (a CPU generator: the draws are made on the CPU).
    /// \throws InputError when samples is not [N, D] with N >= k >= 1, or the options are bad.
    KMeansResult kmeans(const at::Tensor &samples, int k, const KMeansOptions &options, at::Generator generator);

    /// \brief The k of each level for a queue of `available` samples: k_m' = clamp(floor(available /
    /// min_samples_per_prototype), 1, k_m), so that a small queue gets coarser levels (and every prototype
    /// stands for at least min_samples_per_prototype samples); levels that would repeat a smaller one's k
    /// are kept (M stays fixed, so eq. 7's 1/M means the same).
    std::vector<int> scaledClusterCounts(const std::vector<int> &cluster_counts, int64_t available,
                                         int min_samples_per_prototype);

    /// \brief Eq. 6 for one queue: one KMeans per level of scaledClusterCounts(); returns the centroids of each.
    std::vector<at::Tensor> prototypeHierarchy(const at::Tensor &queue, const std::vector<int> &cluster_counts,
                                               int min_samples_per_prototype, const KMeansOptions &options,
                                               at::Generator generator);
}  // namespace trav::learning
