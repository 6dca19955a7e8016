#pragma once
/// \file
/// \brief Internal helpers of trav::drive: frames.csv and poses.csv, reading (validated, messages naming
/// the file and line) and writing.

#include "trav/drive/DriveSpec.h"
#include "trav/drive/PoseTrack.h"

#include <string>
#include <vector>

namespace trav::drive::detail
{
    /// \brief Reads frames.csv against the cameras of `spec` (see Drive::open()).
    /// \throws InputError "<path>: line <n>: <why>".
    std::vector<Frame> readFramesCsv(const std::string &path, const DriveSpec &spec);

    /// \brief Reads poses.csv into a track with `max_gap` (see Drive::open()).
    /// \throws InputError "<path>: line <n>: <why>".
    PoseTrack readPosesCsv(const std::string &path, double max_gap);

    /// \brief frames.csv text: header with the cameras in `spec`'s order, one row per frame.
    std::string framesCsvText(const std::vector<Frame> &frames, const DriveSpec &spec);

    /// \brief poses.csv text; stamps as the shortest fixed-point text that reads back exactly.
    /// \throws InputError for a negative stamp (frames.csv stamps have no sign).
    std::string posesCsvText(const std::vector<double> &stamps, const std::vector<Eigen::Isometry3d> &poses);

    /// \brief The shortest fixed-point text of a non-negative stamp [s] that reads back as the same double.
    std::string exactStampText(double stamp);
}  // namespace trav::drive::detail
