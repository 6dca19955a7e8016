#include "trav/labels/WheelTrackLabeller.h"

#include "StripRaster.h"

#include "trav/core/Error.h"

#include <algorithm>
#include <cmath>
#include <utility>

namespace trav::labels
{
    namespace
    {
        struct PoseSample
        {
            double stamp = 0.0;
            Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
        };

        /// How far one pose sample reaches in one direction.
        struct DirectionLimits
        {
            int direction = 1;        ///< +1 future, -1 past
            double seconds = 0.0;     ///< [s]
            double distance = 0.0;    ///< path length of the vehicle origin [m]
        };

        std::string nonNegativeProblem(const char *name, double value)
        {
            if (!std::isfinite(value) || value < 0.0)
                return std::string(name) + ": must be a finite number >= 0, got " + std::to_string(value);
            return "";
        }

        double largestContactRadius(const WheelContacts &contacts)
        {
            double radius = 0.0;
            for (const Eigen::Vector3d &contact : contacts)
                radius = std::max(radius, contact.norm());
            return radius;
        }

        /// An upper bound of how far any contact point moves between two poses, interpolated linearly in
        /// translation and by slerp in rotation [m].
        double contactMotionBound(const Eigen::Isometry3d &from, const Eigen::Isometry3d &to, double contact_radius)
        {
            const Eigen::AngleAxisd turn(from.linear().transpose() * to.linear());
            return (to.translation() - from.translation()).norm() + std::abs(turn.angle()) * contact_radius;
        }

        /// The interval ends visited from `stamp` in one direction: the pose stamps strictly beyond it within
        /// the time limit, then the limit itself (clipped to the track's span).
        std::vector<double> intervalEnds(const drive::PoseTrack &poses, double stamp, const DirectionLimits &limits)
        {
            const std::vector<double> &stamps = poses.stamps();
            const double limit = stamp + limits.direction * limits.seconds;
            const double end = std::clamp(limit, stamps.front(), stamps.back());
            std::vector<double> ends;
            if (limits.direction > 0)
            {
                for (auto it = std::upper_bound(stamps.begin(), stamps.end(), stamp); it != stamps.end() && *it < end; ++it)
                    ends.push_back(*it);
            }
            else
            {
                auto it = std::lower_bound(stamps.begin(), stamps.end(), stamp);
                while (it != stamps.begin() && *(it - 1) > end)
                    ends.push_back(*--it);
            }
            if (limits.direction * (end - stamp) > 0.0)
                ends.push_back(end);
            return ends;
        }

        /// Samples the trajectory from `start` in one direction, so that no contact point moves more than
        /// `step` between samples; stops at the time and distance limits, at a gap of the track and after
        /// `max_samples` samples. `start` itself is not included.
        std::vector<PoseSample> sampleDirection(const drive::PoseTrack &poses, const PoseSample &start,
                                                const DirectionLimits &limits, const WheelTrackOptions &options,
                                                double contact_radius)
        {
            std::vector<PoseSample> samples;
            PoseSample previous = start;
            double travelled = 0.0;
            for (const double end : intervalEnds(poses, start.stamp, limits))
            {
                const std::optional<Eigen::Isometry3d> end_pose = poses.poseAt(end);
                if (!end_pose || !poses.poseAt(0.5 * (previous.stamp + end)))
                    return samples;  // a gap of the track: the wheels' path across it is not known
                const double motion = contactMotionBound(previous.pose, *end_pose, contact_radius);
                const int steps = std::max(1, static_cast<int>(std::ceil(std::min(motion / options.sample_step, 1e7))));
                const double interval_start = previous.stamp;
                for (int k = 1; k <= steps; ++k)
                {
                    const double stamp = k == steps ? end : interval_start + (end - interval_start) * k / steps;
                    const std::optional<Eigen::Isometry3d> pose = poses.poseAt(stamp);
                    if (!pose)
                        return samples;
                    travelled += (pose->translation() - previous.pose.translation()).norm();
                    if (travelled > limits.distance || samples.size() >= options.max_samples)
                        return samples;
                    previous = PoseSample{stamp, *pose};
                    samples.push_back(previous);
                }
            }
            return samples;
        }
    }  // namespace

    Eigen::Vector3d contactPointAtFrame(const Eigen::Isometry3d &T_odom_vehicle_t,
                                        const Eigen::Isometry3d &T_odom_vehicle_tau, const Eigen::Vector3d &J_at_tau)
    {
        return T_odom_vehicle_t.inverse() * (T_odom_vehicle_tau * J_at_tau);
    }

