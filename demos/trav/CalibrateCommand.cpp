// trav calibrate: fit the isotonic calibration of a run's traversability on a dataset's self-supervised
// labels (never on ground truth) and write calibration.json for `trav run --calibration`.
#include "../app/CliSupport.h"
#include "Commands.h"

#include "trav/core/Error.h"
#include "trav/io/ImageFile.h"
#include "trav/io/StagedFolder.h"
#include "trav/eval/Calibration.h"
#include "trav/eval/PredictionImage.h"
#include "trav/eval/Reliability.h"
#include "trav/io/AtomicFile.h"

#include <opencv2/imgcodecs.hpp>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

namespace trav::app
{
    namespace
    {
        namespace fs = std::filesystem;

        struct CalibrateOptions
        {
            std::string data;        // trav bev --out: labels/<stem>.png
            std::string prediction;  // trav run --out: traversability/<stem>.png
            std::string out;         // empty: <prediction>/calibration.json
        };

        int runCalibrate(const CalibrateOptions &cli)
        {
            io::requireCompleteFolder(cli.data, "--data");
            requireCompletePredictions(cli.prediction, "--pred");
            const fs::path labels_dir = fs::path(cli.data) / "labels";
            const fs::path prediction_dir = fs::path(cli.prediction) / "traversability";
            for (const fs::path &dir : {labels_dir, prediction_dir})
                if (!fs::is_directory(dir))
                    throw InputError(dir.string() + ": no such folder");
            std::vector<std::string> stems;
            for (const fs::directory_entry &entry : fs::directory_iterator(labels_dir))
                if (entry.path().extension() == ".png" && fs::exists(prediction_dir / entry.path().filename()))
                    stems.push_back(entry.path().stem().string());
            std::sort(stems.begin(), stems.end());
            if (stems.empty())
                throw InputError(cli.prediction + ": no traversability/<stem>.png matches a label of " + labels_dir.string());

            // Every frame of a dataset has the same BEV size: the first label gives it (the readers check the rest).
            const std::string first_label = (labels_dir / (stems.front() + ".png")).string();
            const cv::Mat probe = io::readImage(first_label, cv::IMREAD_UNCHANGED, first_label);
            const int cells = probe.rows;

            eval::ScoreHistogram labelled;
            ProgressBar bar("calibration frames", stems.size());
            for (const std::string &stem : stems)
            {
                labelled.addFrame(eval::readGroundTruthPng((labels_dir / (stem + ".png")).string(), cells),
                                  eval::readPredictionCodes((prediction_dir / (stem + ".png")).string(), cells));
                bar.advance();
            }
            bar.finish();
            const eval::IsotonicCalibration calibration = eval::fitIsotonicCalibration(labelled);
            const std::string out = cli.out.empty() ? (fs::path(cli.prediction) / "calibration.json").string() : cli.out;
            io::writeTextFileAtomically(
                out, eval::calibrationJson(calibration, "self-supervised labels of " + cli.data + " (" +
                                                            std::to_string(stems.size()) + " frames)"));
            const double before = eval::reliabilityOf(labelled).expected_calibration_error;
            const double after =
                eval::reliabilityOf(eval::applyCalibration(calibration, labelled)).expected_calibration_error;
            std::printf("trav calibrate: %zu frames, %llu traversable and %llu non-traversable labelled cells\n",
                        stems.size(), static_cast<unsigned long long>(calibration.positives),
                        static_cast<unsigned long long>(calibration.negatives));
            std::printf("  ECE on the labels: %.4f before, %.4f after; wrote %s (trav run --calibration %s)\n", before,
                        after, out.c_str(), out.c_str());
            return kExitSuccess;
        }
    }  // namespace

    void addCalibrateCommand(CLI::App &app, CommandRunner &run)
    {
        auto options = std::make_shared<CalibrateOptions>();
        CLI::App *command = app.add_subcommand(
            "calibrate", "fit T's isotonic calibration on a dataset's self-supervised labels (never ground truth)");
        command->add_option("--data", options->data, "dataset folder (trav bev --out: labels/<stem>.png)")->required();
        command->add_option("--pred", options->prediction, "prediction folder (trav run --out: traversability/)")
            ->required();
        command->add_option("--out", options->out, "calibration file to write (default: <pred>/calibration.json)");
        command->callback([options, &run] { run = [options] { return runCalibrate(*options); }; });
    }
}  // namespace trav::app
