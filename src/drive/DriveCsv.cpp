#include "DriveCsv.h"

#include "SweepFiles.h"
#include "Text.h"

#include "trav/core/Error.h"
#include "trav/drive/RigidTransform.h"

#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>

namespace trav::drive::detail
{
    namespace
    {
        const char *const kPosesHeader = "stamp,T00,T01,T02,T03,T10,T11,T12,T13,T20,T21,T22,T23";
        constexpr std::size_t kPoseCells = 13;
        const std::string kCameraColumnPrefix = "camera_";

        /// A CSV file read line by line; messages name the file and the current line.
        class CsvLines
        {
        public:
            explicit CsvLines(std::string path)
              : path_(std::move(path))
              , in_(path_, std::ios::binary)
            {
                std::error_code error;
                if (!std::filesystem::is_regular_file(path_, error) || !in_)
                    throw InputError(path_ + ": missing file");
            }

            /// The next non-blank line's cells; false at the end.
            bool next(std::vector<std::string> &cells)
            {
                std::string line;
                while (std::getline(in_, line))
                {
                    ++line_number_;
                    if (!line.empty() && line.back() == '\r')
                        line.pop_back();
                    if (line.find_first_not_of(" \t") == std::string::npos)
                        continue;
                    cells = splitCsvLine(line);
                    return true;
                }
                return false;
            }

            std::size_t lineNumber() const
            {
                return line_number_;
            }
            std::string where() const
            {
                return path_ + ": line " + std::to_string(line_number_);
            }
            [[noreturn]] void fail(const std::string &why) const
            {
                throw InputError(where() + ": " + why);
            }

        private:
            std::string path_;
            std::ifstream in_;
            std::size_t line_number_ = 0;
        };

        std::string joined(const std::vector<std::string> &cells)
        {
            std::string text;
            for (std::size_t i = 0; i < cells.size(); ++i)
                text += (i == 0 ? "" : ",") + cells[i];
            return text;
        }

        std::vector<std::string> expectedFramesHeader(const DriveSpec &spec)
        {
            std::vector<std::string> header = {"stamp", "lidar"};
            for (const CameraModel &camera : spec.cameras)
                header.push_back(kCameraColumnPrefix + camera.name);
            return header;
        }

        /// The camera name of each column (empty for stamp and lidar), checked against the spec.
        std::vector<std::string> cameraColumns(const std::vector<std::string> &header, const DriveSpec &spec,
                                               const CsvLines &csv)
        {
            const std::string expected = joined(expectedFramesHeader(spec));
            const auto fail = [&](const std::string &why) {
                csv.fail("header '" + joined(header) + "': " + why + " (expected '" + expected +
                         "': the cameras of drive.yaml, in any order)");
            };
            if (header.size() < 2 || header[0] != "stamp" || header[1] != "lidar")
                fail("must start with 'stamp,lidar'");
            std::vector<std::string> columns(2);
            std::set<std::string> seen;
            for (std::size_t i = 2; i < header.size(); ++i)
            {
                const std::string &cell = header[i];
                const std::string name = cell.rfind(kCameraColumnPrefix, 0) == 0 ? cell.substr(kCameraColumnPrefix.size()) : "";
                if (spec.camera(name) == nullptr)
                    fail("column '" + cell + "' is not a camera of drive.yaml");
                if (!seen.insert(name).second)
                    fail("column '" + cell + "' appears twice");
                columns.push_back(name);
            }
            if (seen.size() != spec.cameras.size())
                fail("a camera of drive.yaml has no column");
            return columns;
        }

        /// Stamps of consecutive rows, checked to increase strictly (as decimal text).
        class StampSequence
        {
        public:
            void add(const std::string &stamp, const CsvLines &csv)
            {
                if (!isDecimalStamp(stamp))
                    csv.fail("stamp '" + stamp + "' is not a decimal number of seconds (digits, optional fraction)");
                if (!previous_.empty())
                {
                    const int order = compareDecimalStamps(stamp, previous_);
                    const std::string earlier = " (line " + std::to_string(previous_line_) + ")";
                    if (order == 0)
                        csv.fail("duplicate stamp " + stamp + ": the same as the previous row" + earlier);
                    if (order < 0)
                        csv.fail("stamps not sorted: " + stamp + " comes after " + previous_ + earlier +
                                 "; stamps must increase strictly");
                }
                previous_ = stamp;
                previous_line_ = csv.lineNumber();
            }

        private:
            std::string previous_;
            std::size_t previous_line_ = 0;
        };

        double stampValue(const std::string &text, const CsvLines &csv)
        {
            const std::optional<double> value = parseFiniteDouble(text);
            if (!value)
                csv.fail("stamp '" + text + "' is not a finite number");
            return *value;
        }

        std::string checkedRelativePath(const std::string &cell, const std::string &column, const CsvLines &csv)
        {
            if (const std::string problem = relativePathProblem(cell); !problem.empty())
                csv.fail(column + ": " + problem);
            return cell;
        }

        std::string stemOf(const std::string &lidar_file, const CsvLines &csv)
        {
            if (!sweepKindOf(lidar_file))
                csv.fail("lidar: '" + lidar_file + "' is not a .bin or .pcd file");
            const std::string stem = std::filesystem::path(lidar_file).stem().string();
            if (!isSafeName(stem))
                csv.fail("lidar: file name '" + lidar_file + "' gives no usable stem");
            return stem;
        }

