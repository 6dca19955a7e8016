#pragma once
/// \file
/// \brief Internal helpers of trav::eval: strict 8-bit image reading, PNG writing, the frame stems of a
/// drive's frames file.

#include <opencv2/core.hpp>

#include <string>
#include <vector>

namespace trav::eval::detail
{
    /// \brief Reads an 8-bit single-channel image, exactly `cells` x `cells` unless `cells` is 0.
    /// \param what the file for messages, e.g. "ground truth 'D/gt/000.png'"
    /// \throws InputError naming it when missing, unreadable, of another depth / channel count / size.
    cv::Mat readGray8(const std::string &path, const std::string &what, int cells);

    /// \brief cv::imwrite to `temp_path` as PNG, failures reported against `target`.
    void writePng(const std::string &temp_path, const std::string &target, const cv::Mat &image);

    /// \brief One frame of a drive's frames file.
    struct FrameRow
    {
        std::string stem;
        std::size_t line = 0;  ///< 1-based line in the file
    };

    /// \brief The frames of a trav-drive/1 frames file (header `stamp,lidar,...`; stem = the lidar file
    /// name without extension; a `stem` column, if present, wins). \throws InputError naming the file and
    /// line: missing file, no `lidar` / `stem` column, a row with too few cells, an empty or duplicate stem.
    std::vector<FrameRow> readFrameStems(const std::string &path);

    /// \brief Fields of a drive's drive.yaml that the evaluator needs.
    struct DriveLayout
    {
        std::string name;                       ///< `name` (empty when no drive.yaml)
        std::string frames_file = "frames.csv"; ///< `frames`
        std::string gt_folder = "gt";           ///< `gt.folder`
        bool declares_gt = false;               ///< drive.yaml has `gt`
        bool declares_point_labels = false;     ///< drive.yaml has `point_labels`
    };

    /// \brief Reads `drive_folder/drive.yaml` when it exists (defaults otherwise).
    /// \throws InputError naming drive.yaml when it is not valid YAML or a field has the wrong type.
    DriveLayout readDriveLayout(const std::string &drive_folder);
}  // namespace trav::eval::detail
