// K-means (k-means++ seeding), the hierarchical prototypes (eq. 6) and the feature queues.
#include "trav/learning/FeatureQueue.h"
#include "trav/learning/KMeans.h"

#include "trav/core/Error.h"

#include <ATen/ATen.h>
#include <gtest/gtest.h>

#include <set>

namespace trav::learning
{
    TEST(KMeans, RecoversPlantedClusters)
    {
        at::Generator g = at::detail::createCPUGenerator(7);
        const int k = 5, per = 60, d = 4;
        const at::Tensor centres = at::randn({k, d}, g) * 5.0;
        const at::Tensor truth = at::arange(k, at::kLong).repeat_interleave(per);
        const at::Tensor samples = centres.index_select(0, truth) + 0.1 * at::randn({k * per, d}, g);
        KMeansOptions options;
        options.normalise = false;
        const KMeansResult result = kmeans(samples, k, options, g);
        ASSERT_EQ(result.centroids.size(0), k);
        // Every planted cluster maps to one found cluster and vice versa.
        std::set<int64_t> found;
        for (int c = 0; c < k; ++c)
        {
            const at::Tensor labels = result.labels.slice(0, c * per, (c + 1) * per);
            EXPECT_TRUE(labels.eq(labels[0]).all().item<bool>()) << "planted cluster " << c << " split";
            found.insert(labels[0].item<int64_t>());
            const at::Tensor centroid = result.centroids[labels[0].item<int64_t>()];
            EXPECT_LT((centroid - centres[c]).norm().item<double>(), 0.1);
        }
        EXPECT_EQ(found.size(), static_cast<std::size_t>(k));
    }

    TEST(KMeans, IsDeterministicAndNormalisesPrototypes)
    {
        const at::Tensor samples = at::randn({200, 3}, at::detail::createCPUGenerator(3));
        const KMeansResult a = kmeans(samples, 8, {}, at::detail::createCPUGenerator(5));
        const KMeansResult b = kmeans(samples, 8, {}, at::detail::createCPUGenerator(5));
        EXPECT_TRUE(at::equal(a.centroids, b.centroids));
        EXPECT_TRUE(at::allclose(a.centroids.norm(2, {1}), at::ones({8})));
    }

    TEST(KMeans, RejectsTooFewSamples)
    {
        EXPECT_THROW(kmeans(at::randn({3, 2}), 4, {}, at::detail::createCPUGenerator(1)), InputError);
        EXPECT_THROW(kmeans(at::randn({3}), 1, {}, at::detail::createCPUGenerator(1)), InputError);
    }

    TEST(PrototypeHierarchy, ScalesTheLevelsDownForASmallQueue)
    {
        EXPECT_EQ(scaledClusterCounts({50, 100, 500}, 100000, 4), (std::vector<int>{50, 100, 500}));
        EXPECT_EQ(scaledClusterCounts({50, 100, 500}, 800, 4), (std::vector<int>{50, 100, 200}));
        EXPECT_EQ(scaledClusterCounts({50, 100, 500}, 3, 4), (std::vector<int>{1, 1, 1}));
        const auto levels = prototypeHierarchy(at::randn({120, 3}), {5, 10, 500}, 4, {}, at::detail::createCPUGenerator(2));
        ASSERT_EQ(levels.size(), 3u);
        EXPECT_EQ(levels[0].size(0), 5);
        EXPECT_EQ(levels[1].size(0), 10);
        EXPECT_EQ(levels[2].size(0), 30);
    }

    TEST(FeatureQueue, KeepsItsCapacityAndTheNewestRows)
    {
        FeatureQueue queue(5, 2);
        EXPECT_EQ(queue.size(), 0);
        EXPECT_EQ(queue.contents().size(0), 0);
        queue.push(at::arange(6, at::kFloat).view({3, 2}));  // rows 0..2
        EXPECT_EQ(queue.size(), 3);
        queue.push(at::arange(6, 12, at::kFloat).view({3, 2}));  // rows 3..5: row 0 drops out
        EXPECT_EQ(queue.size(), 5);
        EXPECT_TRUE(at::equal(queue.contents(), at::arange(2, 12, at::kFloat).view({5, 2})));
        queue.push(at::arange(100, 120, at::kFloat).view({10, 2}));  // more than the capacity
        EXPECT_EQ(queue.size(), 5);
        EXPECT_TRUE(at::equal(queue.contents(), at::arange(110, 120, at::kFloat).view({5, 2})));
        EXPECT_THROW(queue.push(at::zeros({2, 3})), InputError);
        at::Tensor tracked = at::ones({1, 2}).set_requires_grad(true);
        queue.push(tracked * 2);
        EXPECT_FALSE(queue.contents().requires_grad());
    }
}  // namespace trav::learning
