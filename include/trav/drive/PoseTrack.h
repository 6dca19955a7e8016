#pragma once
/// \file
/// \brief The vehicle's trajectory (T_odom_vehicle over time) and its interpolation as trav-drive/1
/// defines it.

#include <Eigen/Geometry>

#include <cstddef>
#include <optional>
#include <vector>

namespace trav::drive
{
    /// \brief Default of drive.yaml's `pose_max_gap` [s].
    constexpr double kDefaultPoseMaxGap = 0.5;

    /// \brief Stamped poses T_odom_vehicle (translation [m]) with strictly increasing stamps [s].
    class PoseTrack
    {
    public:
        /// \brief An empty track: poseAt() is always std::nullopt.
        PoseTrack() = default;

        /// \brief A track of `poses[i]` at `stamps[i]`.
        /// \param max_gap [s], >= 0: no pose is interpolated between two poses farther apart than this.
        /// \throws InputError when the sizes differ, a stamp is not finite, the stamps are not strictly
        /// increasing, max_gap is negative or not finite, or a rotation is not orthonormal to 1e-6
        /// (orthonormalityError()).
        PoseTrack(std::vector<double> stamps, std::vector<Eigen::Isometry3d> poses,
                  double max_gap = kDefaultPoseMaxGap);

        /// \brief The pose at `stamp` [s]: exactly `poses[i]` when `stamp == stamps[i]`; between two poses,
        /// linear interpolation of the translation and slerp of the rotation, unless they are more than
        /// max_gap apart; std::nullopt outside [first stamp, last stamp], in such a gap, for an empty
        /// track, or for a non-finite stamp.
        std::optional<Eigen::Isometry3d> poseAt(double stamp) const;

        const std::vector<double> &stamps() const
        {
            return stamps_;
        }
        const std::vector<Eigen::Isometry3d> &poses() const
        {
            return poses_;
        }
        /// \brief The longest gap [s] interpolated across.
        double maxGap() const
        {
            return max_gap_;
        }
        std::size_t size() const
        {
            return stamps_.size();
        }
        bool empty() const
        {
            return stamps_.empty();
        }

    private:
        std::vector<double> stamps_;
        std::vector<Eigen::Isometry3d> poses_;
        double max_gap_ = kDefaultPoseMaxGap;
    };
}  // namespace trav::drive
