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

#include "trav/learning/TrainingConfig.h"

#include <cstdint>
#include <functional>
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
        std::string model_dir;    ///< where the model is (the output folder; empty when diverged)
        /// \brief The best validation AUROC, and the saved model's epoch (1-based): the latest within 1e-4 of the
        /// best. NaN and 0 without validation.
        double best_validation_auroc = 0;
        int best_epoch = 0;
        bool stopped_early = false;  ///< early_stopping_patience epochs brought no gain: stopped before `epochs`
    };

    /// \brief One training run.
    class Trainer
    {
    public:
        /// \param device "cpu", "cuda", "cuda:N". \throws InputError for a bad config or device, or data folders
        /// that do not read (BevDataset), or fewer than one training frame.
        Trainer(const TrainingConfig &config, const std::vector<std::string> &data_dirs, std::string out_dir,
                const std::string &device = "cpu");

        /// \brief Trains; with `resume`, continues from out_dir/checkpoint (\throws InputError when it is
        /// missing or of another config). Progress goes to `progress` after every step.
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
        std::vector<std::size_t> train_frames_;
        std::vector<std::size_t> validation_frames_;
        std::vector<std::size_t> test_frames_;
    };
    /// \brief Throws InputError naming the file unless `out_dir` holds a checkpoint to resume and the
    /// training.yaml of the run that made it equals `config` (a resume continues the same run; the message
    /// names the first setting that differs).
    void requireResumable(const std::string &out_dir, const TrainingConfig &config);
}  // namespace trav::learning
