#pragma once
/// \file
/// \brief Traversable labels from the vehicle's own wheel tracks (the method paper, section III-B, eq. 4):
/// the ground the wheels touched at past and future poses, drawn into the BEV of the current frame.

#include "trav/drive/PoseTrack.h"
#include "trav/drive/VehicleGeometry.h"
#include "trav/labels/LabelGrid.h"

#include <Eigen/Geometry>
#include <opencv2/core.hpp>

#include <array>
#include <cstddef>
#include <optional>
#include <string>
#include <vector>

namespace trav::labels
{
    /// \brief The four wheel contact points J of one pose [m], in VehicleGeometry::wheelContactPoints()
    /// order (rear-left, rear-right, front-left, front-right).
    using WheelContacts = std::array<Eigen::Vector3d, 4>;

    /// \brief Eq. 4: J^{tau,t} = ([R|T]^t)^-1 [R|T]^tau J, a point J given in the vehicle frame at time tau
    /// expressed in the vehicle frame at time t.
    /// \param T_odom_vehicle_t the pose [R|T]^t (translation [m]) \param T_odom_vehicle_tau the pose [R|T]^tau
    /// \param J_at_tau the point in the vehicle frame at tau [m]
    Eigen::Vector3d contactPointAtFrame(const Eigen::Isometry3d &T_odom_vehicle_t,
                                        const Eigen::Isometry3d &T_odom_vehicle_tau, const Eigen::Vector3d &J_at_tau);

    /// \brief Eq. 4 for all four contact points.
    WheelContacts contactPointsAtFrame(const Eigen::Isometry3d &T_odom_vehicle_t,
                                       const Eigen::Isometry3d &T_odom_vehicle_tau, const WheelContacts &J);

    /// \brief Options of WheelTrackLabeller. The window ends at whichever limit (time or path length) comes
    /// first, and at a gap of the pose track (PoseTrack::poseAt() without a pose): tracks never jump a gap.
    struct WheelTrackOptions
    {
        double past_seconds = 60.0;     ///< how far back in time poses are used [s], >= 0
        double future_seconds = 60.0;   ///< how far ahead in time poses are used [s], >= 0
        double past_distance = 45.0;    ///< path length of the vehicle origin back from t [m], >= 0
        double future_distance = 45.0;  ///< path length of the vehicle origin ahead of t [m], >= 0
        /// \brief The largest step [m] of any wheel contact point between successive samples of the
        /// trajectory (> 0; at most half a cell keeps tracks continuous through turns).
        double sample_step = 0.05;
        /// \brief At most this many trajectory samples per direction (a guard against huge windows), > 0.
        std::size_t max_samples = 200000;

        /// \brief Empty when valid, else what is wrong, naming the option.
        std::string validate() const;
    };

    /// \brief The wheel contact points of the poses around t, expressed in the vehicle frame at t (eq. 4).
    struct WheelTracks
    {
        std::vector<double> stamps;          ///< the sample times tau [s], increasing; t is one of them
        std::vector<WheelContacts> contacts;  ///< J^{tau,t} per sample [m]
    };

    /// \brief The traversable cells of one frame from the wheel tracks.
    struct WheelTrackLabels
    {
        /// \brief grid-sized CV_8UC1: 255 where a wheel strip covers an observed cell, 0 elsewhere.
        cv::Mat traversable;
        bool has_pose = false;         ///< false: the track has no pose at t; `traversable` is all 0
        std::size_t samples = 0;       ///< trajectory samples used (0 without a pose)
        std::size_t labelled_cells = 0;      ///< cells set in `traversable`
        std::size_t unobserved_cells = 0;    ///< cells a strip covered that the observed mask excluded
    };

    /// \brief Draws the wheel tracks of a vehicle into the BEV of a frame.
    ///
    /// For the frame at time t, the trajectory is sampled backwards and forwards from t (options), so that
    /// no wheel contact point moves more than `sample_step` between successive samples; each sample's four
    /// contact points are brought into the vehicle frame at t with eq. 4. Each wheel's successive contact
    /// positions are joined by a strip as wide as the wheel (VehicleGeometry::wheel_width), drawn in (x, y)
    /// (the height is ignored: the BEV is a top view). A cell is covered by a strip when its centre lies
    /// within wheel_width / 2 of the segment between two successive contact positions, or when that
    /// segment (the wheel's centre line) crosses the cell: the first rule gives the width, the second keeps
    /// a track continuous when the wheel is narrower than a cell. Only observed cells are labelled.
    class WheelTrackLabeller
    {
    public:
        /// \throws InputError when the vehicle or the options are invalid (naming the field).
        explicit WheelTrackLabeller(const drive::VehicleGeometry &vehicle, const WheelTrackOptions &options = {},
                                    const LabelGrid &grid = LabelGrid());

        /// \brief The contact points of the sampled trajectory around `stamp` in the vehicle frame at
        /// `stamp`, or std::nullopt when `poses` has no pose at `stamp`.
        std::optional<WheelTracks> tracks(const drive::PoseTrack &poses, double stamp) const;

        /// \brief The traversable cells of the frame at `stamp` [s].
        /// \param observed grid-sized CV_8UC1 mask: a cell is observed when its value is not 0 (the BEV
        /// writes 255 for observed cells).
        /// \return without a pose at `stamp`: has_pose false and no labels (not an error).
        /// \throws InputError when `observed` is not a grid-sized CV_8UC1 image.
        WheelTrackLabels label(const drive::PoseTrack &poses, double stamp, const cv::Mat &observed) const;

        /// \brief Draws the wheel strips of `tracks` (unmasked): grid-sized CV_8UC1, 255 under a strip.
        cv::Mat rasterise(const WheelTracks &tracks) const;

        const LabelGrid &grid() const
        {
            return grid_;
        }

    private:
        drive::VehicleGeometry vehicle_;
        WheelTrackOptions options_;
        LabelGrid grid_;
    };
}  // namespace trav::labels
