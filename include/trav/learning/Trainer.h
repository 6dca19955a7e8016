#pragma once
/// \file
/// \brief Training (method paper, section III-C and Implementation Details): Adam with polynomial decay on
/// L = L_contrast + lambda (L_cluster + L_unlabel) (eq. 12) over the training 60 % of BEV folders.
///
/// The output folder holds, when done: the model (model.yaml + weights.pt, ModelFiles.h), `training.yaml`
/// (the config), `losses.csv` (one row per step: epoch, step, lambda, l_contrast, l_cluster, l_unlabel,
/// loss, lr, val_auroc -- the last only on an epoch's last row, when the config validates), `loss_curve.png`
/// (the loss terms, and below them the validation AUROC per epoch), and `checkpoint/` (model, optimizer.pt,
/// state.yaml: the last finished epoch and the best validation so far; `best/`: the best epoch's model). A
/// resumed run continues after the checkpoint's epoch with the same config (the queues and prototypes are
/// rebuilt, they are not saved). A NaN / inf loss stops the run: the last good checkpoint is kept and the
/// result says why.
///
/// Validation (TrainingConfig::validation_fraction > 0): after every epoch, the held-out end of each training
/// folder is scored by the similarity to the traversable prototypes of that moment against its own
/// self-supervised labels (ValidationScore.h; never ground truth, never test frames). The saved model is then
/// the best epoch's among those after eq. 12's warm-up, and with early_stopping_patience the run ends once that
/// many epochs brought no gain.
///
/// Data-parallel (a TrainingGroup of W ranks, DistributedTraining.h): `batch_size` is per rank, a step trains a
/// global batch of W * batch_size frames, an epoch has ceil(frames / (W * batch_size)) steps (the frame order
/// padded to a multiple of W, as PyTorch's DistributedSampler does), every rank runs the same steps on its own
/// shard of each global batch, and rank 0 alone reads a checkpoint to resume, validates, and writes the output
/// folder; the other ranks write nothing. Only the prototype methods (trav, jung-mask-contrast) train this way.

#include "trav/learning/DistributedTraining.h"
#include "trav/learning/TrainingConfig.h"

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace trav::learning
{
    /// \brief What the progress callback sees after each step.
    struct TrainingProgress
    {
        int epoch = 0;             ///< 0-based
        int epochs = 0;
        std::int64_t step = 0;     ///< steps done, over the whole run (1-based after the first)
        std::int64_t steps = 0;    ///< steps of the whole run
        double lambda = 0;         ///< eq. 12's weight this epoch
        double l_contrast = 0;     ///< eq. 5
        double l_cluster = 0;      ///< eq. 8 (0 before the first prototypes)
        double l_unlabel = 0;      ///< eq. 11 (0 before the first prototypes)
        double loss = 0;           ///< eq. 12
        double learning_rate = 0;
        double bevs_per_second = 0;  ///< training throughput of this run so far
        double eta_s = 0;            ///< estimated time left [s]
        /// \brief The latest epoch's validation AUROC (NaN before the first validation or without validation).
        double validation_auroc = 0;
        int rank = 0;  ///< the rank reporting (0 without a distributed job; only rank 0 should draw progress)
    };
    using ProgressCallback = std::function<void(const TrainingProgress &)>;

    /// \brief How a run ended.
    struct TrainingResult
    {
        bool diverged = false;    ///< a loss became NaN / inf: stopped, the last good checkpoint kept
        std::string message;      ///< what happened (for people)
        int epochs_done = 0;      ///< finished epochs, counting a resumed run's earlier ones
        std::int64_t steps = 0;
        double final_loss = 0;
        double seconds = 0;
        double bevs_per_second = 0;
        std::string model_dir;    ///< where the model is (the output folder; empty when diverged, and on ranks > 0)
        /// \brief The best validation AUROC, and the saved model's epoch (1-based): the latest within 1e-4 of the
        /// best. NaN and 0 without validation.
        double best_validation_auroc = 0;
        int best_epoch = 0;
        bool stopped_early = false;  ///< early_stopping_patience epochs brought no gain: stopped before `epochs`
        /// \brief FNV-1a of the last epoch's parameters and buffers (before the best epoch's are restored): equal
        /// on every rank of a job (the Trainer checks it and throws DistributedError otherwise).
        std::uint64_t weights_fingerprint = 0;
    };

    /// \brief One training run.
    class Trainer
    {
    public:
        /// \param device "cpu", "cuda", "cuda:N". \param group the ranks of a data-parallel job (null: one
        /// process); `out_dir` is used by its rank 0 only. \throws InputError for a bad config or device, or data
        /// folders that do not read (BevDataset), or fewer than one training frame, or a group with a method that
        /// does not train data-parallel.
        Trainer(const TrainingConfig &config, const std::vector<std::string> &data_dirs, std::string out_dir,
                const std::string &device = "cpu", std::shared_ptr<TrainingGroup> group = nullptr);

        /// \brief Trains; with `resume`, continues from out_dir/checkpoint (\throws InputError when it is
        /// missing or of another config). Progress goes to `progress` after every step (rank 0's only).
        /// \throws DistributedError when a peer of a data-parallel job fails.
        TrainingResult run(bool resume, const ProgressCallback &progress = {});

        /// \brief Frame indices of the held-out part (for evaluation).
        const std::vector<std::size_t> &testFrames() const;
        /// \brief Frame indices held out of the training part to validate on (empty without validation).
        const std::vector<std::size_t> &validationFrames() const;

    private:
        struct State;
        TrainingConfig config_;
        std::vector<std::string> data_dirs_;
        std::string out_dir_;
        std::string device_;
        std::shared_ptr<TrainingGroup> group_;
        std::vector<std::size_t> train_frames_;
        std::vector<std::size_t> validation_frames_;
        std::vector<std::size_t> test_frames_;
    };
    /// \brief Throws InputError naming the file unless `out_dir` holds a checkpoint to resume and the
    /// training.yaml of the run that made it equals `config` (a resume continues the same run; the message
    /// names the first setting that differs).
    void requireResumable(const std::string &out_dir, const TrainingConfig &config);
}  // namespace trav::learning
