#pragma once
/// \file
/// \brief Every setting of a training run (method paper, section III-C and Implementation Details), and
/// its YAML file (configs/paper.yaml, configs/cpu.yaml document each field).

#include "trav/learning/NetworkConfig.h"

#include <cstdint>
#include <string>
#include <vector>

namespace trav::learning
{
    /// \brief The losses of eq. 5-12 and their machinery.
    struct LossConfig
    {
        double tau = 0.05;  ///< temperature of eq. 5 and 7 (paper: 0.05), > 0
        /// \brief PSA perturbation sigma of eq. 10 (> 0 ... <= 10; not given in the paper; 0.1 is small
        /// against the unit features).
        double sigma = 0.1;
        /// \brief r of eq. 7: negative prototypes sampled from the other class per level (>= 1; not given in
        /// the paper; all of them when a level has fewer).
        int negative_prototypes = 32;
        /// \brief k of the M clusterings of eq. 6 (paper: 50, 100, 500), each >= 1, scaled down for small
        /// queues (scaledClusterCounts()).
        std::vector<int> cluster_counts = {50, 100, 500};
        /// \brief A level gets at most queue size / this prototypes (>= 1).
        int min_samples_per_prototype = 4;
        int queue_capacity = 8192;           ///< rows of Q_trav and of Q_untrav (>= 1)
        int kmeans_iterations = 20;          ///< Lloyd iterations per clustering (>= 1)
        int recluster_every_steps = 100;     ///< the prototypes are recomputed from the queues this often (>= 1)
        /// \brief At most this many pixels of each class (traversable, non-traversable, unlabelled) are
        /// sampled per batch (>= 2): bounds memory (eq. 5 is N x N).
        int pixels_per_class = 512;
        /// \brief E of lambda = min(1, epoch / E) (paper: 60 = the epochs); 0 = lambda 1 from the start.
        int warmup_epochs = 60;
        /// \brief The loss terms used, for the paper's Table II ablations (L1 = L_contrast, L2 = L_cluster,
        /// L3 = L_unlabel); at least one. Without L1, lambda is 1 from the start (its warm-up exists only to let
        /// L1 shape the features before the prototype terms weigh in).
        bool use_contrast = true;
        bool use_cluster = true;
        bool use_unlabel = true;
        /// \brief Weight (>= 0; 0 = off, the paper) of a colour-invariance term added to eq. 12: each frame is
        /// run a second time with the colour of a random box removed (R, G, B and "coloured" = 0 there, geometry
        /// kept), and the features of its cells that had colour must stay those of the full frame (1 - cosine to
        /// the full frame's features, which are not pulled towards them). rgb+geometry input only. Why: a
        /// forward camera colours a third of a live BEV while the wheels' prototypes always come from coloured
        /// cells, so without it the uncoloured two thirds score low whatever they are (docs/BENCHMARKS.md).
        double colour_invariance = 0.0;

        std::string validate() const;
    };

    /// \brief Augmentation that respects the BEV: flips and 90-degree turns move image and labels together
    /// (a turn only on square BEVs); colour jitter changes R, G, B only (coloured cells; geometry untouched).
    struct AugmentationConfig
    {
        bool flips = true;        ///< random left-right and up-down flips
        bool rotations = true;    ///< random turns by 0, 90, 180, 270 degrees
        double brightness = 0.2;  ///< RGB scaled by a factor in [1 - b, 1 + b], b in [0, 1)
        double contrast = 0.2;    ///< RGB spread about its mean scaled by [1 - c, 1 + c], c in [0, 1)
        /// \brief Chance, in [0, 1], that a sample loses the colour of a random box (each side 30-100 % of the
        /// BEV's): R, G, B and the "coloured" channel become 0 there, geometry stays. Only for rgb+geometry input.
        /// Why it might help: the wheel tracks are always coloured (the camera saw them before the wheels did) while
        /// the LiDAR sees obstacles all around, so the network may learn "no colour = not traversable", and a
        /// forward camera leaves most of a live BEV uncoloured. Measured (docs/BENCHMARKS.md, 2026-12-21): 0.5
        /// raised adaptive AUROC at dusk and night (+0.03/+0.04) and lowered it in daylight (-0.03), and lowered
        /// fixed by 0.016 on average over six unseen drives: off by default.
        double colour_dropout = 0.0;

        std::string validate() const;
    };

