// Wheel tracks (eq. 4): contact points of past and future poses in the current vehicle frame, drawn as
// wheel-wide strips, only where the BEV is observed.
#include "trav/core/Error.h"
#include "trav/labels/WheelTrackLabeller.h"

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include <cmath>
#include <set>

namespace trav::labels
{
    namespace
    {
        constexpr double kPi = 3.14159265358979323846;

        Eigen::Isometry3d pose(double x, double y, double yaw)
        {
            Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
            T.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
            T.translation() = Eigen::Vector3d(x, y, 0.0);
            return T;
        }

        /// Poses every `period` seconds from 0 to `duration`, driving along +x at `speed` [m/s].
        drive::PoseTrack straightDrive(double duration, double period, double speed, double max_gap = 0.5)
        {
            std::vector<double> stamps;
            std::vector<Eigen::Isometry3d> poses;
            for (double t = 0.0; t <= duration + 1e-9; t += period)
            {
                stamps.push_back(t);
                poses.push_back(pose(speed * t, 0.0, 0.0));
            }
            return drive::PoseTrack(stamps, poses, max_gap);
        }

        drive::VehicleGeometry car(double track_width = 1.6, double wheel_width = 0.3)
        {
            drive::VehicleGeometry vehicle;
            vehicle.wheelbase = 2.8;
            vehicle.track_width = track_width;
            vehicle.wheel_width = wheel_width;
            return vehicle;
        }

        cv::Mat allObserved()
        {
            return LabelGrid().makeImage(255);
        }

        /// The columns set in `row` of `mask`.
        std::set<int> columnsOf(const cv::Mat &mask, int row)
        {
            std::set<int> columns;
            for (int col = 0; col < mask.cols; ++col)
                if (mask.at<std::uint8_t>(row, col) != 0)
                    columns.insert(col);
            return columns;
        }

        TEST(WheelTrackEq4, TranslationOnly)
        {
            // At tau the vehicle is 3 m further ahead: its rear-left wheel lies 3 m ahead of where it is now.
            const Eigen::Vector3d J(0.0, 0.8, 0.0);
            const Eigen::Vector3d moved = contactPointAtFrame(pose(0.0, 0.0, 0.0), pose(3.0, 0.0, 0.0), J);
            EXPECT_TRUE(moved.isApprox(Eigen::Vector3d(3.0, 0.8, 0.0), 1e-12));
        }

        TEST(WheelTrackEq4, TranslationAndYawByHand)
        {
            // [R|T]^t: at (10, 5) facing +y (yaw 90 deg); [R|T]^tau: 2 m further along world +x, same heading.
            // J = (1, 0.5, 0) at tau is world (12, 5) + R(90)(1, 0.5) = (11.5, 6); in the frame at t that is
            // R(-90)((11.5, 6) - (10, 5)) = R(-90)(1.5, 1) = (1, -1.5): world +x is the vehicle's right.
            const Eigen::Vector3d moved =
                contactPointAtFrame(pose(10.0, 5.0, kPi / 2), pose(12.0, 5.0, kPi / 2), Eigen::Vector3d(1.0, 0.5, 0.0));
            EXPECT_NEAR(moved.x(), 1.0, 1e-12);
            EXPECT_NEAR(moved.y(), -1.5, 1e-12);
            EXPECT_NEAR(moved.z(), 0.0, 1e-12);
        }

        TEST(WheelTrackEq4, YawAtTauTurnsTheContactPoints)
        {
            // At tau the vehicle stands where it is now but turned by 90 deg to the left: its front-left wheel
            // (2.8, 0.8) lies at R(90)(2.8, 0.8) = (-0.8, 2.8).
            const WheelContacts J = car().wheelContactPoints();
            const WheelContacts moved = contactPointsAtFrame(pose(4.0, -2.0, 0.3), pose(4.0, -2.0, 0.3 + kPi / 2), J);
            EXPECT_TRUE(moved[2].isApprox(Eigen::Vector3d(-0.8, 2.8, 0.0), 1e-12));
            EXPECT_TRUE(moved[0].isApprox(Eigen::Vector3d(-0.8, 0.0, 0.0), 1e-12));
        }

