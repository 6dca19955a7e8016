#include "trav/eval/DriveEvaluation.h"

#include "EvalFiles.h"

#include "trav/core/Error.h"
#include "trav/core/InputLimits.h"

#include <nlohmann/json.hpp>

#include <filesystem>
#include <fstream>
#include <limits>
#include <set>

namespace trav::eval
{
    namespace
    {
        namespace fs = std::filesystem;

        struct RunInfo
        {
            std::string method;
            std::string drive;
        };

        std::string optionalString(const nlohmann::json &run, const std::string &field, const std::string &path)
        {
            if (!run.contains(field))
                return {};
            if (!run[field].is_string())
                throw InputError("'" + path + "': field '" + field + "' must be a string");
            return run[field].get<std::string>();
        }

        RunInfo readRunInfo(const std::string &prediction_folder)
        {
            const std::string path = (fs::path(prediction_folder) / "run.json").string();
            std::error_code error;
            if (!fs::exists(path, error))
                return {};
            requireRegularFile(path, path);
            std::ifstream in(path);
            nlohmann::json run;
            try
            {
                in >> run;
            }
            catch (const nlohmann::json::exception &e)
            {
                throw InputError("'" + path + "': not valid JSON: " + e.what());
            }
            if (!run.is_object())
                throw InputError("'" + path + "': not a JSON object");
            return RunInfo{optionalString(run, "method", path), optionalString(run, "drive", path)};
        }

        /// The stems of `folder/*.png`, skipping hidden files (e.g. temporaries of atomic writes).
        std::set<std::string> predictionStems(const std::string &folder)
        {
            std::set<std::string> stems;
            std::error_code error;
            for (const fs::directory_entry &entry : fs::directory_iterator(folder, error))
            {
                const fs::path name = entry.path().filename();
                if (name.string().empty() || name.string().front() == '.' || name.extension() != ".png")
                    continue;
                stems.insert(name.stem().string());
            }
            if (error)
                throw InputError("prediction folder '" + folder + "': cannot be listed: " + error.message());
            return stems;
        }
    }  // namespace

    std::string DriveScoringOptions::validate() const
    {
        if (bev_cells < 0)
            return "bev_cells must be >= 0 (0 = any size), got " + std::to_string(bev_cells);
        return {};
    }

    bool truthIsPointLabelsOnly(const std::string &drive_folder)
    {
        const detail::DriveLayout layout = detail::readDriveLayout(drive_folder);
        return layout.declares_point_labels && !layout.declares_gt;
    }

    DriveEvaluation scoreDrive(const std::string &drive_folder, const std::string &prediction_folder,
                               const DriveScoringOptions &options, const FrameProgress &progress)
    {
        throwIfInvalid(options, "drive scoring options");
        std::error_code error;
        if (!fs::is_directory(drive_folder, error))
            throw InputError("drive folder '" + drive_folder + "': not a folder");
        if (!fs::is_directory(prediction_folder, error))
            throw InputError("prediction folder '" + prediction_folder + "': not a folder");
        const std::string traversability = (fs::path(prediction_folder) / "traversability").string();
        if (!fs::is_directory(traversability, error))
            throw InputError("prediction folder '" + prediction_folder + "': has no traversability/ folder ('" +
                             traversability + "')");

        const detail::DriveLayout layout = detail::readDriveLayout(drive_folder);
        const std::string frames_path = (fs::path(drive_folder) / layout.frames_file).string();
        const std::vector<detail::FrameRow> frames = detail::readFrameStems(frames_path);
        const RunInfo run = readRunInfo(prediction_folder);
        const std::set<std::string> predicted = predictionStems(traversability);

        std::set<std::string> drive_stems;
        for (const detail::FrameRow &frame : frames)
            drive_stems.insert(frame.stem);
        for (const std::string &stem : predicted)
            if (drive_stems.count(stem) == 0)
                throw InputError("prediction '" + (fs::path(traversability) / (stem + ".png")).string() +
                                 "': no frame of the drive has stem '" + stem + "' (see '" + frames_path + "')");
        if (predicted.empty())
            throw InputError("prediction folder '" + traversability + "': contains no <stem>.png prediction");

        DriveEvaluation evaluation;
        evaluation.drive_folder = drive_folder;
        evaluation.drive_name = layout.name;
        evaluation.prediction_folder = prediction_folder;
        evaluation.method = options.method.empty() ? run.method : options.method;
        evaluation.run_drive = run.drive;
        evaluation.frames_in_drive = frames.size();

        const fs::path gt_folder = fs::path(drive_folder) / layout.gt_folder;
        for (std::size_t i = 0; i < frames.size(); ++i)
        {
            const std::string &stem = frames[i].stem;
            const std::string prediction_path = (fs::path(traversability) / (stem + ".png")).string();
            const bool has_prediction = predicted.count(stem) > 0;
            cv::Mat given_gt;
            if (options.ground_truth)
                given_gt = options.ground_truth(stem);
            const std::string gt_path = options.ground_truth
                                            ? "of frame '" + stem + "' (from the drive's point labels)"
                                            : (gt_folder / (stem + ".png")).string();
            const bool has_gt = options.ground_truth ? !given_gt.empty() : fs::exists(gt_path, error);
            if (!has_gt)
            {
                if (has_prediction)
                    throw InputError("ground truth '" + gt_path + "': file does not exist (needed to score '" +
                                     prediction_path + "')");
                ++evaluation.frames_without_gt;
            }
            else
            {
                if (options.ground_truth && (given_gt.type() != CV_8UC1 ||
                                             (options.bev_cells > 0 && (given_gt.rows != options.bev_cells ||
                                                                        given_gt.cols != options.bev_cells))))
                    throw InputError("ground truth " + gt_path + ": not an 8-bit single-channel image of " +
                                     std::to_string(options.bev_cells) + " x " + std::to_string(options.bev_cells) +
                                     " cells");
                const cv::Mat gt = options.ground_truth ? given_gt : readGroundTruthPng(gt_path, options.bev_cells);
                if (!has_prediction)
                {
                    ++evaluation.frames_missing;
                    evaluation.labelled_cells += static_cast<std::uint64_t>(cv::countNonZero(gt != kGtUnknown));
                }
                else
                {
                    const cv::Mat codes = readPredictionCodes(prediction_path, options.bev_cells);
                    if (codes.size() != gt.size())
                        throw InputError("prediction '" + prediction_path + "': is " + std::to_string(codes.cols) +
                                         " x " + std::to_string(codes.rows) + " cells but its ground truth '" +
                                         gt_path + "' is " + std::to_string(gt.cols) + " x " +
                                         std::to_string(gt.rows));
                    const ScoreHistogram::FrameCounts counts = evaluation.histogram.addFrame(gt, codes);
                    evaluation.labelled_cells += counts.labelled;
                    evaluation.scored_cells += counts.scored;
                    ++evaluation.frames_scored;
                }
            }
            if (progress)
                progress(i + 1, frames.size());
        }
        evaluation.metrics = evaluation.histogram.metrics();
        evaluation.coverage = evaluation.labelled_cells == 0
                                  ? std::numeric_limits<double>::quiet_NaN()
                                  : static_cast<double>(evaluation.scored_cells) /
                                        static_cast<double>(evaluation.labelled_cells);
        return evaluation;
    }
}  // namespace trav::eval
