#include "trav/drive/DriveWriter.h"

#include "DriveCsv.h"
#include "DriveFiles.h"
#include "DriveYaml.h"
#include "SweepFiles.h"
#include "Text.h"

#include "trav/core/Error.h"
#include "trav/drive/RigidTransform.h"
#include "trav/io/AtomicFile.h"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <stdexcept>

namespace trav::drive
{
    namespace
    {
        namespace fs = std::filesystem;

        std::string relativeFile(const std::string &folder, const std::string &stem, const std::string &extension)
        {
            return (fs::path(folder) / (stem + extension)).generic_string();
        }

        void requireEmptyOrAbsent(const std::string &folder)
        {
            std::error_code error;
            if (!fs::exists(folder, error))
                return;
            if (!fs::is_directory(folder, error))
                throw InputError("drive folder '" + folder + "': exists and is not a folder");
            if (!fs::is_empty(folder, error))
                throw InputError("drive folder '" + folder + "': exists and is not empty (write a drive into a new folder)");
        }

        void createFolder(const fs::path &path)
        {
            std::error_code error;
            fs::create_directories(path, error);
            if (error)
                throw InputError("cannot create folder '" + path.string() + "': " + error.message());
        }

        void createFolders(const std::string &folder, const DriveSpec &spec)
        {
            const fs::path root(folder);
            createFolder(root);
            createFolder(root / spec.lidar.folder);
            for (const CameraModel &camera : spec.cameras)
                createFolder(root / camera.folder);
            if (spec.gt)
                createFolder(root / spec.gt->folder);
            if (spec.point_labels)
                createFolder(root / spec.point_labels->folder);
            createFolder((root / spec.frames_file).parent_path());
            createFolder((root / spec.poses_file).parent_path());
        }

        void requireRigid(const Eigen::Isometry3d &T, const std::string &what)
        {
            if (!isRigid(T))
                throw InputError(what + ": not a rigid transform (non-finite or non-orthonormal rotation)");
        }

        /// The checked content of one frame, and the files it becomes.
        class FrameFiles
        {
        public:
            FrameFiles(std::string folder, std::string stem)
              : folder_(std::move(folder))
              , stem_(std::move(stem))
            {
            }

            /// Adds a file `<subfolder>/<stem><extension>`; returns its path relative to the drive.
            std::string add(const std::string &subfolder, const std::string &extension, io::FileWriter writer)
            {
                const std::string relative = relativeFile(subfolder, stem_, extension);
                files_.push_back(io::PendingFile{(fs::path(folder_) / relative).string(), std::move(writer)});
                return relative;
            }
            std::string target(const std::string &subfolder, const std::string &extension) const
            {
                return (fs::path(folder_) / relativeFile(subfolder, stem_, extension)).string();
            }
            void write() const
            {
                io::writeFilesAtomically(files_);
            }

        private:
            std::string folder_;
            std::string stem_;
            std::vector<io::PendingFile> files_;
        };

        void checkSweep(const PointCloud &sweep, SweepFileFormat format, const std::string &target)
        {
            if (const std::string problem = sweep.validate(); !problem.empty())
                throw InputError(target + ": " + problem);
            if (format == SweepFileFormat::KittiBin && sweep.intensity.size() != sweep.size())
                throw InputError(target + ": a KITTI .bin sweep needs an intensity per point");
            if (format == SweepFileFormat::KittiBin && (!sweep.ring.empty() || !sweep.t.empty()))
                throw InputError(target + ": a KITTI .bin sweep cannot store ring or t (use SweepFileFormat::PcdBinary)");
        }
        void checkNewFrame(const std::string &stamp_text, const std::string &stem, const std::vector<Frame> &frames,
                           const std::string &what)
        {
            if (!detail::isDecimalStamp(stamp_text))
                throw InputError(what + ": stamp '" + stamp_text + "' is not a decimal number of seconds");
            if (!frames.empty() && detail::compareDecimalStamps(stamp_text, frames.back().stamp_text) <= 0)
                throw InputError(what + ": stamp " + stamp_text + " is not greater than the previous frame's (" +
                                 frames.back().stamp_text + ")");
            if (!detail::isSafeName(stem))
                throw InputError(what + ": the stem must be letters, digits, '.', '_' or '-'");
            for (const Frame &frame : frames)
                if (frame.stem == stem)
                    throw InputError(what + ": the stem is used by the frame at stamp " + frame.stamp_text);
        }

