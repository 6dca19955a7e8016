#include "DriveYaml.h"

#include "Text.h"
#include "YamlReader.h"

#include "trav/core/Error.h"
#include "trav/drive/RigidTransform.h"

#include <limits>
#include <sstream>

namespace trav::drive::detail
{
    namespace
    {
        // ---- reading ----

        VehicleGeometry readVehicle(const YamlFields &fields)
        {
            fields.rejectUnknownKeys({"wheelbase", "track_width", "wheel_width", "length", "width", "rear_overhang",
                                      "base_to_ground", "min_turning_radius"});
            VehicleGeometry vehicle;
            vehicle.wheelbase = fields.requireNumber("wheelbase");
            vehicle.track_width = fields.requireNumber("track_width");
            vehicle.wheel_width = fields.requireNumber("wheel_width");
            vehicle.length = fields.requireNumber("length");
            vehicle.width = fields.requireNumber("width");
            vehicle.rear_overhang = fields.optionalNumber("rear_overhang");
            vehicle.base_to_ground = fields.optionalNumber("base_to_ground").value_or(0.0);
            vehicle.min_turning_radius = fields.optionalNumber("min_turning_radius");
            return vehicle;
        }

        Eigen::Isometry3d readTransform(const YamlFields &fields, const std::string &key)
        {
            return rigidTransformFromRowMajor(fields.requireNumberList(key, 16), fields.where(key));
        }

        LidarSpec readLidar(const YamlFields &fields)
        {
            fields.rejectUnknownKeys({"folder", "T_vehicle_lidar"});
            LidarSpec lidar;
            lidar.folder = fields.requireString("folder");
            lidar.T_vehicle_lidar = readTransform(fields, "T_vehicle_lidar");
            return lidar;
        }

        int readImageSide(const YamlFields &fields, const std::string &key)
        {
            const long long value = fields.requireInteger(key);
            if (value <= 0 || value > std::numeric_limits<int>::max())
                fields.fail(key, "must be a positive integer [px], got " + std::to_string(value));
            return static_cast<int>(value);
        }

        Eigen::Matrix3d readIntrinsics(const YamlFields &fields)
        {
            const std::vector<double> values = fields.requireNumberList("K", 9);
            Eigen::Matrix3d K;
            for (int i = 0; i < 9; ++i)
                K(i / 3, i % 3) = values[static_cast<std::size_t>(i)];
            return K;
        }

        DistortionModel readDistortionModel(const YamlFields &fields)
        {
            const std::string model = fields.requireString("distortion_model");
            if (model == "none")
                return DistortionModel::None;
            if (model == "plumb_bob")
                return DistortionModel::PlumbBob;
            fields.fail("distortion_model", "unknown model '" + model + "' (supported: none, plumb_bob)");
        }

        PlumbBobCoefficients readDistortion(const YamlFields &fields, DistortionModel model)
        {
            if (model == DistortionModel::None && !fields.has("distortion"))
                return {};
            const std::vector<double> c = fields.requireNumberList("distortion", 5);
            return PlumbBobCoefficients{c[0], c[1], c[2], c[3], c[4]};
        }

        CameraModel readCamera(const YamlFields &fields)
        {
            fields.rejectUnknownKeys(
                {"name", "folder", "width", "height", "K", "distortion_model", "distortion", "T_camera_lidar"});
            CameraModel camera;
            camera.name = fields.requireString("name");
            camera.folder = fields.requireString("folder");
            camera.width = readImageSide(fields, "width");
            camera.height = readImageSide(fields, "height");
            camera.K = readIntrinsics(fields);
            camera.distortion_model = readDistortionModel(fields);
            camera.distortion = readDistortion(fields, camera.distortion_model);
            camera.T_camera_lidar = readTransform(fields, "T_camera_lidar");
            return camera;
        }

        std::vector<CameraModel> readCameras(const YamlFields &document, const std::string &path)
        {
            std::vector<CameraModel> cameras;
            if (!document.has("cameras"))
                return cameras;
            const YAML::Node list = document.requireSequence("cameras");
            for (std::size_t i = 0; i < list.size(); ++i)
                cameras.push_back(readCamera(YamlFields(list[i], path, "cameras[" + std::to_string(i) + "]")));
            return cameras;
        }

        std::map<std::uint16_t, std::string> readClassNames(const YamlFields &fields)
        {
            std::map<std::uint16_t, std::string> names;
            if (!fields.has("names"))
                return names;
            const YamlFields mapping = fields.requireMapping("names");
            for (const auto &entry : mapping.node())
            {
                const std::optional<std::uint16_t> id = parseClassId(entry.first);
                if (!id)
                    mapping.fail(entry.first.Scalar(), "not a class id (an integer in [0, 65535])");
                if (!entry.second.IsScalar() || entry.second.Scalar().empty())
                    mapping.fail(entry.first.Scalar(), "must be a non-empty name");
                names[*id] = entry.second.Scalar();
            }
            return names;
        }

        PointLabelSpec readPointLabels(const YamlFields &fields)
        {
            fields.rejectUnknownKeys({"folder", "traversable", "non_traversable", "names"});
            PointLabelSpec labels;
            labels.folder = fields.requireString("folder");
            labels.traversable = requireIdList(fields, "traversable");
            labels.non_traversable = requireIdList(fields, "non_traversable");
            labels.names = readClassNames(fields);
            return labels;
        }

        GroundTruthSpec readGroundTruth(const YamlFields &fields)
        {
            fields.rejectUnknownKeys({"folder"});
            return GroundTruthSpec{fields.requireString("folder")};
        }

