#pragma once
/// \file
/// \brief Training (method paper, section III-C and Implementation Details): Adam with polynomial decay on
/// L = L_contrast + lambda (L_cluster + L_unlabel) (eq. 12) over the training 60 % of BEV folders.
///
/// The output folder holds, when done: the model (model.yaml + weights.pt, ModelFiles.h), `training.yaml`
/// (the config), `losses.csv` (one row per step: epoch, step, lambda, l_contrast, l_cluster, l_unlabel,
/// loss, lr), `loss_curve.png`, and `checkpoint/` (model, optimizer.pt, state.yaml: the last finished
/// epoch). A resumed run continues after the checkpoint's epoch with the same config (the queues and
/// prototypes are rebuilt, they are not saved). A NaN / inf loss stops the run: the last good checkpoint is
/// kept and the result says why.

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

    private:
        struct State;
        TrainingConfig config_;
        std::vector<std::string> data_dirs_;
        std::string out_dir_;
        std::string device_;
        std::vector<std::size_t> train_frames_;
        std::vector<std::size_t> test_frames_;
    };
}  // namespace trav::learning