    /// \brief What is trained: the paper's method or one of the two baselines of its Table I, re-implemented on
    /// the same BEV input (as the paper did).
    enum class TrainingMethod
    {
        /// The method paper: eq. 5-12 on the self-supervised labels (wheel tracks + sure LiDAR obstacles).
        Trav,
        /// Schmid et al. 2022: an autoencoder (ReconstructionNet.h) trained to reconstruct only the traversed
        /// (wheel-labelled) pixels; traversability from the reconstruction error. Reads `network` (backbone,
        /// channels, base width, BEV size; feature_dim unused), `augmentation`, `training`, `baseline`.
        SchmidAutoencoder,
        /// Jung et al. 2024 (V-STRONG): contrastive learning (eq. 5's form) with positives = the region masks
        /// that the wheel tracks touch and negatives = the other observed regions (RegionMasks.h: SLIC
        /// superpixels stand in for SAM, which is not available here); LiDAR obstacles are not used. Needs
        /// loss.use_cluster = loss.use_unlabel = false.
        JungMaskContrast
    };

    /// \brief "trav" / "schmid-autoencoder" / "jung-mask-contrast".
    const char *toString(TrainingMethod method);
    /// \brief Parses toString(TrainingMethod). \throws InputError naming `what` and listing the choices.
    TrainingMethod parseTrainingMethod(const std::string &text, const std::string &what);

    /// \brief Settings of the baselines (TrainingMethod); the paper's method ignores them.
    struct BaselineConfig
    {
        /// \brief Jung: SLIC superpixel size [m] on the BEV (> 0; 2 m = 10 cells at 0.2 m).
        double region_size = 2.0;
        /// \brief Jung: SLIC compactness ("ruler", > 0): larger = more regular, less colour-driven regions.
        double region_ruler = 10.0;
        int region_iterations = 5;  ///< Jung: SLIC iterations (>= 1)
        /// \brief Schmid: traversed pixels per training frame whose errors define the error-to-traversability
        /// mapping (ReconstructionNet.h), >= 1.
        int error_samples_per_frame = 512;
        std::string validate() const;
    };

    /// \brief A training run.
    struct TrainingConfig
    {
        TrainingMethod method = TrainingMethod::Trav;  ///< YAML: training.method
        NetworkConfig network;
        LossConfig loss;
        AugmentationConfig augmentation;
        BaselineConfig baseline;
        int epochs = 60;                ///< paper: 60 (>= 1)
        int batch_size = 4;             ///< paper: 4 (>= 1)
        double learning_rate = 1e-4;    ///< Adam's initial rate (paper: 1e-4), > 0
        /// \brief Polynomial decay: lr = lr0 (1 - step / steps)^power (>= 0; 0 = constant).
        double poly_power = 0.9;
        double weight_decay = 0.0;      ///< Adam's L2 penalty (>= 0)
        double train_fraction = 0.6;    ///< the first 60 % of each folder's frames in time order train (0, 1)
        /// \brief The last part of each folder's training frames (in time order) held out to validate after
        /// every epoch, in [0, 0.9]; 0 = no validation. Validation AUROC = how well the similarity to the
        /// traversable prototypes separates those frames' own self-supervised labels (never ground truth).
        double validation_fraction = 0.0;
        /// \brief Validation frames scored per epoch at most (evenly spaced among them), >= 1.
        int validation_max_frames = 32;
        /// \brief Stop after this many epochs without a validation AUROC better than the best so far by more
        /// than 1e-4 (0 = never stop early). With validation the saved model is the latest epoch within 1e-4 of
        /// the best (a self-supervised validation often saturates at 1). Only epochs after eq. 12's warm-up
        /// (lambda = 1; or the last epoch) compete. Needs validation_fraction > 0.
        int early_stopping_patience = 0;
        std::uint64_t seed = 1;         ///< weights, shuffling, sampling and augmentation follow from it
        /// \brief Batches per epoch at most (0 = all training frames): bounds CPU runs.
        int max_steps_per_epoch = 0;
        int checkpoint_every_epochs = 1;  ///< >= 1; the last epoch always writes one
        int threads = 0;                  ///< intra-op CPU threads (0 = LibTorch's default)

        std::string validate() const;
    };

    /// \brief Reads a YAML config: sections `network`, `loss`, `augmentation`, `baseline`, `training` with the fields of
    /// the structs above (training: the TrainingConfig scalars); a missing field keeps its default.
    /// \throws InputError naming the file and field: unreadable / malformed YAML, an unknown section or
    /// field (typos are errors), a wrong value, or a config that does not validate.
    TrainingConfig loadTrainingConfig(const std::string &path);
    /// \brief The YAML of a config, readable by loadTrainingConfig() (written beside a trained model).
    std::string toYaml(const TrainingConfig &config);
}  // namespace trav::learning
