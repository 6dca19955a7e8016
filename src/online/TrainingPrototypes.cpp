#include "trav/online/TrainingPrototypes.h"

#include "trav/core/Error.h"
#include "trav/learning/BevDataset.h"
#include "trav/learning/KMeans.h"
#include "trav/learning/TraversabilityModel.h"

#include <ATen/ATen.h>
#include <c10/core/InferenceMode.h>

#include <algorithm>
#include <filesystem>
#include <random>

namespace trav::online
{
    std::string TrainingPrototypeOptions::validate() const
    {
        if (!(train_fraction > 0.0 && train_fraction < 1.0))
            return "train_fraction: must be in (0, 1)";
        if (pixels_per_frame == 0)
            return "pixels_per_frame: must be > 0";
        if (prototypes < 1 || prototypes > PrototypeBankOptions{}.capacity)
            return "prototypes: must be in 1 .. the bank's capacity";
        if (mapping_pixels_per_frame > 1000000)
            return "mapping_pixels_per_frame: must be <= 1000000";
        return {};
    }

    namespace
    {
        /// Up to `count` of `pixels` drawn at random (the first of a shuffle), removed from it.
        std::vector<std::int64_t> takeRandom(std::vector<std::int64_t> &pixels, std::size_t count, std::mt19937_64 &random)
        {
            std::shuffle(pixels.begin(), pixels.end(), random);
            const auto taken = static_cast<std::ptrdiff_t>(std::min(count, pixels.size()));
            std::vector<std::int64_t> chosen(pixels.begin(), pixels.begin() + taken);
            pixels.erase(pixels.begin(), pixels.begin() + taken);
            return chosen;
        }

        std::vector<std::int64_t> pixelsLabelled(const at::Tensor &label, std::uint8_t value)
        {
            const at::Tensor where = (label == value).flatten().nonzero().flatten().to(at::kCPU).contiguous();
            return std::vector<std::int64_t>(where.data_ptr<std::int64_t>(), where.data_ptr<std::int64_t>() + where.numel());
        }

        std::vector<float> toVector(const at::Tensor &values)
        {
            const at::Tensor flat = values.to(at::kCPU, at::kFloat).contiguous();
            return std::vector<float>(flat.data_ptr<float>(), flat.data_ptr<float>() + flat.numel());
        }
    }  // namespace

    TrainingSetPrototypes trainingPrototypes(const std::string &model_dir, const std::vector<std::string> &data_dirs,
                                             const TrainingPrototypeOptions &options)
    {
        throwIfInvalid(options, "training prototypes");
        const learning::TraversabilityModel model = learning::TraversabilityModel::load(model_dir);
        const learning::BevDataset dataset(data_dirs, model.config());
        std::mt19937_64 random(options.seed);
        // The mapping's pixels come from a stream of their own: the K-means samples (and so the bank) are those
        // drawn before the mapping existed.
        std::mt19937_64 mapping_random(options.seed ^ 0x9E3779B97F4A7C15ull);
        std::vector<at::Tensor> samples, held_traversable, held_non_traversable;
        const c10::InferenceMode inference;
        for (const std::size_t index : dataset.splitByTime(options.train_fraction).train)
        {
            const learning::BevSample sample = dataset.load(index);
            std::vector<std::int64_t> traversable = pixelsLabelled(sample.label, learning::kLabelTraversable);
            std::vector<std::int64_t> non_traversable = pixelsLabelled(sample.label, learning::kLabelNonTraversable);
            if (traversable.empty() && non_traversable.empty())
                continue;
            const at::Tensor features = model.features(sample.input).to(at::kCPU);  // [D, H, W]
            const at::Tensor rows = features.reshape({features.size(0), -1}).t();
            const auto select = [&](const std::vector<std::int64_t> &pixels) {
                return rows.index_select(0, at::tensor(pixels, at::kLong));
            };
            const std::vector<std::int64_t> clustered = takeRandom(traversable, options.pixels_per_frame, random);
            if (!clustered.empty())
                samples.push_back(select(clustered));
            const std::vector<std::int64_t> held = takeRandom(traversable, options.mapping_pixels_per_frame, mapping_random);
            if (!held.empty())
                held_traversable.push_back(select(held));
            const std::vector<std::int64_t> negative = takeRandom(non_traversable, options.mapping_pixels_per_frame,
                                                                     mapping_random);
            if (!negative.empty())
                held_non_traversable.push_back(select(negative));
        }
        if (samples.empty())
            throw InputError("training prototypes: the training frames of the data have no traversable label");
        const at::Tensor all = at::cat(samples);
        const int k = static_cast<int>(std::max<std::int64_t>(1, std::min<std::int64_t>(options.prototypes, all.size(0) / 4)));
        at::Generator generator = at::detail::createCPUGenerator(options.seed);
        const learning::KMeansResult clusters = learning::kmeans(all, k, learning::KMeansOptions{}, generator);
        PrototypeBankOptions bank_options;
        bank_options.mode = PrototypeMode::Fixed;
        // Each prototype stands for its cluster's samples (what an adaptive run started from this bank sees).
        const at::Tensor sizes = at::bincount(clusters.labels.to(at::kCPU, at::kLong).flatten(), {}, k).contiguous();
        std::vector<std::int64_t> counts(sizes.data_ptr<std::int64_t>(), sizes.data_ptr<std::int64_t>() + k);
        for (std::int64_t &count : counts)
            count = std::max<std::int64_t>(1, count);
        TrainingSetPrototypes result{PrototypeBank(clusters.centroids, counts, bank_options), std::nullopt, {}};

        if (options.mapping_pixels_per_frame == 0)
            result.mapping_note = "no similarity mapping fitted (mapping_pixels_per_frame 0)";
        else if (held_traversable.empty() || held_non_traversable.empty())
            result.mapping_note = "no similarity mapping fitted: the training frames have no " +
                                  std::string(held_traversable.empty() ? "further traversable" : "non-traversable") +
                                  " label";
        else
        {
            try
            {
                result.mapping = fitLogisticMapping(toVector(result.bank.similarity(at::cat(held_traversable))),
                                                    toVector(result.bank.similarity(at::cat(held_non_traversable))));
            }
            catch (const InputError &e)
            {
                result.mapping_note = std::string("no similarity mapping fitted: ") + e.what();
            }
        }
        return result;
    }

    void saveTrainingSetPrototypes(const TrainingSetPrototypes &prototypes, const std::string &model_dir)
    {
        const std::filesystem::path folder(model_dir);
        prototypes.bank.save((folder / "prototypes.json").string());
        const std::filesystem::path mapping = folder / kSimilarityMappingFile;
        if (prototypes.mapping)
            saveSimilarityMapping(*prototypes.mapping, mapping.string());
        else
        {
            std::error_code error;
            std::filesystem::remove(mapping, error);
            if (error)
                throw InputError(mapping.string() + ": cannot remove the earlier similarity mapping: " + error.message());
        }
    }
}  // namespace trav::online
