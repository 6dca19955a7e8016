#include "trav/drive/DriveSpec.h"

#include "Text.h"

#include "trav/drive/RigidTransform.h"

#include <algorithm>
#include <cmath>
#include <set>

namespace trav::drive
{
    namespace
    {
        std::string pathProblem(const std::string &field, const std::string &path)
        {
            const std::string problem = detail::relativePathProblem(path);
            return problem.empty() ? "" : field + ": " + problem;
        }

        std::string camerasProblem(const std::vector<CameraModel> &cameras)
        {
            std::set<std::string> names;
            for (std::size_t i = 0; i < cameras.size(); ++i)
            {
                const std::string field = "cameras[" + std::to_string(i) + "]";
                if (const std::string problem = cameras[i].validate(); !problem.empty())
                    return field + "." + problem;
                if (!names.insert(cameras[i].name).second)
                    return field + ".name: '" + cameras[i].name + "' is used by another camera";
            }
            return "";
        }

        std::string pointLabelsProblem(const PointLabelSpec &labels)
        {
            if (std::string problem = pathProblem("point_labels.folder", labels.folder); !problem.empty())
                return problem;
            for (const std::uint16_t id : labels.traversable)
                if (std::find(labels.non_traversable.begin(), labels.non_traversable.end(), id) !=
                    labels.non_traversable.end())
                    return "point_labels: class id " + std::to_string(id) +
                           " is both traversable and non_traversable";
            return "";
        }

        std::string lidarProblem(const LidarSpec &lidar)
        {
            if (std::string problem = pathProblem("lidar.folder", lidar.folder); !problem.empty())
                return problem;
            if (!isRigid(lidar.T_vehicle_lidar))
                return "lidar.T_vehicle_lidar: not a rigid transform";
            return "";
        }

        std::string filesProblem(const DriveSpec &spec)
        {
            if (std::string problem = pathProblem("frames", spec.frames_file); !problem.empty())
                return problem;
            if (std::string problem = pathProblem("poses", spec.poses_file); !problem.empty())
                return problem;
            if (spec.gt)
                if (std::string problem = pathProblem("gt.folder", spec.gt->folder); !problem.empty())
                    return problem;
            if (spec.world_gt)
                return pathProblem("world_gt", *spec.world_gt);
            return "";
        }
    }  // namespace

    const CameraModel *DriveSpec::camera(const std::string &camera_name) const
    {
        const auto it = std::find_if(cameras.begin(), cameras.end(),
                                     [&](const CameraModel &c) { return c.name == camera_name; });
        return it == cameras.end() ? nullptr : &*it;
    }

    std::string DriveSpec::validate() const
    {
        if (name.empty() || name.find_first_of("\n\r") != std::string::npos)
            return "name: must be non-empty and on one line";
        if (std::string problem = vehicle.validate(); !problem.empty())
            return "vehicle." + problem;
        if (std::string problem = lidarProblem(lidar); !problem.empty())
            return problem;
        if (std::string problem = camerasProblem(cameras); !problem.empty())
            return problem;
        if (std::string problem = filesProblem(*this); !problem.empty())
            return problem;
        if (!std::isfinite(pose_max_gap) || pose_max_gap < 0.0)
            return "pose_max_gap: must be a finite number >= 0 [s], got " + detail::formatNumber(pose_max_gap);
        if (point_labels)
            return pointLabelsProblem(*point_labels);
        return "";
    }
}  // namespace trav::drive
