#include "trav/learning/KMeans.h"

#include "trav/core/Error.h"

#include <ATen/ATen.h>

#include <algorithm>
#include <sstream>

namespace trav::learning
{
    namespace
    {
        /// Squared Euclidean distances [N, k] between rows, clamped at 0 against round-off.
        at::Tensor squaredDistances(const at::Tensor &x, const at::Tensor &x_sq, const at::Tensor &centroids)
        {
            const at::Tensor c_sq = centroids.pow(2).sum(1).unsqueeze(0);  // [1, k]
            return (x_sq - 2.0 * at::matmul(x, centroids.t()) + c_sq).clamp_min_(0.0);
        }
    }  // namespace

    std::string KMeansOptions::validate() const
    {
        if (iterations < 1 || iterations > 10000)
        {
            std::ostringstream text;
            text << "iterations: must be in [1, 10000], got " << iterations;
            return text.str();
        }
        return "";
    }

    KMeansResult kmeans(const at::Tensor &samples, int k, const KMeansOptions &options, at::Generator generator)
    {
        throwIfInvalid(options, "kmeans options");
        if (samples.dim() != 2 || k < 1 || samples.size(0) < k)
            throw InputError("kmeans: need samples [N, D] with N >= k >= 1, got " + std::to_string(samples.dim()) +
                             " dimensions, N = " + std::to_string(samples.dim() == 2 ? samples.size(0) : 0) +
                             ", k = " + std::to_string(k));
        at::NoGradGuard no_grad;
        const at::Tensor x = samples.detach();
        const int64_t n = x.size(0);
        const at::Tensor x_sq = x.pow(2).sum(1, true);  // [N, 1]

        // k-means++ seeding. The draws are made on the CPU with the given generator (reproducible anywhere).
        std::vector<int64_t> seeds;
        seeds.reserve(static_cast<std::size_t>(k));
        seeds.push_back(at::randint(n, {1}, generator, at::TensorOptions().dtype(at::kLong)).item<int64_t>());
        at::Tensor nearest = squaredDistances(x, x_sq, x.index_select(0, at::tensor(seeds, at::kLong).to(x.device())))
                                 .squeeze(1);  // [N]
        for (int c = 1; c < k; ++c)
        {
            at::Tensor weights = nearest.to(at::kCPU, at::kDouble);
            int64_t next = 0;
            if (weights.sum().item<double>() > 0.0)
                next = at::multinomial(weights, 1, /*replacement=*/false, generator).item<int64_t>();
            else  // all samples coincide with seeds: any unused index
                next = at::randint(n, {1}, generator, at::TensorOptions().dtype(at::kLong)).item<int64_t>();
            seeds.push_back(next);
            const at::Tensor seed_row = x.index_select(0, at::tensor({next}, at::kLong).to(x.device()));
            nearest = at::minimum(nearest, squaredDistances(x, x_sq, seed_row).squeeze(1));
        }
        at::Tensor centroids = x.index_select(0, at::tensor(seeds, at::kLong).to(x.device())).clone();

        // Lloyd iterations.
        at::Tensor labels;
        for (int it = 0; it < options.iterations; ++it)
        {
            const at::Tensor distances = squaredDistances(x, x_sq, centroids);
            const at::Tensor new_labels = distances.argmin(1);
            const bool converged = labels.defined() && at::equal(new_labels, labels);
            labels = new_labels;
            if (converged)
                break;
            at::Tensor sums = at::zeros_like(centroids).index_add_(0, labels, x);
            at::Tensor counts = at::zeros({k}, x.options()).index_add_(0, labels, at::ones({n}, x.options()));
            const at::Tensor empty = counts.eq(0);
            centroids = sums / counts.clamp_min(1.0).unsqueeze(1);
            const int64_t empty_count = empty.sum().item<int64_t>();
            if (empty_count > 0)
            {
                // Re-seed each emptied cluster at the samples farthest from their centroids.
                const at::Tensor own = distances.gather(1, labels.unsqueeze(1)).squeeze(1);
                const at::Tensor far = std::get<1>(own.topk(std::min<int64_t>(empty_count, n)));
                const at::Tensor empty_ids = empty.nonzero().squeeze(1);
                centroids.index_copy_(0, empty_ids, x.index_select(0, far.slice(0, 0, empty_ids.size(0))));
                labels = at::Tensor();  // not converged
            }
        }
        labels = squaredDistances(x, x_sq, centroids).argmin(1);
        if (options.normalise)
            centroids = centroids / centroids.norm(2, {1}, true).clamp_min(1e-12);
        return {centroids, labels};
    }

    std::vector<int> scaledClusterCounts(const std::vector<int> &cluster_counts, int64_t available,
                                         int min_samples_per_prototype)
    {
        std::vector<int> counts;
        const int64_t per = std::max(1, min_samples_per_prototype);
        const int64_t most = std::max<int64_t>(1, available / per);
        for (int k : cluster_counts)
            counts.push_back(static_cast<int>(std::clamp<int64_t>(most, 1, std::max(1, k))));
        return counts;
    }

    std::vector<at::Tensor> prototypeHierarchy(const at::Tensor &queue, const std::vector<int> &cluster_counts,
                                               int min_samples_per_prototype, const KMeansOptions &options,
                                               at::Generator generator)
    {
        std::vector<at::Tensor> levels;
        for (int k : scaledClusterCounts(cluster_counts, queue.size(0), min_samples_per_prototype))
            levels.push_back(kmeans(queue, k, options, generator).centroids);
        return levels;
    }
}  // namespace trav::learning