        void addSweepFile(FrameFiles &files, Frame &frame, const PointCloud &sweep, const DriveSpec &spec,
                          const DriveWriterOptions &options)
        {
            const bool kitti = options.sweep_format == SweepFileFormat::KittiBin;
            const std::string extension = kitti ? ".bin" : ".pcd";
            const std::string target = files.target(spec.lidar.folder, extension);
            checkSweep(sweep, options.sweep_format, target);
            frame.lidar_file = files.add(spec.lidar.folder, extension, [&sweep, kitti, target](const std::string &temp) {
                if (kitti)
                    detail::writeKittiBin(temp, target, sweep);
                else
                    detail::writePcdBinary(temp, target, sweep);
            });
        }

        void addImageFiles(FrameFiles &files, Frame &frame, const std::map<std::string, cv::Mat> &images,
                           const DriveSpec &spec, const DriveWriterOptions &options, const std::string &what)
        {
            for (const auto &entry : images)
            {
                const CameraModel *camera = spec.camera(entry.first);
                if (camera == nullptr)
                    throw InputError(what + ": the drive has no camera '" + entry.first + "'");
                const std::string target = files.target(camera->folder, ".png");
                if (const std::string problem = detail::cameraImageProblem(entry.second, *camera); !problem.empty())
                    throw InputError(target + ": " + problem);
                const cv::Mat image = entry.second;
                const int compression = options.png_compression;
                frame.camera_files[entry.first] =
                    files.add(camera->folder, ".png", [image, target, compression](const std::string &temp) {
                        detail::writePng(temp, target, image, compression);
                    });
            }
        }

        void addGroundTruthFile(FrameFiles &files, const cv::Mat &ground_truth, const DriveSpec &spec,
                                const DriveWriterOptions &options, const std::string &what)
        {
            if (ground_truth.empty())
                return;
            if (!spec.gt)
                throw InputError(what + ": ground truth given, but the drive spec has no gt");
            const std::string target = files.target(spec.gt->folder, ".png");
            if (const std::string problem = detail::groundTruthProblem(ground_truth); !problem.empty())
                throw InputError(target + ": " + problem);
            const int compression = options.png_compression;
            files.add(spec.gt->folder, ".png", [ground_truth, target, compression](const std::string &temp) {
                detail::writePng(temp, target, ground_truth, compression);
            });
        }

        void addLabelFile(FrameFiles &files, const std::vector<std::uint32_t> &labels, const PointCloud &sweep,
                          const DriveSpec &spec, const std::string &what)
        {
            if (labels.empty())
                return;
            if (!spec.point_labels)
                throw InputError(what + ": point labels given, but the drive spec has no point_labels");
            const std::string target = files.target(spec.point_labels->folder, ".label");
            if (labels.size() != sweep.size())
                throw InputError(target + ": " + std::to_string(labels.size()) + " labels for " +
                                 std::to_string(sweep.size()) + " points");
            files.add(spec.point_labels->folder, ".label", [&labels, target](const std::string &temp) {
                detail::writeLabelFile(temp, target, labels);
            });
        }

        io::FileWriter textWriter(const std::string &content, const std::string &target)
        {
            return [content, target](const std::string &temp) {
                std::FILE *file = std::fopen(temp.c_str(), "wb");
                const bool written =
                    file != nullptr && std::fwrite(content.data(), 1, content.size(), file) == content.size();
                const bool closed = file != nullptr && std::fclose(file) == 0;
                if (!written || !closed)
                    throw InputError(target + ": cannot write the file");
            };
        }
    }  // namespace

