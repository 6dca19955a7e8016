#include "trav/dataset/BevDataset.h"

#include "trav/bev/BevFiles.h"
#include "trav/bev/BevPipeline.h"
#include "trav/core/Error.h"
#include "trav/io/AtomicFile.h"
#include "trav/io/StagedFolder.h"
#include "trav/labels/LabelGrid.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <numeric>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

namespace trav::dataset
{
    namespace
    {
        namespace fs = std::filesystem;
        constexpr const char *kIndexHeader =
            "stem,stamp,has_pose,observed_cells,traversable_cells,non_traversable_cells,conflicting_cells";
        /// The files and folders a dataset consists of (what `overwrite` removes); preview.png is the CLI's.
        const char *const kDatasetEntries[] = {"bev_rgb",      "bev_geom",    "labels",           "index.csv",
                                               "dataset.json", "preview.png", io::kCompletionMarker};

        double millisecondsSince(std::chrono::steady_clock::time_point start)
        {
            return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
        }

        void prepareOutputFolder(const std::string &out_folder, bool overwrite)
        {
            std::error_code error;
            if (fs::exists(out_folder, error))
            {
                if (!fs::is_directory(out_folder, error))
                    throw InputError(out_folder + ": exists and is not a folder");
                if (overwrite)
                    for (const char *entry : kDatasetEntries)
                        fs::remove_all(fs::path(out_folder) / entry, error);
                if (!fs::is_empty(out_folder, error))
                    throw InputError(out_folder + ": output folder is not empty" +
                                     (overwrite ? " (it holds files that are not part of a dataset)"
                                                : " (choose another folder, or overwrite the dataset in it)"));
            }
            fs::create_directories(fs::path(out_folder) / "labels", error);
            if (error)
                throw InputError(out_folder + ": cannot create the output folder: " + error.message());
        }

        TruthSource truthSourceOf(const drive::DriveSpec &spec)
        {
            if (spec.gt)
                return TruthSource::BevImages;
            if (spec.point_labels)
                return TruthSource::PointLabels;
            return TruthSource::None;
        }

        std::map<std::string, cv::Mat> loadImages(const drive::Drive &drive, const drive::Frame &frame)
        {
            std::map<std::string, cv::Mat> images;
            for (const auto &[camera, file] : frame.camera_files)
                images.emplace(camera, drive.loadImage(frame, camera));
            return images;
        }

        std::vector<std::uint16_t> pointClassIds(const drive::Drive &drive, const drive::Frame &frame,
                                                 const drive::PointCloud &sweep)
        {
            std::vector<std::uint16_t> ids;
            for (const std::uint32_t label : drive::selectBySourceIndex(sweep, drive.loadPointLabels(frame)))
                ids.push_back(drive::classIdOf(label));
            return ids;
        }

        cv::Mat truthFromPointLabels(const drive::Drive &drive, const drive::Frame &frame, const drive::PointCloud &sweep,
                                     const std::vector<Eigen::Vector3f> &points_vehicle, const DatasetOptions &options,
                                     const labels::LabelGrid &grid)
        {
            return labels::groundTruthFromPointLabels(points_vehicle, pointClassIds(drive, frame, sweep),
                                                      *drive.spec().point_labels, options.point_truth, grid);
        }

        std::string indexText(const std::vector<DatasetFrame> &frames)
        {
            std::ostringstream text;
            text << kIndexHeader << "\n";
            for (const DatasetFrame &frame : frames)
                text << frame.stem << ',' << frame.stamp_text << ',' << (frame.has_pose ? 1 : 0) << ','
                     << frame.observed_cells << ',' << frame.traversable_cells << ',' << frame.non_traversable_cells
                     << ',' << frame.conflicting_cells << "\n";
            return text.str();
        }

        nlohmann::json classJson(const labels::ClassScore &score)
        {
            return {{"precision", score.precision()}, {"recall", score.recall()}, {"labelled", score.labelled},
                    {"correct", score.correct}, {"truth", score.truth}};
        }

        double median(std::vector<double> values)
        {
            if (values.empty())
                return 0.0;
            std::nth_element(values.begin(), values.begin() + values.size() / 2, values.end());
            return values[values.size() / 2];
        }

