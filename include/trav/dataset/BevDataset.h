#pragma once
/// \file
/// \brief A drive as a training dataset: per frame the BEV (section III-A of the method paper) and its
/// self-supervised labels (section III-B), written as files the learning module reads, and how precise the
/// labels are wherever the drive has ground truth.
///
/// Layout of a dataset folder (the contract with trav::learning; docs/ARCHITECTURE.md):
/// - `bev_rgb/<stem>.png`, `bev_geom/<stem>.png`: trav::bev::writeBevFrame() (BevFiles.h).
/// - `labels/<stem>.png`: 8-bit, 255 traversable, 0 non-traversable, 128 unlabelled (standard BEV).
/// - `index.csv`: header `stem,stamp,has_pose,observed_cells,traversable_cells,non_traversable_cells,
///   conflicting_cells`, one row per frame in time order; `stamp` [s] exactly as frames.csv writes it.
/// - `dataset.json`: `format` (kDatasetFormat), the drive, the BEV geometry, the truth source and the label
///   precision / recall against it, the frame count and per-stage timings.

#include "trav/bev/BevImage.h"
#include "trav/bev/BevOptions.h"
#include "trav/drive/Drive.h"
#include "trav/labels/LabelGenerator.h"
#include "trav/labels/LabelPrecision.h"

#include <opencv2/core.hpp>

#include <cstddef>
#include <functional>
#include <map>
#include <string>
#include <vector>

namespace trav::dataset
{
    constexpr const char *kDatasetFormat = "trav-bev-dataset/1";  ///< dataset.json's `format`

    /// \brief Everything buildDataset() does, with the defaults of the standard BEV.
    struct DatasetOptions
    {
        bev::BevOptions bev;
        labels::LabelGeneratorOptions labels;
        /// \brief How per-point labels (RELLIS-3D) become per-cell truth, for drives without gt/.
        labels::PointTruthOptions point_truth;
        /// \brief Remove an earlier dataset's files (bev_rgb/, bev_geom/, labels/, index.csv, dataset.json,
        /// and the preview.png `trav bev` adds) from the output folder first. Off: the folder must be empty or absent.
        bool overwrite = false;
        /// \brief Empty when valid, else what is wrong, naming the option (e.g. "bev.resolution: ...").
        std::string validate() const;
    };

    /// \brief Where a drive's ground truth for the labels comes from.
    enum class TruthSource
    {
        None,         ///< the drive has neither gt/ nor point labels: precision is not measured
        BevImages,    ///< gt/<stem>.png (simulated drives)
        PointLabels   ///< per-point class labels mapped to cells (labels::groundTruthFromPointLabels)
    };
    /// \brief "none", "gt", "point_labels".
    const char *toString(TruthSource source);

    /// \brief What one frame gave.
    struct DatasetFrame
    {
        std::string stem;
        std::string stamp_text;  ///< [s], exactly as frames.csv writes it
        bool has_pose = false;
        bool has_colour = false;
        std::size_t observed_cells = 0;
        std::size_t traversable_cells = 0;
        std::size_t non_traversable_cells = 0;
        std::size_t conflicting_cells = 0;
        bool scored = false;           ///< ground truth was available for this frame
        labels::LabelScores scores;    ///< the labels against it (when scored)
        double bev_ms = 0.0;           ///< colouring + fusion + rasterisation [ms]
        double labels_ms = 0.0;        ///< wheel tracks + obstacle detection [ms]
    };

    /// \brief What buildDataset() wrote.
    struct DatasetSummary
    {
        std::string drive_folder;
        std::string out_folder;
        TruthSource truth = TruthSource::None;
        std::vector<DatasetFrame> frames;
        labels::LabelScores total;  ///< summed over the scored frames
    };

    /// \brief One frame's products in memory, handed to a FrameObserver (e.g. to draw previews).
    struct FrameProducts
    {
        const drive::Frame &frame;
        const std::map<std::string, cv::Mat> &camera_images;  ///< camera name -> CV_8UC3 BGR image
        const bev::BevImage &bev;
        const labels::FrameLabels &labels;
        const cv::Mat &truth;  ///< CV_8UC1 255 / 0 / 128, or empty when the drive has none
        const DatasetFrame &record;
    };
    /// \brief Called after each frame with its index (0-based), the frame count and its products.
    using FrameObserver = std::function<void(std::size_t index, std::size_t count, const FrameProducts &products)>;

    /// \brief \throws InputError naming `folder` when it holds anything but a dataset's files and folders
    /// (what `options.overwrite` may replace); nothing when it is absent or empty.
    void requireOnlyDatasetEntries(const std::string &folder);

    /// \brief Builds the BEV and the labels of every frame of `drive`, in time order, and writes the
    /// dataset into `out_folder` (layout above). Each file is written atomically; index.csv and
    /// dataset.json are written last, so a folder with dataset.json is complete.
    /// \throws InputError for invalid options, an output folder that is not empty (unless
    /// options.overwrite), or a frame file that is missing or corrupt (naming it).
    DatasetSummary buildDataset(const drive::Drive &drive, const std::string &out_folder,
                                const DatasetOptions &options = {}, const FrameObserver &observer = {});

    /// \brief The ground truth of one frame from the drive's per-point labels, as buildDataset() scores its labels
    /// against it: the frame's sweep in the vehicle frame, each point's class mapped to traversable / not
    /// (options.point_truth), rasterised to the options' BEV grid (labels::groundTruthFromPointLabels). CV_8UC1 255 /
    /// 0 / 128. \throws InputError when the drive has no point labels, or a file of the frame is missing or corrupt.
    cv::Mat pointLabelTruth(const drive::Drive &drive, const drive::Frame &frame, const DatasetOptions &options = {});

    /// \brief A row of index.csv, as readIndex() gives it back.
    struct IndexRow
    {
        std::string stem;
        std::string stamp_text;  ///< [s]
        bool has_pose = false;
    };
    /// \brief Reads `<folder>/index.csv` (columns found by header name; `stem` and `stamp` required).
    /// \throws InputError naming the file and line when it is missing or malformed.
    std::vector<IndexRow> readIndex(const std::string &folder);
}  // namespace trav::dataset
