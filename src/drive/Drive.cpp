#include "trav/drive/Drive.h"

#include "DriveCsv.h"
#include "DriveFiles.h"
#include "DriveYaml.h"
#include "SweepFiles.h"

#include "trav/core/Error.h"
#include "trav/core/InputLimits.h"
#include "trav/io/ImageFile.h"

#include <opencv2/imgcodecs.hpp>

#include <filesystem>

namespace trav::drive
{
    namespace
    {
        namespace fs = std::filesystem;

        std::string joinPath(const std::string &folder, const std::string &relative)
        {
            return (fs::path(folder) / relative).string();
        }

        void requireFolder(const std::string &drive_folder, const std::string &yaml_path, const std::string &field,
                           const std::string &relative)
        {
            std::error_code error;
            if (!fs::is_directory(joinPath(drive_folder, relative), error))
                throw InputError(yaml_path + ": " + field + ": folder '" + joinPath(drive_folder, relative) +
                                 "' is missing");
        }

        void requireNamedPaths(const std::string &folder, const std::string &yaml_path, const DriveSpec &spec)
        {
            requireFolder(folder, yaml_path, "lidar.folder", spec.lidar.folder);
            for (std::size_t i = 0; i < spec.cameras.size(); ++i)
                requireFolder(folder, yaml_path, "cameras[" + std::to_string(i) + "].folder", spec.cameras[i].folder);
            if (spec.gt)
                requireFolder(folder, yaml_path, "gt.folder", spec.gt->folder);
            if (spec.point_labels)
                requireFolder(folder, yaml_path, "point_labels.folder", spec.point_labels->folder);
            if (spec.world_gt && !detail::isFile(joinPath(folder, *spec.world_gt)))
                throw InputError(yaml_path + ": world_gt: file '" + joinPath(folder, *spec.world_gt) + "' is missing");
        }

        std::string frameName(const Frame &frame)
        {
            return "frame '" + frame.stem + "' (stamp " + frame.stamp_text + ")";
        }

        cv::Mat readImage(const std::string &path, int flags)
        {
            return io::readImage(path, flags, path);
        }
    }  // namespace

    Drive::Drive(std::string folder, DriveSpec spec, std::vector<Frame> frames, PoseTrack poses)
      : folder_(std::move(folder))
      , spec_(std::move(spec))
      , frames_(std::move(frames))
      , poses_(std::move(poses))
    {
    }

    Drive Drive::open(const std::string &folder)
    {
        std::error_code error;
        if (!fs::is_directory(folder, error))
            throw InputError("drive folder '" + folder + "': missing (not a folder)");
        const std::string yaml_path = joinPath(folder, "drive.yaml");
        if (!detail::isFile(yaml_path))
            throw InputError(yaml_path + ": missing file (every trav-drive/1 drive has one)");
        DriveSpec spec = detail::readDriveYaml(yaml_path);
        requireNamedPaths(folder, yaml_path, spec);
        std::vector<Frame> frames = detail::readFramesCsv(joinPath(folder, spec.frames_file), spec);
        PoseTrack poses = detail::readPosesCsv(joinPath(folder, spec.poses_file), spec.pose_max_gap);
        return Drive(folder, std::move(spec), std::move(frames), std::move(poses));
    }

    std::string Drive::pathOf(const std::string &relative) const
    {
        return joinPath(folder_, relative);
    }

    std::optional<std::string> Drive::worldGroundTruthPath() const
    {
        if (!spec_.world_gt)
            return std::nullopt;
        return pathOf(*spec_.world_gt);
    }

    PointCloud Drive::loadSweep(const Frame &frame) const
    {
        return detail::readSweepFile(pathOf(frame.lidar_file));
    }

    std::size_t Drive::sweepPointCount(const Frame &frame) const
    {
        return detail::sweepFilePointCount(pathOf(frame.lidar_file));
    }

    void Drive::requireFrameFiles() const
    {
        const auto requireImageOfSize = [](const std::string &path, int width, int height) {
            const ImageSize size = requireImageWithinLimits(path, path);
            if (size.width != width || size.height != height)
                throw InputError(path + ": its header declares " + std::to_string(size.width) + " x " +
                                 std::to_string(size.height) + " pixels, the image must be " + std::to_string(width) +
                                 " x " + std::to_string(height));
        };
        for (const Frame &frame : frames_)
        {
            const std::size_t points = sweepPointCount(frame);
            for (const auto &[camera_name, file] : frame.camera_files)
                if (const CameraModel *camera = spec_.camera(camera_name))
                    requireImageOfSize(pathOf(file), camera->width, camera->height);
            std::error_code error;
            if (spec_.gt)
            {
                const std::string gt = pathOf((fs::path(spec_.gt->folder) / (frame.stem + ".png")).string());
                if (fs::exists(gt, error))
                    requireImageOfSize(gt, kBevCells, kBevCells);
            }
            if (spec_.point_labels)
            {
                const std::string labels =
                    pathOf((fs::path(spec_.point_labels->folder) / (frame.stem + ".label")).string());
                if (!fs::exists(labels, error))
                    continue;
                const std::uintmax_t bytes = fs::file_size(labels, error);
                if (error || bytes != 4 * static_cast<std::uintmax_t>(points))
                    throw InputError(labels + ": " + std::to_string(bytes) + " bytes, but the sweep '" +
                                     pathOf(frame.lidar_file) + "' has " + std::to_string(points) +
                                     " points (4 bytes each)");
            }
        }
    }

    cv::Mat Drive::loadImage(const Frame &frame, const std::string &camera_name) const
    {
        const CameraModel *camera = spec_.camera(camera_name);
        if (camera == nullptr)
            throw InputError(pathOf("drive.yaml") + ": the drive has no camera '" + camera_name + "'");
        const auto file = frame.camera_files.find(camera_name);
        if (file == frame.camera_files.end())
            throw InputError(pathOf(spec_.frames_file) + ": " + frameName(frame) + " has no image from camera '" +
                             camera_name + "'");
        const std::string path = pathOf(file->second);
        const cv::Mat image = readImage(path, cv::IMREAD_COLOR);
        if (const std::string problem = detail::cameraImageProblem(image, *camera); !problem.empty())
            throw InputError(path + ": " + problem);
        return image;
    }

    cv::Mat Drive::loadGroundTruth(const Frame &frame) const
    {
        if (!spec_.gt)
            throw InputError(pathOf("drive.yaml") + ": the drive has no ground truth (no gt: block)");
        const std::string path = pathOf((fs::path(spec_.gt->folder) / (frame.stem + ".png")).string());
        const cv::Mat image = readImage(path, cv::IMREAD_UNCHANGED);
        if (const std::string problem = detail::groundTruthProblem(image); !problem.empty())
            throw InputError(path + ": " + problem);
        return image;
    }

    std::vector<std::uint32_t> Drive::loadPointLabels(const Frame &frame) const
    {
        if (!spec_.point_labels)
            throw InputError(pathOf("drive.yaml") + ": the drive has no point labels (no point_labels: block)");
        const std::string path = pathOf((fs::path(spec_.point_labels->folder) / (frame.stem + ".label")).string());
        std::vector<std::uint32_t> labels = detail::readLabelFile(path);
        const std::size_t points = sweepPointCount(frame);
        if (labels.size() != points)
            throw InputError(path + ": " + std::to_string(labels.size()) + " labels, but the sweep '" +
                             pathOf(frame.lidar_file) + "' has " + std::to_string(points) + " points");
        return labels;
    }
}  // namespace trav::drive
