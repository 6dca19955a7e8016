// trav eval: score a prediction folder against a drive's ground truth (AUROC, AP, F1 at tau*, coverage),
// write metrics.json, curves.csv and curves.png.
#include "../app/CliSupport.h"
#include "Commands.h"
#include "trav/io/StagedFolder.h"

#include "trav/core/Error.h"
#ifdef TRAV_HAVE_PERCEPTION
#include "trav/dataset/BevDataset.h"
#include "trav/drive/Drive.h"
#endif
#include "trav/eval/DriveEvaluation.h"
#include "trav/eval/EvaluationReport.h"
#include "trav/eval/Reliability.h"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <optional>

namespace trav::app
{
    namespace
    {
        struct EvalOptions
        {
            std::string drive;
            std::string prediction;
            std::string out;  // empty: <prediction>/eval
            std::string method;
        };

        std::string cell(double value, int digits = 4)
        {
            if (!std::isfinite(value))
                return "n/a";
            char text[64];
            std::snprintf(text, sizeof text, "%.*f", digits, value);
            return text;
        }

        void printTable(const eval::DriveEvaluation &evaluation, const std::string &out)
        {
            const eval::BinaryMetrics &m = evaluation.metrics;
            const eval::OperatingPoint &best = m.best_f1;
            std::cout << "method     " << (evaluation.method.empty() ? std::string("(unnamed)") : evaluation.method) << "\n"
                      << "drive      " << (evaluation.drive_name.empty() ? evaluation.drive_folder : evaluation.drive_name)
                      << "\n"
                      << "AUROC      " << cell(m.auroc) << "\n"
                      << "AP         " << cell(m.average_precision) << "\n"
                      << "tau*       " << cell(best.threshold) << "  (traversable when p >= tau*)\n"
                      << "F1         " << cell(best.f1) << "\n"
                      << "precision  " << cell(best.precision) << "\n"
                      << "recall     " << cell(best.recall) << "\n"
                      << "FPR        " << cell(best.fpr) << "\n"
                      << "FNR        " << cell(best.fnr) << "\n"
                      << "coverage   " << cell(evaluation.coverage) << "  (" << evaluation.scored_cells << " of "
                      << evaluation.labelled_cells << " labelled cells)\n"
                      << "frames     " << evaluation.frames_scored << " scored, " << evaluation.frames_missing
                      << " without prediction, " << evaluation.frames_without_gt << " without gt, of "
                      << evaluation.frames_in_drive << "\n"
                      << "ECE        " << cell(eval::reliabilityOf(evaluation.histogram).expected_calibration_error)
                      << "  (expected calibration error of T, 10 bins: reliability.png)\n";
            for (const std::string &note : m.notes())
                std::cout << "note       " << note << "\n";
            std::cout << "wrote      " << out << "/{metrics.json,curves.csv,curves.png,reliability.png}\n";
        }

        int runEval(const EvalOptions &cli)
        {
            eval::DriveScoringOptions options;
            options.method = cli.method;
            throwIfInvalid(options, "trav eval");
#ifdef TRAV_HAVE_PERCEPTION
            // A drive without gt/ but with per-point labels (RELLIS-3D) is scored against those labels rasterised
            // to the BEV, exactly as `trav bev` scores its labels against them.
            std::optional<drive::Drive> drive;
            if (eval::truthIsPointLabelsOnly(cli.drive))
            {
                drive.emplace(drive::Drive::open(cli.drive));
                options.ground_truth = [&drive](const std::string &stem) {
                    for (const drive::Frame &frame : drive->frames())
                        if (frame.stem == stem)
                            return dataset::pointLabelTruth(*drive, frame);
                    return cv::Mat();
                };
            }
#endif
            requireCompletePredictions(cli.prediction, "--pred");
            const std::string out =
                cli.out.empty() ? (std::filesystem::path(cli.prediction) / "eval").string() : cli.out;
            std::optional<ProgressBar> bar;
            const eval::DriveEvaluation evaluation =
                eval::scoreDrive(cli.drive, cli.prediction, options, [&](std::size_t /*done*/, std::size_t total) {
                    if (!bar)
                        bar.emplace("eval frames", total);
                    bar->advance();
                });
            if (bar)
                bar->finish();
            // All or nothing: the scores appear together or not at all; the default folder (<pred>/eval) is trav's
            // own and replaced by a new evaluation, an explicit --out must be new or empty.
            io::StagedFolder staged(out, /*replace_existing=*/cli.out.empty());
            eval::writeEvaluation(evaluation, staged.path());
            staged.commit();
            printTable(evaluation, out);
            return kExitSuccess;
        }
    }  // namespace

    void addEvalCommand(CLI::App &app, CommandRunner &run)
    {
        auto options = std::make_shared<EvalOptions>();
        CLI::App *command = app.add_subcommand(
            "eval", "score a prediction folder against a drive's gt/ (AUROC, AP, F1 at tau*, coverage)");
        command->add_option("--drive", options->drive, "drive folder (trav-drive/1, with gt/ or per-point labels)")->required();
        command->add_option("--pred", options->prediction, "prediction folder (traversability/<stem>.png, run.json)")
            ->required();
        command->add_option("--out", options->out, "output folder (default: <pred>/eval)");
        command->add_option("--method", options->method, "method name to report (default: run.json's method)");
        command->callback([options, &run] { run = [options] { return runEval(*options); }; });
    }
}  // namespace trav::app
