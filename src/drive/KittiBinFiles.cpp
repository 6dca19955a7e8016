#include "SweepFiles.h"

#include "trav/core/Error.h"
#include "trav/core/InputLimits.h"

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <limits>
#include <vector>

namespace trav::drive::detail
{
    namespace
    {
        constexpr std::size_t kFloatsPerPoint = 4;
        constexpr std::size_t kBytesPerPoint = kFloatsPerPoint * sizeof(float);

        std::size_t fileSizeOf(const std::string &path)
        {
            std::error_code error;
            if (!std::filesystem::is_regular_file(path, error))
                throw InputError(path + ": missing sweep file");
            const std::uintmax_t size = std::filesystem::file_size(path, error);
            if (error)
                throw InputError(path + ": cannot read the sweep file: " + error.message());
            return static_cast<std::size_t>(size);
        }

        std::vector<float> readFloats(const std::string &path, std::size_t count)
        {
            std::vector<float> values(count);
            std::ifstream in(path, std::ios::binary);
            in.read(reinterpret_cast<char *>(values.data()), static_cast<std::streamsize>(count * sizeof(float)));
            if (!in || in.gcount() != static_cast<std::streamsize>(count * sizeof(float)))
                throw InputError(path + ": cannot read the sweep file");
            return values;
        }

        void requireWithinPointLimit(const std::string &path, std::size_t points)
        {
            if (points > static_cast<std::size_t>(limits::kMaxPointsPerSweep))
                throw InputError(path + ": " + std::to_string(points) + " points is more than the limit of " +
                                 std::to_string(limits::kMaxPointsPerSweep) + " points (limits::kMaxPointsPerSweep)");
        }
    }  // namespace

    std::size_t kittiBinPointCount(const std::string &path)
    {
        const std::size_t size = fileSizeOf(path);
        if (size % kBytesPerPoint != 0)
            throw InputError(path + ": truncated KITTI .bin sweep: " + std::to_string(size) +
                             " bytes is not a multiple of 16 (float32 x y z intensity per point)");
        return size / kBytesPerPoint;
    }

    PointCloud readKittiBin(const std::string &path)
    {
        const std::size_t points = kittiBinPointCount(path);
        requireWithinPointLimit(path, points);
        const std::vector<float> values = readFloats(path, points * kFloatsPerPoint);
        PointCloud cloud;
        cloud.raw_point_count = points;
        cloud.xyz.reserve(points);
        cloud.intensity.reserve(points);
        cloud.source_index.reserve(points);
        for (std::size_t i = 0; i < points; ++i)
        {
            const float *point = &values[i * kFloatsPerPoint];
            const Eigen::Vector3f xyz(point[0], point[1], point[2]);
            if (!xyz.allFinite())
            {
                ++cloud.skipped_non_finite;
                continue;
            }
            cloud.xyz.push_back(xyz);
            cloud.intensity.push_back(point[3]);
            cloud.source_index.push_back(static_cast<std::uint32_t>(i));
        }
        return cloud;
    }

    void writeKittiBin(const std::string &temp_path, const std::string &target, const PointCloud &cloud)
    {
        if (cloud.intensity.size() != cloud.size())
            throw InputError(target + ": a KITTI .bin sweep needs an intensity per point");
        if (!cloud.ring.empty() || !cloud.t.empty())
            throw InputError(target + ": a KITTI .bin sweep cannot store ring or t (write PCD instead)");
        std::vector<float> values;
        values.reserve(cloud.size() * kFloatsPerPoint);
        for (std::size_t i = 0; i < cloud.size(); ++i)
            values.insert(values.end(), {cloud.xyz[i].x(), cloud.xyz[i].y(), cloud.xyz[i].z(), cloud.intensity[i]});
        std::ofstream out(temp_path, std::ios::binary | std::ios::trunc);
        out.write(reinterpret_cast<const char *>(values.data()),
                  static_cast<std::streamsize>(values.size() * sizeof(float)));
        out.close();
        if (!out)
            throw InputError(target + ": cannot write the sweep file");
    }
}  // namespace trav::drive::detail
