#pragma once
/// \file
/// \brief `trav reproduce`: the method paper's evidence (section IV) on the project's own simulated drives, by one
/// command: Table I (three methods x four scenarios x AUROC, AP, F1, precision, recall, FPR, FNR), Table II (the
/// loss ablation and fixed vs adaptive prototypes, trained on offroad-summer and tested on offroad-winter), the
/// qualitative figure (per scenario: BEV, ground truth, Schmid, Jung, ours), written to `out/report.md` with the
/// commands, configs and library versions that made it.
///
/// Training and testing use different worlds: every scenario is simulated with `train_seed` (training) and
/// `test_seed` (testing); nothing is tuned on the test drives. Methods, all on the same BEV input:
/// - ours: `trav train` (eq. 5-12) then `trav run` with adaptive prototypes started from the training set's
///   bank, sure LiDAR obstacles overriding T (the deployed pipeline); a second row without that override
///   (the network and the prototypes alone);
/// - Schmid et al. 2022 (autoencoder) and Jung et al. 2024 (V-STRONG, SLIC masks for SAM): `trav train` with
///   training.method, then `trav predict` (offline).
/// Every prediction folder is scored by eval::scoreDrive against the test drive's gt/ (as `trav eval`).

#include "trav/sim/Scenario.h"

#include <functional>
#include <string>
#include <vector>

namespace trav::app
{
    /// \brief What `trav reproduce` does.
    struct ReproductionOptions
    {
        std::string out;  ///< output folder (created; must be empty or absent)
        /// \brief Small drives and networks, same code path: minutes (CI); off: the full run (hours on 2 cores).
        bool quick = false;
        /// \brief The training config (YAML) of the full run for ours, both baselines and the ablations; empty:
        /// configs/cpu.yaml as built in. Its train_fraction is replaced by 0.9 (the test drives are other
        /// worlds, so nearly every training frame trains). Not with `quick`, which has its own tiny one.
        std::string config;
        std::vector<sim::Scenario> scenarios = {sim::Scenario::Paved, sim::Scenario::MountainRoad,
                                                sim::Scenario::OffroadSummer, sim::Scenario::OffroadWinter};
        unsigned train_seed = 1;   ///< the training worlds
        unsigned test_seed = 101;  ///< the test worlds (never trained or tuned on), != train_seed
        bool ablations = true;     ///< Table II (needs offroad-summer and offroad-winter in `scenarios`)
        std::string device = "cpu";
        int threads = 0;  ///< LibTorch CPU threads (0: its default), >= 0
        std::string validate() const;
    };

    /// \brief One scored row.
    struct ReproductionRow
    {
        std::string table;     ///< "I" or "II"
        std::string scenario;  ///< the test scenario
        std::string method;    ///< e.g. "ours (adaptive)", "Schmid et al. 2022", "L1+L3"
        double auroc = 0, ap = 0, f1 = 0, precision = 0, recall = 0, fpr = 0, fnr = 0, coverage = 0;
        std::string prediction;  ///< the prediction folder (under out/)
    };

    /// \brief What came out (also in out/report.json).
    struct ReproductionSummary
    {
        std::vector<ReproductionRow> rows;
        double seconds = 0.0;
    };

    /// \brief Called at the start of each step: (step, steps, what).
    using ReproductionProgress = std::function<void(int step, int steps, const std::string &what)>;

    /// \brief Runs everything (see the file comment) and writes out/report.md, out/report.json,
    /// out/qualitative.png, and beneath out/ the drives, BEV folders, configs, models and predictions.
    /// \throws InputError for bad options or an output folder that is not empty.
    ReproductionSummary runReproduction(const ReproductionOptions &options, const ReproductionProgress &progress = {});
}  // namespace trav::app