        TEST(WheelTrackLabeller, SamplesPastAndFutureWithinTheWindow)
        {
            WheelTrackOptions options;
            options.past_seconds = 3.0;
            options.future_seconds = 2.0;
            const WheelTrackLabeller labeller(car(), options);
            const std::optional<WheelTracks> tracks = labeller.tracks(straightDrive(20.0, 0.1, 1.0), 10.0);
            ASSERT_TRUE(tracks);
            EXPECT_NEAR(tracks->stamps.front(), 7.0, 1e-9);
            EXPECT_NEAR(tracks->stamps.back(), 12.0, 1e-9);
            // The sample at t itself is J.
            bool has_t = false;
            for (std::size_t k = 0; k < tracks->stamps.size(); ++k)
                if (tracks->stamps[k] == 10.0)
                {
                    has_t = true;
                    EXPECT_TRUE(tracks->contacts[k][0].isApprox(car().wheelContactPoints()[0], 1e-9));
                }
            EXPECT_TRUE(has_t);
            for (std::size_t k = 1; k < tracks->contacts.size(); ++k)
                for (int wheel = 0; wheel < 4; ++wheel)
                    EXPECT_LE((tracks->contacts[k][wheel] - tracks->contacts[k - 1][wheel]).norm(), 0.05 + 1e-9);
            EXPECT_NEAR(tracks->contacts.front()[0].x(), -3.0, 1e-9);  // 3 s ago, 3 m behind
        }

        TEST(WheelTrackLabeller, DistanceLimitsTheWindow)
        {
            WheelTrackOptions options;
            options.past_distance = 2.0;
            options.future_distance = 4.0;
            const WheelTrackLabeller labeller(car(), options);
            const std::optional<WheelTracks> tracks = labeller.tracks(straightDrive(20.0, 0.5, 2.0), 10.0);
            ASSERT_TRUE(tracks);
            EXPECT_NEAR(tracks->contacts.front()[0].x(), -2.0, 0.06);
            EXPECT_NEAR(tracks->contacts.back()[0].x(), 4.0, 0.06);
        }

        TEST(WheelTrackLabeller, StripsAreAsWideAsTheWheel)
        {
            // Wheels at y = +-0.8 m: the borders between columns 145 | 146 and 153 | 154. A 0.3 m wheel covers
            // the two columns whose centres lie 0.1 m from its centre line; a 0.7 m wheel two more.
            for (const auto &[width, expected] : {std::pair<double, std::set<int>>{0.3, {145, 146, 153, 154}},
                                                  std::pair<double, std::set<int>>{0.7, {144, 145, 146, 147, 152, 153, 154, 155}}})
            {
                const WheelTrackLabeller labeller(car(1.6, width));
                const WheelTrackLabels labels = labeller.label(straightDrive(20.0, 0.1, 1.0), 10.0, allObserved());
                ASSERT_TRUE(labels.has_pose);
                EXPECT_EQ(columnsOf(labels.traversable, 150), expected) << "wheel width " << width;
                EXPECT_EQ(columnsOf(labels.traversable, 100), expected) << "wheel width " << width;  // 10 m ahead
                EXPECT_EQ(labels.labelled_cells, static_cast<std::size_t>(cv::countNonZero(labels.traversable)));
            }
        }

        TEST(WheelTrackLabeller, NarrowWheelsStillLeaveContinuousTracks)
        {
            // A 0.1 m track at y = 0.78 m (column coordinate 146.1): no cell centre lies within 0.05 m of it,
            // but the wheel's centre line crosses column 146 all along.
            const WheelTrackLabeller labeller(car(1.56, 0.1));
            const WheelTrackLabels labels = labeller.label(straightDrive(20.0, 0.1, 1.0), 10.0, allObserved());
            for (int row = 110; row < 190; ++row)
                EXPECT_EQ(columnsOf(labels.traversable, row), (std::set<int>{146, 153})) << "row " << row;
        }

        TEST(WheelTrackLabeller, TurningTracksAreContinuous)
        {
            // A circle of 8 m radius at 2 m/s, poses 1 s apart: far apart, but sampled finely in between.
            std::vector<double> stamps;
            std::vector<Eigen::Isometry3d> poses;
            for (int k = 0; k <= 20; ++k)
            {
                const double angle = 0.25 * k;
                stamps.push_back(k);
                poses.push_back(pose(8.0 * std::sin(angle), 8.0 - 8.0 * std::cos(angle), angle));
            }
            const drive::PoseTrack track(stamps, poses, 2.0);
            drive::VehicleGeometry short_car = car();
            short_car.wheelbase = 0.5;  // front wheels (nearly) in the rear wheels' tracks
            short_car.length = 1.5;
            const WheelTrackLabeller labeller(short_car);
            const WheelTrackLabels labels = labeller.label(track, 10.0, allObserved());
            cv::Mat components;
            EXPECT_EQ(cv::connectedComponents(labels.traversable, components, 8) - 1, 2)
                << "the left and the right wheels each leave one connected track";
        }

