#pragma once
/// \file
/// \brief `trav predict`: a trained model over every frame of a BEV folder (`trav bev --out`), offline (no
/// online adaptation, no LiDAR override), writing predictions in the trav-drive/1 format so that `trav eval`
/// scores every method the same way. This is how the baselines of the paper's Table I are run:
/// - an autoencoder model (Schmid et al. 2022, format trav-autoencoder/1): T from the reconstruction error
///   (learning/ReconstructionNet.h);
/// - a feature model (trav-model/1: the paper's network or the V-STRONG baseline, Jung et al. 2024): T =
///   online::SimilarityMapping of the largest cosine similarity to `<model>/prototypes.json` (the training
///   set's prototypes that `trav train` writes; one, the mean trajectory feature, for V-STRONG).

#include <cstddef>
#include <functional>
#include <string>

namespace trav::app
{
    /// \brief What `trav predict` does.
    struct OfflinePredictionOptions
    {
        std::string data;    ///< BEV folder (`trav bev --out`)
        std::string model;   ///< model folder (`trav train --out`)
        std::string out;     ///< output folder (created; must be empty or absent)
        std::string method;  ///< run.json's `method`; empty: the model's (training.yaml's training.method)
        std::string device = "cpu";
        int threads = 0;  ///< LibTorch CPU threads (0: its default), >= 0
        /// \brief Similarity -> T of prototype models, as LiveRunOptions::similarity_mapping (empty: linear).
        std::string similarity_mapping;
        std::string validate() const;
    };

    /// \brief What came out.
    struct OfflinePredictionSummary
    {
        std::size_t frames = 0;
        std::string method;
        double ms_per_frame = 0.0;  ///< mean inference + scoring time
    };

    /// \brief Writes `out/traversability/<stem>.png` for every frame of `data` (observed cells of its BEV;
    /// 255 elsewhere) and `out/run.json` (last: `method`, `model`, `data`, `frames`, `ms_per_frame`).
    /// \throws InputError for bad options, a bad model or data (nothing written before they are checked).
    OfflinePredictionSummary predictOffline(const OfflinePredictionOptions &options,
                                            const std::function<void(std::size_t done, std::size_t total)> &progress = {});
}  // namespace trav::app