    std::string DriveWriterOptions::validate() const
    {
        if (png_compression < 0 || png_compression > 9)
            return "png_compression: must lie in [0, 9], got " + std::to_string(png_compression);
        return "";
    }

    DriveWriter::DriveWriter(std::string folder, DriveSpec spec, DriveWriterOptions options)
      : folder_(std::move(folder))
      , spec_(std::move(spec))
      , options_(options)
    {
        throwIfInvalid(options_, "DriveWriterOptions");
        throwIfInvalid(spec_, "drive spec for '" + folder_ + "'");
        requireEmptyOrAbsent(folder_);
        createFolders(folder_, spec_);
        io::writeTextFileAtomically((fs::path(folder_) / "drive.yaml").string(), detail::driveYamlText(spec_));
    }

    void DriveWriter::requireOpen() const
    {
        if (finished_)
            throw std::logic_error("DriveWriter for '" + folder_ + "': finish() was called already");
    }

    std::string DriveWriter::formatStamp(double stamp)
    {
        if (!std::isfinite(stamp) || stamp < 0.0)
            throw InputError("stamp " + std::to_string(stamp) + " [s]: must be finite and >= 0");
        char buffer[64];
        std::snprintf(buffer, sizeof(buffer), "%.9f", stamp);
        return buffer;
    }

    Frame DriveWriter::addFrame(double stamp, const std::string &stem, const PointCloud &sweep,
                                const FrameExtras &extras)
    {
        return addFrame(formatStamp(stamp), stem, sweep, extras);
    }

    Frame DriveWriter::addFrame(const std::string &stamp_text, const std::string &stem, const PointCloud &sweep,
                                const FrameExtras &extras)
    {
        requireOpen();
        const std::string what = "drive '" + folder_ + "': frame '" + stem + "'";
        checkNewFrame(stamp_text, stem, frames_, what);
        Frame frame;
        frame.stamp_text = stamp_text;
        frame.stamp = *detail::parseFiniteDouble(stamp_text);
        frame.stem = stem;
        FrameFiles files(folder_, stem);
        addSweepFile(files, frame, sweep, spec_, options_);
        addImageFiles(files, frame, extras.images, spec_, options_, what);
        addGroundTruthFile(files, extras.ground_truth, spec_, options_, what);
        addLabelFile(files, extras.point_labels, sweep, spec_, what);
        files.write();
        frames_.push_back(frame);
        return frame;
    }

    void DriveWriter::addPose(double stamp, const Eigen::Isometry3d &T_odom_vehicle)
    {
        requireOpen();
        const std::string what = "drive '" + folder_ + "': pose at stamp " + std::to_string(stamp);
        if (!std::isfinite(stamp) || stamp < 0.0)
            throw InputError(what + ": the stamp must be finite and >= 0 [s]");
        if (!pose_stamps_.empty() && !(stamp > pose_stamps_.back()))
            throw InputError(what + ": the stamp is not greater than the previous pose's");
        requireRigid(T_odom_vehicle, what);
        pose_stamps_.push_back(stamp);
        poses_.push_back(T_odom_vehicle);
    }

    void DriveWriter::setPoses(const PoseTrack &poses)
    {
        requireOpen();
        if (!poses.empty() && poses.stamps().front() < 0.0)
            throw InputError("drive '" + folder_ + "': pose stamps must be >= 0 [s]");
        pose_stamps_ = poses.stamps();
        poses_ = poses.poses();
    }

    void DriveWriter::finish()
    {
        requireOpen();
        const std::string poses_text = detail::posesCsvText(pose_stamps_, poses_);
        const std::string frames_text = detail::framesCsvText(frames_, spec_);
        const fs::path root(folder_);
        const std::string poses_path = (root / spec_.poses_file).string();
        const std::string frames_path = (root / spec_.frames_file).string();
        io::writeFilesAtomically({io::PendingFile{poses_path, textWriter(poses_text, poses_path)},
                                  io::PendingFile{frames_path, textWriter(frames_text, frames_path)}});
        finished_ = true;
    }
}  // namespace trav::drive