        std::string summaryJson(const DatasetSummary &summary, const DatasetOptions &options)
        {
            std::vector<double> bev_ms, labels_ms, coverage;
            std::size_t with_pose = 0, scored = 0;
            const double cells = static_cast<double>(options.bev.rows) * static_cast<double>(options.bev.cols);
            for (const DatasetFrame &frame : summary.frames)
            {
                coverage.push_back(static_cast<double>(frame.observed_cells) / cells);
                bev_ms.push_back(frame.bev_ms);
                labels_ms.push_back(frame.labels_ms);
                with_pose += frame.has_pose ? 1 : 0;
                scored += frame.scored ? 1 : 0;
            }
            nlohmann::json json = {
                {"format", kDatasetFormat},
                {"drive", summary.drive_folder},
                {"frames", summary.frames.size()},
                {"frames_with_pose", with_pose},
                {"bev", {{"rows", options.bev.rows}, {"cols", options.bev.cols}, {"resolution", options.bev.resolution}}},
                {"truth", toString(summary.truth)},
                {"timings_ms", {{"bev_median", median(bev_ms)}, {"labels_median", median(labels_ms)}}},
                // Every cell of the standard BEV lies within the fusion's crop radius (and the sensor's range), so
                // observed / all cells is the share of the terrain within range that the BEV holds.
                {"coverage", {{"mean", coverage.empty() ? 0.0 : std::accumulate(coverage.begin(), coverage.end(), 0.0) /
                                                                  static_cast<double>(coverage.size())},
                              {"median", median(coverage)},
                              {"definition", "observed cells / BEV cells, per frame"}}},
            };
            if (summary.truth != TruthSource::None)
                json["label_precision"] = {{"frames_scored", scored},
                                           {"scored_cells", summary.total.scored_cells},
                                           {"labelled_without_truth", summary.total.unscored_labelled},
                                           {"traversable", classJson(summary.total.traversable)},
                                           {"non_traversable", classJson(summary.total.non_traversable)}};
            return json.dump(2) + "\n";
        }

        std::vector<std::string> splitCsvLine(const std::string &line)
        {
            std::vector<std::string> cells;
            std::stringstream stream(line);
            std::string cell;
            while (std::getline(stream, cell, ','))
                cells.push_back(cell);
            if (!line.empty() && line.back() == ',')
                cells.emplace_back();
            return cells;
        }
    }  // namespace

    std::string DatasetOptions::validate() const
    {
        if (const std::string problem = bev.validate(); !problem.empty())
            return "bev." + problem;
        if (bev.rows != bev.cols)
            return "bev.rows, bev.cols: the labels need a square BEV (got " + std::to_string(bev.rows) + " x " +
                   std::to_string(bev.cols) + ")";
        if (const std::string problem = labels.validate(); !problem.empty())
            return "labels." + problem;
        if (const std::string problem = point_truth.validate(); !problem.empty())
            return "point_truth." + problem;
        return {};
    }

    const char *toString(TruthSource source)
    {
        switch (source)
        {
            case TruthSource::BevImages:
                return "gt";
            case TruthSource::PointLabels:
                return "point_labels";
            case TruthSource::None:
                break;
        }
        return "none";
    }

    cv::Mat pointLabelTruth(const drive::Drive &drive, const drive::Frame &frame, const DatasetOptions &options)
    {
        throwIfInvalid(options, "dataset options");
        if (!drive.spec().point_labels)
            throw InputError(drive.folder() + ": drive.yaml declares no point labels to take the ground truth from");
        const drive::PointCloud sweep = drive.loadSweep(frame);
        const labels::LabelGrid grid(options.bev.rows, options.bev.resolution);
        return truthFromPointLabels(drive, frame, sweep,
                                    labels::pointsInVehicleFrame(sweep.xyz, drive.spec().lidar.T_vehicle_lidar), options,
                                    grid);
    }

    void requireOnlyDatasetEntries(const std::string &folder)
    {
        std::error_code error;
        if (!fs::exists(folder, error))
            return;
        if (!fs::is_directory(folder, error))
            throw InputError(folder + ": exists and is not a folder");
        for (fs::directory_iterator it(folder, error), end; !error && it != end; it.increment(error))
        {
            const std::string name = it->path().filename().string();
            if (std::find(std::begin(kDatasetEntries), std::end(kDatasetEntries), name) == std::end(kDatasetEntries))
                throw InputError(folder + ": output folder is not empty (it holds '" + name +
                                 "', which is not part of a dataset)");
        }
    }

