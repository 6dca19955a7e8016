#pragma once
/// \file
/// \brief What a trained model learns about its own training frames: the fixed prototypes of the ablation
/// (Table II, "fixed": K-means centres of its features on the traversable-labelled pixels, saved as a prototype
/// bank that `trav run --prototypes fixed` uses unchanged) and the similarity mapping fitted on the same frames'
/// self-supervised labels (SimilarityMapping.h).

#include "trav/online/PrototypeBank.h"
#include "trav/online/SimilarityMapping.h"

#include <cstdint>
#include <optional>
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
        /// \brief Per frame, further pixels of each class (disjoint from the K-means samples) whose similarity to
        /// the bank fits the mapping; 0: no mapping.
        std::size_t mapping_pixels_per_frame = 256;
        std::uint64_t seed = 1;
        std::string validate() const;
    };

    /// \brief What trainingPrototypes() found.
    struct TrainingSetPrototypes
    {
        PrototypeBank bank;  ///< mode Fixed
        /// \brief The fitted Logistic mapping; empty when mapping_pixels_per_frame is 0, when the training frames
        /// have no non-traversable label, or when the traversable labels are not the more similar (then
        /// `mapping_note` says why).
        std::optional<SimilarityMappingFit> mapping;
        std::string mapping_note;
    };

    /// \brief Runs the model in `model_dir` over the training frames of `data_dirs`: the bank of K-means centres
    /// of traversable-labelled features, then the logistic mapping fitted on the similarities to that bank of
    /// further traversable and non-traversable labelled pixels. \throws InputError for a bad model, data or
    /// options, or when the training frames have no traversable label at all.
    TrainingSetPrototypes trainingPrototypes(const std::string &model_dir, const std::vector<std::string> &data_dirs,
                                             const TrainingPrototypeOptions &options = {});

    /// \brief Writes the bank to `<model_dir>/prototypes.json` and the fitted mapping to
    /// `<model_dir>/similarity_mapping.json` (kSimilarityMappingFile); without a fitted mapping an earlier mapping
    /// file is removed, so a folder never pairs a new bank with an old mapping. \throws InputError naming the file.
    void saveTrainingSetPrototypes(const TrainingSetPrototypes &prototypes, const std::string &model_dir);
}  // namespace trav::online
