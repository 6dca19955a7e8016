#pragma once
/// \file
/// \brief Writing a drive in the trav-drive/1 format, e.g. from a simulator; Drive::open() reads it back.

#include "trav/drive/DriveSpec.h"
#include "trav/drive/PointCloud.h"
#include "trav/drive/PoseTrack.h"

#include <opencv2/core.hpp>

#include <cstdint>
#include <map>
#include <string>
#include <vector>

namespace trav::drive
{
    /// \brief How DriveWriter stores sweeps.
    enum class SweepFileFormat
    {
        KittiBin,  ///< `.bin`: float32 x y z intensity (needs intensity; ring and t cannot be stored)
        PcdBinary  ///< `.pcd` DATA binary: x y z and whichever of intensity, ring, t the cloud has
    };

    /// \brief Options of DriveWriter.
    struct DriveWriterOptions
    {
        SweepFileFormat sweep_format = SweepFileFormat::KittiBin;
        int png_compression = 3;  ///< cv::IMWRITE_PNG_COMPRESSION, 0..9

        /// \brief Empty when valid, else what is wrong.
        std::string validate() const;
    };

    /// \brief What a frame has besides its sweep; each part is optional.
    struct FrameExtras
    {
        /// \brief Camera name -> CV_8UC3 BGR image of that camera's size (written as PNG).
        std::map<std::string, cv::Mat> images;
        /// \brief The standard-BEV ground truth (kBevCells square, CV_8UC1, values 0 / 128 / 255); needs
        /// `spec.gt`. Empty: none.
        cv::Mat ground_truth;
        /// \brief One label per point of the sweep (lower 16 bits = class id); needs
        /// `spec.point_labels`. Empty: none.
        std::vector<std::uint32_t> point_labels;
    };

    /// \brief Writes a drive: the constructor writes drive.yaml, addFrame() each frame's files, addPose()
    /// / setPoses() collect poses, finish() writes poses.csv and frames.csv. Every file is written
    /// atomically (trav::io::writeFilesAtomically); a frame's files are written as one group, so a
    /// rejected or failed frame leaves nothing behind. Until finish() the folder has no frames.csv, so
    /// an unfinished drive does not open.
    class DriveWriter
    {
    public:
        /// \brief Validates `spec`, creates `folder` (which must not exist or be empty) and the folders
        /// that spec names, and writes drive.yaml. A `spec.world_gt` file is not written here: write it
        /// (e.g. with trav::io's map writer) into the folder before opening the drive.
        /// \throws InputError when the spec or options are invalid (before anything is created), the
        /// folder is not empty, or a file cannot be written.
        DriveWriter(std::string folder, DriveSpec spec, DriveWriterOptions options = {});

        /// \brief Writes a frame: the sweep as `<lidar folder>/<stem>.bin|.pcd`, images as
        /// `<camera folder>/<stem>.png`, ground truth as `<gt folder>/<stem>.png`, labels as
        /// `<point_labels folder>/<stem>.label`.
        /// \param stamp_text the stamp as decimal text [s] (digits with an optional fraction), greater
        /// than the previous frame's
        /// \param stem the files' name: letters, digits, '.', '_', '-'; unique
        /// The sweep's source_index, raw_point_count and skipped_non_finite are not written (every written
        /// point is finite, so the file's points are exactly `sweep.xyz`).
        /// \return the frame as frames.csv will list it (paths relative to the drive).
        /// \throws InputError (writing nothing) for a bad stamp or stem, an invalid sweep (non-finite
        /// points, per-point vectors of the wrong length, fields the format cannot store), an unknown
        /// camera, an image of the wrong size or type, bad ground truth or labels; std::logic_error after
        /// finish().
        Frame addFrame(const std::string &stamp_text, const std::string &stem, const PointCloud &sweep,
                       const FrameExtras &extras = {});

        /// \brief addFrame() with the stamp written by formatStamp().
        Frame addFrame(double stamp, const std::string &stem, const PointCloud &sweep, const FrameExtras &extras = {});

        /// \brief Appends a pose T_odom_vehicle (translation [m]) at `stamp` [s], which must be >= 0 and
        /// greater than the last one. Stamps are written as the shortest text that reads back exactly.
        /// \throws InputError for a negative, non-finite or non-increasing stamp or a non-orthonormal
        /// rotation (orthonormalityError() > 1e-6);
        /// std::logic_error after finish().
        void addPose(double stamp, const Eigen::Isometry3d &T_odom_vehicle);

        /// \brief Replaces the poses by the track's (its max gap is not written: drive.yaml's
        /// pose_max_gap is `spec.pose_max_gap`).
        /// \throws InputError for a negative stamp; std::logic_error after finish().
        void setPoses(const PoseTrack &poses);

        /// \brief Writes poses.csv and frames.csv (frames.csv last). Afterwards the writer accepts nothing.
        /// \throws InputError when a file cannot be written; std::logic_error when called twice.
        void finish();

        const std::string &folder() const
        {
            return folder_;
        }
        const std::vector<Frame> &frames() const
        {
            return frames_;
        }

        /// \brief A stamp [s] as frames.csv text with nanosecond digits, e.g. 12.5 -> "12.500000000".
        /// \throws InputError for a negative or non-finite stamp.
        static std::string formatStamp(double stamp);

    private:
        void requireOpen() const;

        std::string folder_;
        DriveSpec spec_;
        DriveWriterOptions options_;
        std::vector<Frame> frames_;
        std::vector<double> pose_stamps_;
        std::vector<Eigen::Isometry3d> poses_;
        bool finished_ = false;
    };
}  // namespace trav::drive