        void readFormat(const YamlFields &document)
        {
            const std::string format = document.requireString("format");
            if (format != kDriveFormat)
                document.fail("format", "must be exactly '" + std::string(kDriveFormat) + "', got '" + format + "'");
        }

        // ---- writing ----

        std::string numberList(const std::vector<double> &values)
        {
            std::string text = "[";
            for (std::size_t i = 0; i < values.size(); ++i)
                text += (i == 0 ? "" : ", ") + formatNumber(values[i]);
            return text + "]";
        }

        std::string idList(const std::vector<std::uint16_t> &ids)
        {
            std::string text = "[";
            for (std::size_t i = 0; i < ids.size(); ++i)
                text += (i == 0 ? "" : ", ") + std::to_string(ids[i]);
            return text + "]";
        }

        std::vector<double> rowMajorIntrinsics(const Eigen::Matrix3d &K)
        {
            std::vector<double> values;
            for (int i = 0; i < 9; ++i)
                values.push_back(K(i / 3, i % 3));
            return values;
        }

        void writeVehicle(std::ostringstream &out, const VehicleGeometry &v)
        {
            out << "vehicle:\n"
                << "  wheelbase: " << formatNumber(v.wheelbase) << "\n"
                << "  track_width: " << formatNumber(v.track_width) << "\n"
                << "  wheel_width: " << formatNumber(v.wheel_width) << "\n"
                << "  length: " << formatNumber(v.length) << "\n"
                << "  width: " << formatNumber(v.width) << "\n";
            if (v.rear_overhang)
                out << "  rear_overhang: " << formatNumber(*v.rear_overhang) << "\n";
            out << "  base_to_ground: " << formatNumber(v.base_to_ground) << "\n";
            if (v.min_turning_radius)
                out << "  min_turning_radius: " << formatNumber(*v.min_turning_radius) << "\n";
        }

        void writeCamera(std::ostringstream &out, const CameraModel &c)
        {
            const PlumbBobCoefficients &d = c.distortion;
            out << "  - name: " << quotedYaml(c.name) << "\n"
                << "    folder: " << quotedYaml(c.folder) << "\n"
                << "    width: " << c.width << "\n"
                << "    height: " << c.height << "\n"
                << "    K: " << numberList(rowMajorIntrinsics(c.K)) << "\n"
                << "    distortion_model: " << toString(c.distortion_model) << "\n"
                << "    distortion: " << numberList({d.k1, d.k2, d.p1, d.p2, d.k3}) << "\n"
                << "    T_camera_lidar: " << numberList(rowMajor(c.T_camera_lidar)) << "\n";
        }

        void writePointLabels(std::ostringstream &out, const PointLabelSpec &labels)
        {
            out << "point_labels:\n"
                << "  folder: " << quotedYaml(labels.folder) << "\n"
                << "  traversable: " << idList(labels.traversable) << "\n"
                << "  non_traversable: " << idList(labels.non_traversable) << "\n"
                << "  names: {";
            bool first = true;
            for (const auto &[id, name] : labels.names)
            {
                out << (first ? "" : ", ") << id << ": " << quotedYaml(name);
                first = false;
            }
            out << "}\n";
        }
    }  // namespace

    DriveSpec readDriveYaml(const std::string &path)
    {
        const YamlFields document(loadYamlFile(path), path);
        document.rejectUnknownKeys({"format", "name", "vehicle", "lidar", "cameras", "frames", "poses", "pose_max_gap",
                                    "gt", "world_gt", "point_labels"});
        readFormat(document);
        DriveSpec spec;
        spec.name = document.requireString("name");
        spec.vehicle = readVehicle(document.requireMapping("vehicle"));
        spec.lidar = readLidar(document.requireMapping("lidar"));
        spec.cameras = readCameras(document, path);
        spec.frames_file = document.requireString("frames");
        spec.poses_file = document.requireString("poses");
        spec.pose_max_gap = document.optionalNumber("pose_max_gap").value_or(kDefaultPoseMaxGap);
        if (document.has("gt"))
            spec.gt = readGroundTruth(document.requireMapping("gt"));
        if (document.has("world_gt"))
            spec.world_gt = document.requireString("world_gt");
        if (document.has("point_labels"))
            spec.point_labels = readPointLabels(document.requireMapping("point_labels"));
        throwIfInvalid(spec, path);
        return spec;
    }

    std::string driveYamlText(const DriveSpec &spec)
    {
        std::ostringstream out;
        out << "# Recorded drive in the trav-drive/1 format, written by trav::drive::DriveWriter.\n"
            << "format: " << kDriveFormat << "\n"
            << "name: " << quotedYaml(spec.name) << "\n";
        writeVehicle(out, spec.vehicle);
        out << "lidar:\n"
            << "  folder: " << quotedYaml(spec.lidar.folder) << "\n"
            << "  T_vehicle_lidar: " << numberList(rowMajor(spec.lidar.T_vehicle_lidar)) << "\n";
        out << "cameras:" << (spec.cameras.empty() ? " []" : "") << "\n";
        for (const CameraModel &camera : spec.cameras)
            writeCamera(out, camera);
        out << "frames: " << quotedYaml(spec.frames_file) << "\n"
            << "poses: " << quotedYaml(spec.poses_file) << "\n"
            << "pose_max_gap: " << formatNumber(spec.pose_max_gap) << "\n";
        if (spec.gt)
            out << "gt:\n  folder: " << quotedYaml(spec.gt->folder) << "\n";
        if (spec.world_gt)
            out << "world_gt: " << quotedYaml(*spec.world_gt) << "\n";
        if (spec.point_labels)
            writePointLabels(out, *spec.point_labels);
        return out.str();
    }
}  // namespace trav::drive::detail
