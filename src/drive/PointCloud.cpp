#include "trav/drive/PointCloud.h"

#include "trav/core/Error.h"

#include <algorithm>

namespace trav::drive
{
    namespace
    {
        template <typename T>
        bool emptyOrSized(const std::vector<T> &values, std::size_t size)
        {
            return values.empty() || values.size() == size;
        }
    }  // namespace

    std::string PointCloud::validate() const
    {
        const std::size_t n = xyz.size();
        if (!emptyOrSized(intensity, n) || !emptyOrSized(ring, n) || !emptyOrSized(t, n) ||
            !emptyOrSized(source_index, n))
            return "point cloud: intensity, ring, t and source_index must be empty or have one element per point (" +
                   std::to_string(n) + ")";
        const auto finite = [](const Eigen::Vector3f &p) { return p.allFinite(); };
        if (!std::all_of(xyz.begin(), xyz.end(), finite))
            return "point cloud: positions must be finite";
        return "";
    }

    std::vector<std::uint32_t> selectBySourceIndex(const PointCloud &cloud,
                                                   const std::vector<std::uint32_t> &per_raw_point)
    {
        if (cloud.source_index.size() != cloud.size())
            throw InputError("selectBySourceIndex: the cloud has no source_index (it was not loaded from a file)");
        if (per_raw_point.size() != cloud.raw_point_count)
            throw InputError("selectBySourceIndex: " + std::to_string(per_raw_point.size()) +
                             " values for a sweep of " + std::to_string(cloud.raw_point_count) + " points");
        std::vector<std::uint32_t> selected;
        selected.reserve(cloud.size());
        for (const std::uint32_t index : cloud.source_index)
        {
            if (index >= per_raw_point.size())
                throw InputError("selectBySourceIndex: source index " + std::to_string(index) + " out of range");
            selected.push_back(per_raw_point[index]);
        }
        return selected;
    }
}  // namespace trav::drive
