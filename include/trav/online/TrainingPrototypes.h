#pragma once
/// \file
/// \brief The fixed prototypes of the ablation (Table II, "fixed"): K-means centres of a trained model's
/// features on the traversable-labelled pixels of its training frames, saved as a prototype bank that
/// `trav run --prototypes fixed` uses unchanged.

#include "trav/online/PrototypeBank.h"

#include <cstdint>
#include <string>
#include <vector>

namespace trav::online
{
    /// \brief How the training set's prototypes are made.
    struct TrainingPrototypeOptions
    {
        double train_fraction = 0.6;       ///< the frames used: each folder's first fraction in time order
        std::size_t pixels_per_frame = 256;  ///< traversable pixels sampled per frame (random, seeded), > 0
        int prototypes = 100;              ///< K-means k (at most a quarter of the samples), 1..capacity
        std::uint64_t seed = 1;
        std::string validate() const;
    };

    /// \brief Runs the model in `model_dir` over the training frames of `data_dirs` and returns the bank of
    /// K-means centres (mode Fixed). \throws InputError for a bad model, data or options, or when the
    /// training frames have no traversable label at all.
    PrototypeBank trainingPrototypes(const std::string &model_dir, const std::vector<std::string> &data_dirs,
                                             const TrainingPrototypeOptions &options = {});
}  // namespace trav::online
