#include "trav/drive/PoseTrack.h"

#include "trav/core/Error.h"

#include <gtest/gtest.h>

#include <cmath>

namespace trav::drive
{
    namespace
    {
        Eigen::Isometry3d pose(double x, double y, double z, double yaw)
        {
            return Eigen::Translation3d(x, y, z) * Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ());
        }

        double yawOf(const Eigen::Isometry3d &T)
        {
            return std::atan2(T.linear()(1, 0), T.linear()(0, 0));
        }

        PoseTrack twoPoses(double max_gap = 2.0)
        {
            return PoseTrack({10.0, 11.0}, {pose(0, 0, 0, 0), pose(2, 4, -2, M_PI / 2)}, max_gap);
        }
    }  // namespace

    TEST(PoseTrack, MidpointIsLinearInTranslationAndSlerpInRotation)
    {
        const auto mid = twoPoses().poseAt(10.5);
        ASSERT_TRUE(mid.has_value());
        EXPECT_TRUE(mid->translation().isApprox(Eigen::Vector3d(1, 2, -1), 1e-12));
        EXPECT_TRUE(mid->linear().isApprox(Eigen::AngleAxisd(M_PI / 4, Eigen::Vector3d::UnitZ()).toRotationMatrix(),
                                           1e-12));
        const auto quarter = twoPoses().poseAt(10.25);
        ASSERT_TRUE(quarter.has_value());
        EXPECT_TRUE(quarter->translation().isApprox(Eigen::Vector3d(0.5, 1, -0.5), 1e-12));
        EXPECT_NEAR(yawOf(*quarter), M_PI / 8, 1e-12);
    }

    TEST(PoseTrack, StampOfAPoseGivesExactlyThatPose)
    {
        const PoseTrack track = twoPoses();
        EXPECT_EQ(track.poseAt(10.0)->matrix(), track.poses()[0].matrix());
        EXPECT_EQ(track.poseAt(11.0)->matrix(), track.poses()[1].matrix());
        const PoseTrack single({5.0}, {pose(1, 2, 3, 0.5)});
        ASSERT_TRUE(single.poseAt(5.0).has_value());
        EXPECT_EQ(single.poseAt(5.0)->matrix(), pose(1, 2, 3, 0.5).matrix());
        EXPECT_FALSE(single.poseAt(5.0 + 1e-9).has_value());
    }

    TEST(PoseTrack, NoPoseOutsideTheSpan)
    {
        const PoseTrack track = twoPoses();
        EXPECT_FALSE(track.poseAt(9.999).has_value());
        EXPECT_FALSE(track.poseAt(11.001).has_value());
        EXPECT_FALSE(track.poseAt(std::nan("")).has_value());
        EXPECT_FALSE(PoseTrack().poseAt(0.0).has_value());
    }

    TEST(PoseTrack, NoPoseInAGapLongerThanTheMaximum)
    {
        const PoseTrack track({0.0, 0.4, 1.4, 1.8}, {pose(0, 0, 0, 0), pose(1, 0, 0, 0), pose(2, 0, 0, 0), pose(3, 0, 0, 0)},
                              0.5);
        EXPECT_TRUE(track.poseAt(0.2).has_value());
        EXPECT_FALSE(track.poseAt(0.9).has_value());  // between 0.4 and 1.4: a 1 s gap
        EXPECT_TRUE(track.poseAt(0.4).has_value());   // the poses at the gap's ends are still exact
        EXPECT_TRUE(track.poseAt(1.4).has_value());
        EXPECT_TRUE(track.poseAt(1.6).has_value());
        EXPECT_DOUBLE_EQ(track.maxGap(), 0.5);
        // A gap of exactly max_gap is interpolated.
        const PoseTrack exact({0.0, 0.5}, {pose(0, 0, 0, 0), pose(1, 0, 0, 0)}, 0.5);
        EXPECT_TRUE(exact.poseAt(0.25).has_value());
    }

    TEST(PoseTrack, SlerpTakesTheShortWayRound)
    {
        const PoseTrack track({0.0, 1.0}, {pose(0, 0, 0, 170 * M_PI / 180), pose(0, 0, 0, -170 * M_PI / 180)}, 1.0);
        const auto mid = track.poseAt(0.5);
        ASSERT_TRUE(mid.has_value());
        EXPECT_NEAR(std::abs(yawOf(*mid)), M_PI, 1e-9);
    }

    TEST(PoseTrack, RejectsBadInput)
    {
        EXPECT_THROW(PoseTrack({1.0, 1.0}, {pose(0, 0, 0, 0), pose(1, 0, 0, 0)}), InputError);
        EXPECT_THROW(PoseTrack({2.0, 1.0}, {pose(0, 0, 0, 0), pose(1, 0, 0, 0)}), InputError);
        EXPECT_THROW(PoseTrack({1.0}, {pose(0, 0, 0, 0), pose(1, 0, 0, 0)}), InputError);
        EXPECT_THROW(PoseTrack({1.0}, {pose(0, 0, 0, 0)}, -0.1), InputError);
        Eigen::Isometry3d skewed = Eigen::Isometry3d::Identity();
        skewed.linear()(0, 1) = 0.1;
        EXPECT_THROW(PoseTrack({1.0}, {skewed}), InputError);
    }
}  // namespace trav::drive