        Frame parseFrameRow(const std::vector<std::string> &cells, const std::vector<std::string> &columns,
                            const CsvLines &csv)
        {
            if (cells.size() != columns.size())
                csv.fail("expected " + std::to_string(columns.size()) + " cells, got " + std::to_string(cells.size()));
            Frame frame;
            frame.stamp_text = cells[0];
            frame.stamp = stampValue(cells[0], csv);
            if (cells[1].empty())
                csv.fail("lidar: empty (every frame is one LiDAR sweep)");
            frame.lidar_file = checkedRelativePath(cells[1], "lidar", csv);
            frame.stem = stemOf(frame.lidar_file, csv);
            for (std::size_t i = 2; i < cells.size(); ++i)
                if (!cells[i].empty())
                    frame.camera_files[columns[i]] = checkedRelativePath(cells[i], kCameraColumnPrefix + columns[i], csv);
            return frame;
        }

        Eigen::Isometry3d parsePose(const std::vector<std::string> &cells, const CsvLines &csv)
        {
            static const std::vector<std::string> names = splitCsvLine(kPosesHeader);
            std::vector<double> values;
            for (std::size_t i = 1; i < kPoseCells; ++i)
            {
                const std::optional<double> value = parseFiniteDouble(cells[i]);
                if (!value)
                    csv.fail(names[i] + ": '" + cells[i] + "' is not a finite number");
                values.push_back(*value);
            }
            return rigidTransformFromRowMajor(values, csv.where());
        }
    }  // namespace

    std::vector<Frame> readFramesCsv(const std::string &path, const DriveSpec &spec)
    {
        CsvLines csv(path);
        std::vector<std::string> cells;
        if (!csv.next(cells))
            throw InputError(path + ": empty file (expected the header '" + joined(expectedFramesHeader(spec)) + "')");
        const std::vector<std::string> columns = cameraColumns(cells, spec, csv);
        std::vector<Frame> frames;
        StampSequence stamps;
        std::map<std::string, std::size_t> stem_lines;
        while (csv.next(cells))
        {
            Frame frame = parseFrameRow(cells, columns, csv);
            stamps.add(frame.stamp_text, csv);
            const auto [it, inserted] = stem_lines.emplace(frame.stem, csv.lineNumber());
            if (!inserted)
                csv.fail("stem '" + frame.stem + "' is also the stem of line " + std::to_string(it->second) +
                         " (per-frame outputs are named after it)");
            frames.push_back(std::move(frame));
        }
        return frames;
    }

    PoseTrack readPosesCsv(const std::string &path, double max_gap)
    {
        CsvLines csv(path);
        std::vector<std::string> cells;
        if (!csv.next(cells) || joined(cells) != kPosesHeader)
            csv.fail("the header must be exactly '" + std::string(kPosesHeader) + "'");
        std::vector<double> stamps;
        std::vector<Eigen::Isometry3d> poses;
        StampSequence stamp_texts;
        while (csv.next(cells))
        {
            if (cells.size() != kPoseCells)
                csv.fail("expected 13 cells, got " + std::to_string(cells.size()));
            stamp_texts.add(cells[0], csv);
            const double stamp = stampValue(cells[0], csv);
            if (!stamps.empty() && !(stamp > stamps.back()))
                csv.fail("stamp " + cells[0] + " is too close to the previous one to tell them apart as doubles");
            stamps.push_back(stamp);
            poses.push_back(parsePose(cells, csv));
        }
        return PoseTrack(std::move(stamps), std::move(poses), max_gap);
    }

    std::string framesCsvText(const std::vector<Frame> &frames, const DriveSpec &spec)
    {
        std::string text = joined(expectedFramesHeader(spec)) + "\n";
        for (const Frame &frame : frames)
        {
            std::vector<std::string> cells = {frame.stamp_text, frame.lidar_file};
            for (const CameraModel &camera : spec.cameras)
            {
                const auto it = frame.camera_files.find(camera.name);
                cells.push_back(it == frame.camera_files.end() ? "" : it->second);
            }
            text += joined(cells) + "\n";
        }
        return text;
    }

    std::string exactStampText(double stamp)
    {
        if (!std::isfinite(stamp) || stamp < 0.0)
            throw InputError("stamp " + std::to_string(stamp) + " [s]: must be finite and >= 0");
        char buffer[512];
        const std::to_chars_result result =
            std::to_chars(buffer, buffer + sizeof(buffer), stamp, std::chars_format::fixed);
        return std::string(buffer, result.ptr);
    }

    std::string posesCsvText(const std::vector<double> &stamps, const std::vector<Eigen::Isometry3d> &poses)
    {
        std::string text = std::string(kPosesHeader) + "\n";
        for (std::size_t i = 0; i < stamps.size(); ++i)
        {
            std::vector<std::string> cells = {exactStampText(stamps[i])};
            const std::vector<double> values = rowMajor(poses[i]);
            for (std::size_t k = 0; k < 12; ++k)
                cells.push_back(formatNumber(values[k]));
            text += joined(cells) + "\n";
        }
        return text;
    }
}  // namespace trav::drive::detail
