#include "trav/online/TrainingPrototypes.h"

#include "trav/core/Error.h"
#include "trav/learning/BevDataset.h"
#include "trav/learning/KMeans.h"
#include "trav/learning/TraversabilityModel.h"

#include <ATen/ATen.h>
#include <c10/core/InferenceMode.h>

#include <algorithm>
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
        return {};
    }

    PrototypeBank trainingPrototypes(const std::string &model_dir, const std::vector<std::string> &data_dirs,
                                             const TrainingPrototypeOptions &options)
    {
        throwIfInvalid(options, "training prototypes");
        const learning::TraversabilityModel model = learning::TraversabilityModel::load(model_dir);
        const learning::BevDataset dataset(data_dirs, model.config());
        std::mt19937_64 random(options.seed);
        std::vector<at::Tensor> samples;
        const c10::InferenceMode inference;
        for (const std::size_t index : dataset.splitByTime(options.train_fraction).train)
        {
            const learning::BevSample sample = dataset.load(index);
            const at::Tensor features = model.features(sample.input).to(at::kCPU);  // [D, H, W]
            const at::Tensor traversable =
                (sample.label == learning::kLabelTraversable).flatten().nonzero().flatten().to(at::kCPU);
            std::vector<std::int64_t> pixels(traversable.data_ptr<std::int64_t>(),
                                             traversable.data_ptr<std::int64_t>() + traversable.numel());
            if (pixels.empty())
                continue;
            std::shuffle(pixels.begin(), pixels.end(), random);
            pixels.resize(std::min(pixels.size(), options.pixels_per_frame));
            const at::Tensor rows = features.reshape({features.size(0), -1}).t();
            samples.push_back(rows.index_select(0, at::tensor(pixels, at::kLong)));
        }
        if (samples.empty())
            throw InputError("training prototypes: the training frames of the data have no traversable label");
        const at::Tensor all = at::cat(samples);
        const int k = static_cast<int>(std::max<std::int64_t>(1, std::min<std::int64_t>(options.prototypes, all.size(0) / 4)));
        at::Generator generator = at::detail::createCPUGenerator(options.seed);
        const learning::KMeansResult clusters = learning::kmeans(all, k, learning::KMeansOptions{}, generator);
        PrototypeBankOptions bank;
        bank.mode = PrototypeMode::Fixed;
        return PrototypeBank(clusters.centroids, bank);
    }
}  // namespace trav::online
