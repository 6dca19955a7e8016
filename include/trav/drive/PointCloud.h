#pragma once
/// \file
/// \brief trav's own point cloud type (no PCL in public headers): one LiDAR sweep's finite points in the
/// LiDAR frame, with the fields the file had.

#include <Eigen/Core>

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace trav::drive
{
    /// \brief The finite points of one sweep. Every per-point vector is either empty (the file had no
    /// such field) or as long as `xyz`.
    ///
    /// Non-finite points (NaN / inf in x, y or z) are skipped when a sweep is loaded; `source_index[i]` is
    /// the index of point i in the file, so per-point data kept in file order (e.g. SemanticKITTI labels,
    /// Drive::loadPointLabels()) stays aligned: the label of point i is `labels[source_index[i]]`
    /// (selectBySourceIndex()).
    struct PointCloud
    {
        std::vector<Eigen::Vector3f> xyz;  ///< positions in the LiDAR frame [m]
        std::vector<float> intensity;      ///< return intensity (sensor units); empty when absent
        std::vector<std::uint16_t> ring;   ///< laser ring (channel) index; empty when absent
        /// \brief Per-point time as the file stores it (converted to float); empty when absent. Ouster
        /// drivers write nanoseconds since the start of the sweep.
        std::vector<float> t;
        /// \brief Index of each point in the file; empty for a cloud that was not loaded from a file.
        std::vector<std::uint32_t> source_index;
        std::size_t raw_point_count = 0;     ///< points in the file, finite or not
        std::size_t skipped_non_finite = 0;  ///< points of the file skipped because x, y or z was NaN / inf

        /// \brief The number of (finite) points.
        std::size_t size() const
        {
            return xyz.size();
        }
        /// \brief Empty when every per-point vector is empty or as long as `xyz` and every position is
        /// finite, else what is wrong.
        std::string validate() const;
    };

    /// \brief The elements of `per_raw_point` (one per point of the file, e.g. labels) for the points of
    /// `cloud`: result[i] = per_raw_point[cloud.source_index[i]].
    /// \throws InputError when `cloud.source_index` is empty or `per_raw_point` does not have
    /// `cloud.raw_point_count` elements.
    std::vector<std::uint32_t> selectBySourceIndex(const PointCloud &cloud,
                                                   const std::vector<std::uint32_t> &per_raw_point);
}  // namespace trav::drive