    WheelContacts contactPointsAtFrame(const Eigen::Isometry3d &T_odom_vehicle_t,
                                       const Eigen::Isometry3d &T_odom_vehicle_tau, const WheelContacts &J)
    {
        const Eigen::Isometry3d T_t_tau = T_odom_vehicle_t.inverse() * T_odom_vehicle_tau;
        WheelContacts moved;
        for (std::size_t i = 0; i < J.size(); ++i)
            moved[i] = T_t_tau * J[i];
        return moved;
    }

    std::string WheelTrackOptions::validate() const
    {
        const std::pair<const char *, double> limits[] = {{"past_seconds", past_seconds},
                                                          {"future_seconds", future_seconds},
                                                          {"past_distance", past_distance},
                                                          {"future_distance", future_distance}};
        for (const auto &[name, value] : limits)
            if (std::string problem = nonNegativeProblem(name, value); !problem.empty())
                return problem;
        if (!std::isfinite(sample_step) || sample_step <= 0.0)
            return "sample_step: must be a finite number > 0, got " + std::to_string(sample_step);
        if (max_samples == 0)
            return "max_samples: must be > 0";
        return "";
    }

    WheelTrackLabeller::WheelTrackLabeller(const drive::VehicleGeometry &vehicle, const WheelTrackOptions &options,
                                           const LabelGrid &grid)
        : vehicle_(vehicle), options_(options), grid_(grid)
    {
        throwIfInvalid(vehicle, "wheel tracks: vehicle");
        throwIfInvalid(options, "wheel tracks");
    }

    std::optional<WheelTracks> WheelTrackLabeller::tracks(const drive::PoseTrack &poses, double stamp) const
    {
        const std::optional<Eigen::Isometry3d> pose_t = poses.poseAt(stamp);
        if (!pose_t)
            return std::nullopt;
        const WheelContacts J = vehicle_.wheelContactPoints();
        const double radius = largestContactRadius(J);
        const PoseSample start{stamp, *pose_t};
        std::vector<PoseSample> past = sampleDirection(
            poses, start, DirectionLimits{-1, options_.past_seconds, options_.past_distance}, options_, radius);
        const std::vector<PoseSample> future = sampleDirection(
            poses, start, DirectionLimits{+1, options_.future_seconds, options_.future_distance}, options_, radius);

        std::reverse(past.begin(), past.end());
        past.push_back(start);
        past.insert(past.end(), future.begin(), future.end());
        WheelTracks tracks;
        tracks.stamps.reserve(past.size());
        tracks.contacts.reserve(past.size());
        for (const PoseSample &sample : past)
        {
            tracks.stamps.push_back(sample.stamp);
            tracks.contacts.push_back(contactPointsAtFrame(*pose_t, sample.pose, J));
        }
        return tracks;
    }

    cv::Mat WheelTrackLabeller::rasterise(const WheelTracks &tracks) const
    {
        cv::Mat mask = grid_.makeImage(0);
        const double half_width = 0.5 * vehicle_.wheel_width / grid_.resolution();
        const auto uvOf = [this](const Eigen::Vector3d &p) { return grid_.cellCoordinates(p.x(), p.y()); };
        for (std::size_t wheel = 0; wheel < 4; ++wheel)
        {
            for (std::size_t k = 0; k < tracks.contacts.size(); ++k)
            {
                const std::size_t next = std::min(k + 1, tracks.contacts.size() - 1);
                detail::drawStrip(mask, uvOf(tracks.contacts[k][wheel]), uvOf(tracks.contacts[next][wheel]),
                                  half_width);
            }
        }
        return mask;
    }

    WheelTrackLabels WheelTrackLabeller::label(const drive::PoseTrack &poses, double stamp, const cv::Mat &observed) const
    {
        grid_.requireImage(observed, "wheel tracks: observed mask");
        WheelTrackLabels result;
        result.traversable = grid_.makeImage(0);
        const std::optional<WheelTracks> sampled = tracks(poses, stamp);
        if (!sampled)
            return result;
        result.has_pose = true;
        result.samples = sampled->stamps.size();
        const cv::Mat covered = rasterise(*sampled);
        for (int row = 0; row < covered.rows; ++row)
        {
            const auto *strip = covered.ptr<std::uint8_t>(row);
            const auto *seen = observed.ptr<std::uint8_t>(row);
            auto *out = result.traversable.ptr<std::uint8_t>(row);
            for (int col = 0; col < covered.cols; ++col)
            {
                if (strip[col] == 0)
                    continue;
                if (seen[col] == 0)
                {
                    ++result.unobserved_cells;
                    continue;
                }
                out[col] = 255;
                ++result.labelled_cells;
            }
        }
        return result;
    }
}  // namespace trav::labels