        TEST(WheelTrackLabeller, LabelsOnlyObservedCells)
        {
            cv::Mat observed = allObserved();
            observed.colRange(0, 150).setTo(0);  // the left half of the BEV is not observed
            const WheelTrackLabeller labeller(car());
            const WheelTrackLabels labels = labeller.label(straightDrive(20.0, 0.1, 1.0), 10.0, observed);
            EXPECT_EQ(cv::countNonZero(labels.traversable.colRange(0, 150)), 0);
            EXPECT_GT(cv::countNonZero(labels.traversable.colRange(150, 300)), 0);
            EXPECT_EQ(labels.unobserved_cells + labels.labelled_cells,
                      static_cast<std::size_t>(cv::countNonZero(labeller.rasterise(*labeller.tracks(
                          straightDrive(20.0, 0.1, 1.0), 10.0)))));
            EXPECT_GT(labels.unobserved_cells, 0u);
        }

        TEST(WheelTrackLabeller, NoPoseAtTheFrameGivesNoLabelsAndAFlag)
        {
            const WheelTrackLabeller labeller(car());
            const WheelTrackLabels labels = labeller.label(straightDrive(5.0, 0.1, 1.0), 7.0, allObserved());
            EXPECT_FALSE(labels.has_pose);
            EXPECT_EQ(cv::countNonZero(labels.traversable), 0);
            EXPECT_EQ(labels.samples, 0u);
            EXPECT_FALSE(labeller.tracks(drive::PoseTrack(), 0.0));
        }

        TEST(WheelTrackLabeller, TracksStopAtAGapOfThePoses)
        {
            // Poses 0..5 s and 20..25 s, max gap 0.5 s: from t = 3 s the future track ends at 5 s (5 m).
            std::vector<double> stamps;
            std::vector<Eigen::Isometry3d> poses;
            for (double t : {0.0, 1.0, 2.0, 3.0, 4.0, 5.0})
            {
                for (double sub = 0.0; sub < 1.0 - 1e-9 && t + sub <= 5.0; sub += 0.25)
                {
                    stamps.push_back(t + sub);
                    poses.push_back(pose(t + sub, 0.0, 0.0));
                }
            }
            for (double t = 20.0; t <= 25.0; t += 0.25)
            {
                stamps.push_back(t);
                poses.push_back(pose(t, 0.0, 0.0));
            }
            const WheelTrackLabeller labeller(car());
            const std::optional<WheelTracks> tracks = labeller.tracks(drive::PoseTrack(stamps, poses, 0.5), 3.0);
            ASSERT_TRUE(tracks);
            EXPECT_NEAR(tracks->stamps.back(), 5.0, 1e-9);
            EXPECT_NEAR(tracks->contacts.back()[0].x(), 2.0, 1e-9);
        }

        TEST(WheelTrackLabeller, RejectsBadInput)
        {
            const WheelTrackLabeller labeller(car());
            try
            {
                labeller.label(straightDrive(5.0, 0.1, 1.0), 1.0, cv::Mat(300, 200, CV_8UC1, cv::Scalar(255)));
                FAIL() << "expected an InputError";
            }
            catch (const InputError &error)
            {
                EXPECT_NE(std::string(error.what()).find("observed mask: must be 300 x 300 CV_8UC1"), std::string::npos)
                    << error.what();
            }
            EXPECT_THROW(labeller.label(straightDrive(5.0, 0.1, 1.0), 1.0, cv::Mat(300, 300, CV_8UC3)), InputError);

            WheelTrackOptions options;
            options.sample_step = 0.0;
            EXPECT_NE(options.validate().find("sample_step"), std::string::npos);
            EXPECT_THROW(WheelTrackLabeller(car(), options), InputError);
            options = WheelTrackOptions();
            options.past_seconds = -1.0;
            EXPECT_NE(options.validate().find("past_seconds"), std::string::npos);
            drive::VehicleGeometry bad = car();
            bad.wheel_width = 0.0;
            EXPECT_THROW(WheelTrackLabeller(bad, WheelTrackOptions()), InputError);
            EXPECT_EQ(WheelTrackOptions().validate(), "");
        }
    }  // namespace
}  // namespace trav::labels
