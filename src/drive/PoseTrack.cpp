#include "trav/drive/PoseTrack.h"

#include "trav/core/Error.h"
#include "trav/drive/RigidTransform.h"

#include <algorithm>
#include <cmath>
#include <string>

namespace trav::drive
{
    namespace
    {
        /// Rotations handed to a PoseTrack must be rotations already (files are re-orthonormalised on
        /// reading): isRigid() only catches garbage.
        void requireValidPoses(const std::vector<double> &stamps, const std::vector<Eigen::Isometry3d> &poses)
        {
            if (stamps.size() != poses.size())
                throw InputError("pose track: " + std::to_string(stamps.size()) + " stamps but " +
                                 std::to_string(poses.size()) + " poses");
            for (std::size_t i = 0; i < stamps.size(); ++i)
            {
                const std::string which = "pose track: pose " + std::to_string(i);
                if (!std::isfinite(stamps[i]))
                    throw InputError(which + ": stamp is not finite");
                if (i > 0 && !(stamps[i] > stamps[i - 1]))
                    throw InputError(which + ": stamp " + std::to_string(stamps[i]) +
                                     " is not greater than the previous one (" + std::to_string(stamps[i - 1]) + ")");
                if (!isRigid(poses[i]))
                    throw InputError(which + ": not a rigid transform (non-finite or non-orthonormal rotation)");
            }
        }

        Eigen::Isometry3d interpolate(const Eigen::Isometry3d &a, const Eigen::Isometry3d &b, double fraction)
        {
            const Eigen::Quaterniond qa(a.linear());
            const Eigen::Quaterniond qb(b.linear());
            Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
            pose.linear() = qa.slerp(fraction, qb).toRotationMatrix();
            pose.translation() = (1.0 - fraction) * a.translation() + fraction * b.translation();
            return pose;
        }
    }  // namespace

    PoseTrack::PoseTrack(std::vector<double> stamps, std::vector<Eigen::Isometry3d> poses, double max_gap)
      : stamps_(std::move(stamps))
      , poses_(std::move(poses))
      , max_gap_(max_gap)
    {
        if (!std::isfinite(max_gap) || max_gap < 0.0)
            throw InputError("pose track: max gap must be a finite number >= 0 [s], got " + std::to_string(max_gap));
        requireValidPoses(stamps_, poses_);
    }

    std::optional<Eigen::Isometry3d> PoseTrack::poseAt(double stamp) const
    {
        if (stamps_.empty() || !std::isfinite(stamp) || stamp < stamps_.front() || stamp > stamps_.back())
            return std::nullopt;
        const auto after = std::upper_bound(stamps_.begin(), stamps_.end(), stamp);
        const std::size_t previous = static_cast<std::size_t>(after - stamps_.begin()) - 1;
        if (stamps_[previous] == stamp)
            return poses_[previous];
        const std::size_t next = previous + 1;
        const double gap = stamps_[next] - stamps_[previous];
        if (gap > max_gap_)
            return std::nullopt;
        const double fraction = (stamp - stamps_[previous]) / gap;
        return interpolate(poses_[previous], poses_[next], fraction);
    }
}  // namespace trav::drive