    DatasetSummary buildDataset(const drive::Drive &drive, const std::string &out_folder,
                                const DatasetOptions &options, const FrameObserver &observer)
    {
        throwIfInvalid(options, "dataset options");
        prepareOutputFolder(out_folder, options.overwrite);

        const drive::DriveSpec &spec = drive.spec();
        const Eigen::Isometry3d &T_vehicle_lidar = spec.lidar.T_vehicle_lidar;
        const labels::LabelGrid grid(options.bev.rows, options.bev.resolution);
        bev::BevPipeline pipeline(spec, options.bev);
        labels::LabelGenerator labeller(spec.vehicle, drive.poses(), T_vehicle_lidar, options.labels, grid);

        DatasetSummary summary;
        summary.drive_folder = drive.folder();
        summary.out_folder = out_folder;
        summary.truth = truthSourceOf(spec);
        const std::size_t count = drive.frames().size();
        for (std::size_t index = 0; index < count; ++index)
        {
            const drive::Frame &frame = drive.frames()[index];
            DatasetFrame record;
            record.stem = frame.stem;
            record.stamp_text = frame.stamp_text;

            const drive::PointCloud sweep = drive.loadSweep(frame);
            const std::map<std::string, cv::Mat> images = loadImages(drive, frame);
            auto start = std::chrono::steady_clock::now();
            const bev::BevImage bev = pipeline.process(sweep, images, drive.poses().poseAt(frame.stamp), frame.stamp);
            record.bev_ms = millisecondsSince(start);

            start = std::chrono::steady_clock::now();
            const std::vector<Eigen::Vector3f> points = labels::pointsInVehicleFrame(sweep.xyz, T_vehicle_lidar);
            const labels::FrameLabels labels = labeller.labelFrame(frame.stamp, points, bev.observed);
            record.labels_ms = millisecondsSince(start);

            cv::Mat truth;
            if (summary.truth == TruthSource::BevImages)
                truth = drive.loadGroundTruth(frame);
            else if (summary.truth == TruthSource::PointLabels)
                truth = truthFromPointLabels(drive, frame, sweep, points, options, grid);
            if (!truth.empty() && truth.size() != labels.labels.size())
                throw InputError(drive.pathOf(spec.gt ? spec.gt->folder + "/" + frame.stem + ".png" : frame.stem) +
                                 ": ground truth is " + std::to_string(truth.cols) + " x " +
                                 std::to_string(truth.rows) + " cells, the BEV " + std::to_string(bev.geometry.cols()) +
                                 " x " + std::to_string(bev.geometry.rows()));
            if (!truth.empty())
            {
                record.scored = true;
                record.scores = labels::scoreLabels(labels.labels, truth);
                summary.total += record.scores;
            }
            record.has_pose = labels.has_pose;
            record.has_colour = bev.info.has_colour;
            record.observed_cells = bev.observedCells();
            record.traversable_cells = labels.traversable_cells;
            record.non_traversable_cells = labels.non_traversable_cells;
            record.conflicting_cells = labels.conflicting_cells;

            bev::writeBevFrame(bev, out_folder, frame.stem);
            labels::writeLabelImage((fs::path(out_folder) / "labels" / (frame.stem + ".png")).string(), labels.labels,
                                    grid);
            summary.frames.push_back(record);
            if (observer)
                observer(index, count, FrameProducts{frame, images, bev, labels, truth, summary.frames.back()});
        }
        io::writeTextFileAtomically((fs::path(out_folder) / "index.csv").string(), indexText(summary.frames));
        io::writeTextFileAtomically((fs::path(out_folder) / "dataset.json").string(), summaryJson(summary, options));
        return summary;
    }

    std::vector<IndexRow> readIndex(const std::string &folder)
    {
        const std::string path = (fs::path(folder) / "index.csv").string();
        if (fs::is_directory(path))
            throw InputError(path + ": a folder, not the dataset index");
        std::ifstream file(path);
        if (!file)
            throw InputError(path + ": cannot open the dataset index (is '" + folder + "' a dataset folder?)");
        std::string line;
        if (!std::getline(file, line))
            throw InputError(path + ": empty (expected the header '" + std::string(kIndexHeader) + "')");
        const std::vector<std::string> header = splitCsvLine(line);
        const auto column = [&](const std::string &name) {
            const auto found = std::find(header.begin(), header.end(), name);
            return found == header.end() ? -1 : static_cast<int>(found - header.begin());
        };
        const int stem_column = column("stem"), stamp_column = column("stamp"), pose_column = column("has_pose");
        if (stem_column < 0 || stamp_column < 0)
            throw InputError(path + ": line 1: header needs the columns 'stem' and 'stamp' (got '" + line + "')");
        std::vector<IndexRow> rows;
        for (int line_number = 2; std::getline(file, line); ++line_number)
        {
            if (line.empty())
                continue;
            const std::vector<std::string> cells = splitCsvLine(line);
            if (cells.size() != header.size())
                throw InputError(path + ": line " + std::to_string(line_number) + ": " +
                                 std::to_string(cells.size()) + " cells, the header has " +
                                 std::to_string(header.size()));
            IndexRow row;
            row.stem = cells[stem_column];
            row.stamp_text = cells[stamp_column];
            if (row.stem.empty())
                throw InputError(path + ": line " + std::to_string(line_number) + ": empty stem");
            row.has_pose = pose_column >= 0 && cells[pose_column] == "1";
            rows.push_back(row);
        }
        return rows;
    }
}  // namespace trav::dataset
