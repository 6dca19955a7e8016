#pragma once
/// \file
/// \brief Scoring a prediction folder against a drive's ground truth (the evaluator of
/// docs/DRIVE_FORMAT.md, "Predictions").

#include "trav/eval/BinaryMetrics.h"
#include "trav/eval/PredictionImage.h"
#include "trav/eval/ScoreHistogram.h"

#include <opencv2/core/mat.hpp>

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

namespace trav::eval
{
    /// \brief How scoreDrive() reads its inputs.
    struct DriveScoringOptions
    {
        /// \brief Rows and columns every gt and prediction image must have; 0 accepts any size as long as
        /// a frame's gt and prediction agree.
        int bev_cells = kStandardBevCells;
        /// \brief Method name to report; empty = `method` of the prediction's run.json (if any).
        std::string method;
        /// \brief When set, a frame's ground truth comes from here (by stem; CV_8UC1 255 traversable, 0 not, 128
        /// unknown; an empty Mat: none for that frame) instead of `<gt folder>/<stem>.png`: for
        /// drives whose truth is per-point labels (RELLIS-3D), rasterised by the caller (dataset::pointLabelTruth).
        std::function<cv::Mat(const std::string &stem)> ground_truth;

        /// \brief Empty when valid, else what is wrong.
        std::string validate() const;
    };

    /// \brief The result of scoreDrive(): scores, counts and where they came from.
    struct DriveEvaluation
    {
        std::string drive_folder;       ///< the drive folder as given
        std::string drive_name;         ///< `name` of drive.yaml (empty if absent)
        std::string prediction_folder;  ///< the prediction folder as given
        std::string method;             ///< options.method, else run.json's `method`, else empty
        std::string run_drive;          ///< run.json's `drive` (empty if absent)

        ScoreHistogram histogram;  ///< every scored cell
        BinaryMetrics metrics;     ///< histogram.metrics()

        std::uint64_t labelled_cells = 0;  ///< cells with gt 0 or 255 in frames with gt (scored or not)
        std::uint64_t scored_cells = 0;    ///< of these, cells with a prediction != 255
        double coverage = 0.0;             ///< scored_cells / labelled_cells (NaN when 0 labelled)

        std::size_t frames_in_drive = 0;     ///< rows of frames.csv
        std::size_t frames_scored = 0;       ///< frames with gt and a prediction
        std::size_t frames_missing = 0;      ///< frames with gt but no prediction (their cells count unscored)
        std::size_t frames_without_gt = 0;   ///< frames with neither gt nor prediction (skipped)
    };

    /// \brief Whether the drive's truth is per-point labels only (drive.yaml declares `point_labels` and no `gt`,
    /// as RELLIS-3D): scoreDrive() then needs DriveScoringOptions::ground_truth. \throws InputError for a
    /// malformed drive.yaml.
    bool truthIsPointLabelsOnly(const std::string &drive_folder);

    /// \brief Called after each frame of the drive: (frames done, frames in the drive).
    using FrameProgress = std::function<void(std::size_t done, std::size_t total)>;

    /// \brief Scores `prediction_folder` (a run's output: `traversability/<stem>.png`, optional
    /// `run.json`) against the drive `drive_folder`.
    ///
    /// The frames are the rows of the drive's frames file (`frames` of drive.yaml, default `frames.csv`;
    /// stem = the `lidar` file name without extension), the ground truth `<gt folder>/<stem>.png` (`gt.folder`
    /// of drive.yaml, default `gt`). Per frame: with gt and prediction, every cell with gt 0 / 255 is
    /// labelled and those whose prediction is not 255 are scored (score = code / 254, positive =
    /// traversable); with gt but no prediction, its labelled cells count against coverage
    /// (`frames_missing`); with neither, the frame is skipped (`frames_without_gt`).
    /// \throws InputError naming the file: no frames file, no `traversability/` folder, a prediction
    /// without gt, a prediction whose stem is no frame of the drive, no prediction at all, a wrong image
    /// type / size / gt value, a malformed run.json or drive.yaml.
    DriveEvaluation scoreDrive(const std::string &drive_folder, const std::string &prediction_folder,
                               const DriveScoringOptions &options = {}, const FrameProgress &progress = {});
}  // namespace trav::eval
