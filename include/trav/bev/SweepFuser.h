#pragma once
/// \file
/// \brief Fusing coloured sweeps over time with odometry (the method paper's eq. 2 and 3) in the odom
/// frame, with bounded memory.

#include "trav/bev/BevGeometry.h"
#include "trav/bev/BevOptions.h"
#include "trav/bev/ColouredCloud.h"

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <cstddef>
#include <cstdint>
#include <limits>
#include <memory>
#include <vector>

namespace trav::bev
{
    /// \brief The stamp of a sweep added without one: only max_age_sweeps ages it.
    inline constexpr double kNoStamp = std::numeric_limits<double>::quiet_NaN();

    /// \brief The fused cloud P_Odom of eq. 2-3, kept in the odom frame as voxels.
    ///
    /// add() is eq. 3 applied to eq. 2's union: the new sweep's points, moved into the odom frame with
    /// T_odom_vehicle (and T_vehicle_points), are merged into the fused cloud; inVehicleFrame(T) is eq. 2's
    /// R^T (P_Odom - T), the fused cloud as the vehicle at pose T sees it.
    ///
    /// Voxel filter: each voxel (edge voxel_size, aligned to multiples of it in the odom frame, like PCL's
    /// VoxelGrid) keeps the running mean of the positions of its points (float; exact for one point), the
    /// running mean of the colours of its coloured points, and the sweep that last added a point. A fused
    /// cloud holds one point per live voxel. Storage: tiles of 16 x 16 voxel columns, each with its own
    /// index; a sweep's points are sorted by tile before they go in, so that the work goes tile by tile
    /// (cache-friendly), and the output is grouped by tile.
    ///
    /// Bounded by distance and memory. A voxel is live while it lies within crop_radius of the vehicle
    /// (horizontally, at the last add()) and, where those limits are set (by default they are not), was
    /// observed in the last max_age_sweeps sweeps and, for sweeps with stamps, within max_age_s of the newest
    /// one: so the terrain seen around the vehicle stays in the fused cloud however slowly it drives. Only live voxels are output, and an expired voxel observed again
    /// starts afresh. Expired voxels are removed lazily (a tile with no live voxel or out of range at once,
    /// the others within 8 sweeps), and at most max_voxels are stored, live or not: when a sweep's points
    /// might not fit, the expired ones are removed, then the oldest sweeps' voxels, until they do (a sweep
    /// with more new voxels than max_voxels keeps the first ones). New points beyond crop_radius are
    /// ignored, as are odom coordinates beyond 2^35 voxels horizontally or 2^23 voxels vertically.
    ///
    /// One SweepFuser per thread (const methods may run together).
    class SweepFuser
    {
    public:
        /// \throws InputError when options.validate() fails.
        explicit SweepFuser(const BevOptions &options = {});
        ~SweepFuser();
        SweepFuser(SweepFuser &&) noexcept;
        SweepFuser &operator=(SweepFuser &&) noexcept;

        /// \brief Adds a sweep given in the vehicle frame at pose T_odom_vehicle (translation [m]).
        /// \param stamp [s], or kNoStamp; stamps of successive sweeps should not decrease.
        void add(const ColouredCloud &points_vehicle, const Eigen::Isometry3d &T_odom_vehicle, double stamp = kNoStamp);

        /// \brief Adds a sweep given in another frame (e.g. the LiDAR's): point p is at
        /// T_odom_vehicle * T_vehicle_points * p. `colours` is as long as `xyz`, or empty (no colour).
        /// \throws InputError when `colours` is neither empty nor as long as `xyz`.
        void add(const std::vector<Eigen::Vector3f> &xyz, const std::vector<PointColour> &colours,
                 const Eigen::Isometry3d &T_odom_vehicle, const Eigen::Isometry3d &T_vehicle_points,
                 double stamp = kNoStamp);

        /// \brief The live fused points in the frame of the vehicle at T_odom_vehicle (eq. 2), grouped by
        /// tile. A point's colour is its voxel's mean colour, rounded; its `camera` is the camera index when
        /// every colour of the voxel came from that camera, kFusedColour when from several, kNoCamera when
        /// the voxel has none.
        /// \param within when given, only the points inside the grid's extent (|x| <= halfExtentX(),
        /// |y| <= halfExtentY() in the vehicle frame): less to copy and rasterise.
        ColouredCloud inVehicleFrame(const Eigen::Isometry3d &T_odom_vehicle, const BevGeometry *within = nullptr) const;
        /// \brief inVehicleFrame() into `out`, reusing its storage.
        void inVehicleFrame(const Eigen::Isometry3d &T_odom_vehicle, ColouredCloud &out,
                            const BevGeometry *within = nullptr) const;
        /// \brief The live fused points in the odom frame (eq. 3's P_Odom).
        ColouredCloud inOdomFrame() const;

        /// \brief The number of live fused points (voxels). Counts them: O(stored voxels).
        std::size_t size() const;
        /// \brief Voxels stored, live or expired; never more than max_voxels.
        std::size_t storedVoxels() const;
        /// \brief Sweeps added since construction or clear().
        std::uint32_t sweepCount() const;
        /// \brief Bytes allocated for the voxels, their indices and the tiles now (approximately, for the map
        /// of tiles).
        std::size_t memoryBytes() const;
        /// \brief A bound on memoryBytes() that holds whatever is added, from the options alone.
        std::size_t memoryBound() const;
        /// \brief Forgets every point.
        void clear();

    private:
        struct Impl;
        std::unique_ptr<Impl> impl_;
    };
}  // namespace trav::bev
