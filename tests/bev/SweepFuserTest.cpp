// Fusion (eq. 2-3): hand-computed fused points, the voxel filter against PCL's VoxelGrid, ageing, cropping,
// and bounded memory over 500 sweeps.
#include "trav/bev/SweepFuser.h"

#include "BevTestSupport.h"

#include <gtest/gtest.h>
#include <pcl/filters/voxel_grid.h>
#include <pcl/point_types.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <limits>
#include <random>
#include <map>
#include <set>
#include <tuple>

namespace trav::bev
{
    namespace
    {
        using test::expectInputError;

        using VoxelIndex = std::tuple<int, int, int>;

        VoxelIndex voxelOf(const Eigen::Vector3f &p)
        {
            return {static_cast<int>(std::floor(p.x() / 0.1f)), static_cast<int>(std::floor(p.y() / 0.1f)),
                    static_cast<int>(std::floor(p.z() / 0.1f))};
        }


        Eigen::Isometry3d pose(double x, double y, double yaw)
        {
            Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
            T.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
            T.translation() = Eigen::Vector3d(x, y, 0.0);
            return T;
        }

        PointColour colour(std::uint8_t b, std::uint8_t g, std::uint8_t r, std::uint8_t camera)
        {
            return {b, g, r, camera};
        }

        /// The cloud's points sorted by x then y then z, with their colours.
        std::vector<std::pair<Eigen::Vector3f, PointColour>> sorted(const ColouredCloud &cloud)
        {
            std::vector<std::pair<Eigen::Vector3f, PointColour>> points;
            for (std::size_t i = 0; i < cloud.size(); ++i)
                points.emplace_back(cloud.xyz[i], cloud.colour[i]);
            std::sort(points.begin(), points.end(), [](const auto &a, const auto &b)
                      { return std::tie(a.first.x(), a.first.y(), a.first.z()) < std::tie(b.first.x(), b.first.y(), b.first.z()); });
            return points;
        }

        void expectPoint(const std::pair<Eigen::Vector3f, PointColour> &actual, const Eigen::Vector3f &expected)
        {
            EXPECT_NEAR(actual.first.x(), expected.x(), 1e-5f) << actual.first.transpose();
            EXPECT_NEAR(actual.first.y(), expected.y(), 1e-5f) << actual.first.transpose();
            EXPECT_NEAR(actual.first.z(), expected.z(), 1e-5f) << actual.first.transpose();
        }

        /// Every voxel (0.1 m) of the vehicle-frame points `xyz` at pose T holds a point of `odom`.
        void expectEveryVoxelOf(const std::vector<Eigen::Vector3f> &xyz, const ColouredCloud &odom,
                                const Eigen::Isometry3d &T)
        {
            std::set<VoxelIndex> fused;
            for (const Eigen::Vector3f &p : odom.xyz)
                fused.insert(voxelOf(p));
            std::size_t missing = 0;
            for (const Eigen::Vector3f &p : xyz)
                missing += fused.count(voxelOf((T.cast<float>() * p).eval())) == 0 ? 1 : 0;
            EXPECT_LE(missing, 2u) << "points of the newest sweep not in the fused cloud";  // float rounding at edges
        }

        ColouredCloud cloudOf(std::vector<Eigen::Vector3f> xyz, std::vector<PointColour> colours = {})
        {
            ColouredCloud cloud;
            cloud.xyz = std::move(xyz);
            cloud.colour = colours.empty() ? std::vector<PointColour>(cloud.xyz.size()) : std::move(colours);
            return cloud;
        }
    }  // namespace

    TEST(SweepFuser, TwoSweepsWithAKnownPoseGiveTheHandComputedPoints)
    {
        // Sweep 1 at the odom origin: a red point a and an uncoloured point b. Sweep 2 with the vehicle at
        // (2, 0), turned 90 degrees left (R (x, y, z) = (-y, x, z)): a blue point c that lands in a's voxel
        // (odom (1.04, 2.01, 0.06)) and a point d at odom (1.05, 1.05, 0.55).
        SweepFuser fuser;
        fuser.add(cloudOf({{1.02f, 2.03f, 0.04f}, {5.55f, -1.05f, 0.25f}},
                          {colour(0, 0, 255, 0), PointColour{}}),
                  pose(0.0, 0.0, 0.0));
        EXPECT_EQ(fuser.size(), 2u);
        const Eigen::Isometry3d T2 = pose(2.0, 0.0, M_PI / 2.0);
        fuser.add(cloudOf({{2.01f, 0.96f, 0.06f}, {1.05f, 0.95f, 0.55f}}, {colour(255, 0, 0, 1), PointColour{}}), T2);
        ASSERT_EQ(fuser.size(), 3u);
        EXPECT_EQ(fuser.sweepCount(), 2u);

        // Odom frame (eq. 3): a and c merge into their mean, with the mean colour from two cameras.
        const auto odom = sorted(fuser.inOdomFrame());
        expectPoint(odom[0], {1.03f, 2.02f, 0.05f});
        EXPECT_EQ(odom[0].second.b, 128);  // (0 + 255) / 2 = 127.5, rounded
        EXPECT_EQ(odom[0].second.r, 128);
        EXPECT_EQ(odom[0].second.camera, kFusedColour);
        expectPoint(odom[1], {1.05f, 1.05f, 0.55f});
        EXPECT_FALSE(odom[1].second.coloured());
        expectPoint(odom[2], {5.55f, -1.05f, 0.25f});
        EXPECT_FALSE(odom[2].second.coloured());

        // Vehicle frame at T2 (eq. 2): p_v = R^T (p - t) = (p.y, -(p.x - 2), p.z).
        const auto vehicle = sorted(fuser.inVehicleFrame(T2));
        expectPoint(vehicle[0], {-1.05f, -3.55f, 0.25f});
        expectPoint(vehicle[1], {1.05f, 0.95f, 0.55f});
        expectPoint(vehicle[2], {2.02f, 0.97f, 0.05f});
    }

    TEST(SweepFuser, PointsInAnotherFrameGoThroughTVehiclePoints)
    {
        // A LiDAR 1 m up and turned 180 degrees: its point (1, 0, -1) is the vehicle's (-1, 0, 0).
        Eigen::Isometry3d T_vehicle_lidar = pose(0.0, 0.0, M_PI);
        T_vehicle_lidar.translation().z() = 1.0;
        SweepFuser fuser;
        fuser.add({{1.0f, 0.0f, -1.0f}}, {}, pose(10.0, 5.0, 0.0), T_vehicle_lidar);
        const ColouredCloud odom = fuser.inOdomFrame();
        ASSERT_EQ(odom.size(), 1u);
        expectPoint({odom.xyz[0], odom.colour[0]}, {9.0f, 5.0f, 0.0f});
        EXPECT_FALSE(odom.colour[0].coloured());
        expectInputError([&] { fuser.add({{1.0f, 0.0f, 0.0f}}, {PointColour{}, PointColour{}}, pose(0, 0, 0), pose(0, 0, 0)); },
                         {"2 colours for 1 points"});
    }

    TEST(SweepFuser, OneSweepIsVoxelisedLikePclVoxelGrid)
    {
        std::mt19937 random(11);
        std::uniform_real_distribution<float> coordinate(-8.0f, 8.0f);
        std::vector<Eigen::Vector3f> xyz;
        pcl::PointCloud<pcl::PointXYZ>::Ptr cloud(new pcl::PointCloud<pcl::PointXYZ>);
        const auto clustered = [&] { return std::round(coordinate(random)) * 0.5f + 0.05f + 0.003f * coordinate(random); };
        for (int i = 0; i < 30000; ++i)
        {
            // Half of them in clusters within voxels (so that voxels get several points), half anywhere.
            const Eigen::Vector3f p = i % 2 == 0 ? Eigen::Vector3f(clustered(), clustered(), clustered())
                                                 : Eigen::Vector3f(coordinate(random), coordinate(random), coordinate(random));
            xyz.push_back(p);
            cloud->push_back(pcl::PointXYZ(p.x(), p.y(), p.z()));
        }
        BevOptions options;
        options.voxel_size = 0.1;
        SweepFuser fuser(options);
        fuser.add(xyz, {}, pose(0.0, 0.0, 0.0), pose(0.0, 0.0, 0.0));

        pcl::VoxelGrid<pcl::PointXYZ> grid;
        grid.setInputCloud(cloud);
        grid.setLeafSize(0.1f, 0.1f, 0.1f);
        pcl::PointCloud<pcl::PointXYZ> reference;
        grid.filter(reference);

        // Both keep one centroid per voxel: match them by voxel.
        std::map<VoxelIndex, Eigen::Vector3f> ours;
        for (const Eigen::Vector3f &p : fuser.inOdomFrame().xyz)
            ours.emplace(voxelOf(p), p);
        ASSERT_EQ(ours.size(), reference.size());
        EXPECT_LT(ours.size(), xyz.size() * 7 / 10);
        std::size_t matched = 0;
        for (const pcl::PointXYZ &p : reference)
        {
            const Eigen::Vector3f theirs(p.x, p.y, p.z);
            const auto found = ours.find(voxelOf(theirs));
            if (found == ours.end())
                continue;  // a centroid within float rounding of a voxel edge
            EXPECT_LT((found->second - theirs).norm(), 1e-5f) << theirs.transpose();
            ++matched;
        }
        EXPECT_GE(matched, reference.size() - 3);
    }

    TEST(SweepFuser, VoxelsOlderThanMaxAgeSweepsOrSecondsAreDropped)
    {
        BevOptions options;
        options.max_age_sweeps = 3;
        options.max_age_s = 0.0;
        SweepFuser by_sweeps(options);
        for (int k = 0; k < 5; ++k)
            by_sweeps.add(cloudOf({{static_cast<float>(k) + 0.55f, 0.55f, 0.05f}}), pose(0.0, 0.0, 0.0));
        auto kept = sorted(by_sweeps.inOdomFrame());
        ASSERT_EQ(kept.size(), 3u);
        EXPECT_NEAR(kept[0].first.x(), 2.55f, 1e-6f);  // sweeps 3, 4, 5 (points 2, 3, 4) remain
        EXPECT_NEAR(kept[2].first.x(), 4.55f, 1e-6f);

        // Re-observing a voxel keeps it alive.
        by_sweeps.add(cloudOf({{2.55f, 0.55f, 0.05f}}), pose(0.0, 0.0, 0.0));
        by_sweeps.add(cloudOf({{2.55f, 0.55f, 0.05f}}), pose(0.0, 0.0, 0.0));
        by_sweeps.add(cloudOf({{2.55f, 0.55f, 0.05f}}), pose(0.0, 0.0, 0.0));
        kept = sorted(by_sweeps.inOdomFrame());
        ASSERT_EQ(kept.size(), 1u);
        EXPECT_NEAR(kept[0].first.x(), 2.55f, 1e-6f);

        options.max_age_sweeps = 100;
        options.max_age_s = 1.0;
        SweepFuser by_time(options);
        const double stamps[] = {100.0, 100.5, 101.0, 101.6};
        for (int k = 0; k < 4; ++k)
            by_time.add(cloudOf({{static_cast<float>(k) + 0.55f, 0.55f, 0.05f}}), pose(0.0, 0.0, 0.0), stamps[k]);
        kept = sorted(by_time.inOdomFrame());
        ASSERT_EQ(kept.size(), 2u);  // 101.0 and 101.6 are within 1 s of 101.6
        EXPECT_NEAR(kept[0].first.x(), 2.55f, 1e-6f);
        by_time.add(cloudOf({{9.55f, 0.55f, 0.05f}}), pose(0.0, 0.0, 0.0));  // no stamp: ages by sweeps only
        EXPECT_EQ(by_time.size(), 3u);
    }

    TEST(SweepFuser, PointsAndVoxelsBeyondTheCropRadiusAreDropped)
    {
        BevOptions options;
        options.crop_radius = 45.0;
        SweepFuser fuser(options);
        fuser.add(cloudOf({{10.05f, 0.05f, 0.0f}, {44.95f, 0.05f, 0.0f}, {45.5f, 0.05f, 0.0f}, {0.05f, -50.0f, 0.0f}}),
                  pose(0.0, 0.0, 0.0));
        EXPECT_EQ(fuser.size(), 2u);  // the two beyond 45 m were not taken
        fuser.add(cloudOf({{0.05f, 0.05f, 0.0f}}), pose(40.0, 0.0, 0.0));
        const auto kept = sorted(fuser.inOdomFrame());
        ASSERT_EQ(kept.size(), 3u);  // (10, 0) is 30 m from the vehicle at (40, 0): kept
        fuser.add(cloudOf({{0.05f, 0.05f, 0.0f}}), pose(60.0, 0.0, 0.0));
        const auto later = sorted(fuser.inOdomFrame());
        ASSERT_EQ(later.size(), 3u);  // (10, 0) is now 50 m away: dropped
        EXPECT_NEAR(later[0].first.x(), 40.05f, 1e-4f);

        // inVehicleFrame(T, out, &grid) keeps only the points over the grid.
        const BevGeometry small(10, 10, 1.0);  // +-5 m
        const ColouredCloud near = fuser.inVehicleFrame(pose(60.0, 0.0, 0.0), &small);
        ASSERT_EQ(near.size(), 1u);
        EXPECT_NEAR(near.xyz[0].x(), 0.05f, 1e-4f);
    }

    TEST(SweepFuser, ByDefaultTheTerrainSeenAroundTheVehicleStaysHoweverLongAgo)
    {
        // Eq. 2-3 accumulate every sweep: a patch seen once, 10 Hz sweeps later, is still in the fused cloud
        // while the vehicle is within crop_radius of it, and leaves when the vehicle drives away.
        SweepFuser fuser;
        fuser.add(cloudOf({{5.05f, 0.05f, 0.05f}}), pose(0.0, 0.0, 0.0), 0.0);
        const auto seeOdomPoint = [&](int k) {  // (20.05, 3.05) in the odom frame, from the vehicle at (0.1 k, 0)
            fuser.add(cloudOf({{static_cast<float>(20.05 - 0.1 * k), 3.05f, 0.05f}}), pose(0.1 * k, 0.0, 0.0), 0.1 * k);
        };
        for (int k = 1; k <= 400; ++k)  // 40 s, creeping 0.1 m a sweep to (40, 0)
            seeOdomPoint(k);
        EXPECT_EQ(fuser.size(), 2u);  // the first patch, seen 40 s ago, is 35 m behind: within 45 m
        for (int k = 401; k <= 600; ++k)
            seeOdomPoint(k);
        const auto kept = sorted(fuser.inOdomFrame());
        ASSERT_EQ(kept.size(), 1u);  // (5, 0) is 55 m behind: gone
        EXPECT_NEAR(kept.front().first.x(), 20.05f, 1e-3f);
    }

    class SweepFuserMemory : public ::testing::TestWithParam<int>
    {
    };

    TEST_P(SweepFuserMemory, StaysBoundedOver500Sweeps)
    {
        // 500 sweeps of 3000 new points each, the vehicle driving 0.5 m per sweep with a slow turn. The
        // store never holds more than max_voxels, the newest sweep is always complete, memory stays below
        // the bound the options give; with an age limit (50 sweeps) or without one (0, the default).
        BevOptions options;
        options.max_voxels = 20000;
        options.max_age_sweeps = GetParam();
        SweepFuser fuser(options);
        std::mt19937 random(5);
        std::uniform_real_distribution<float> around(-30.0f, 30.0f);
        std::uniform_real_distribution<float> height(-1.0f, 2.0f);
        std::vector<Eigen::Vector3f> xyz(3000);
        std::size_t peak = 0, peak_bytes = 0;
        for (int k = 0; k < 500; ++k)
        {
            for (Eigen::Vector3f &p : xyz)
                p = Eigen::Vector3f(around(random), around(random), height(random));
            const Eigen::Isometry3d T = pose(0.5 * k, 20.0 * std::sin(0.01 * k), 0.005 * k);
            fuser.add(xyz, {}, T, Eigen::Isometry3d::Identity(), 0.1 * k);
            ASSERT_LE(fuser.storedVoxels(), options.max_voxels) << "sweep " << k;
            peak = std::max(peak, fuser.storedVoxels());
            peak_bytes = std::max(peak_bytes, fuser.memoryBytes());
            ASSERT_LE(fuser.memoryBytes(), fuser.memoryBound()) << "sweep " << k;
            if (k % 50 == 0)
                expectEveryVoxelOf(xyz, fuser.inOdomFrame(), T);
        }
        EXPECT_GT(peak, options.max_voxels * 3 / 4);  // the bound was reached, not just never approached
        EXPECT_LT(fuser.memoryBound(), std::size_t{20} << 20);  // about 80 bytes a voxel, plus the tiles
        std::cout << "[ fuser ] 500 sweeps: peak " << peak << " voxels, " << peak_bytes / 1024
                  << " KiB (bound " << fuser.memoryBound() / 1024 << " KiB)\n";
        fuser.clear();
        EXPECT_EQ(fuser.size(), 0u);
        EXPECT_EQ(fuser.sweepCount(), 0u);
    }
    INSTANTIATE_TEST_SUITE_P(AgeLimit, SweepFuserMemory, ::testing::Values(50, 0));

    TEST(SweepFuser, ASweepLargerThanTheBoundKeepsItsFirstVoxels)
    {
        BevOptions options;
        options.max_voxels = 100;
        SweepFuser fuser(options);
        std::vector<Eigen::Vector3f> xyz;
        for (int i = 0; i < 500; ++i)
            xyz.emplace_back(0.05f + 0.2f * static_cast<float>(i % 50), 0.05f + 0.2f * static_cast<float>(i / 50), 0.0f);
        fuser.add(xyz, {}, pose(0.0, 0.0, 0.0), Eigen::Isometry3d::Identity());
        EXPECT_EQ(fuser.size(), 100u);
        fuser.add(xyz, {}, pose(0.0, 0.0, 0.0), Eigen::Isometry3d::Identity());
        EXPECT_EQ(fuser.storedVoxels(), 100u);
    }

    TEST(SweepFuser, NonFinitePointsAndHugeCoordinatesAreIgnored)
    {
        SweepFuser fuser;
        fuser.add(cloudOf({{std::nanf(""), 0.0f, 0.0f}, {1.05f, std::numeric_limits<float>::infinity(), 0.0f},
                           {0.0f, 0.0f, 1e30f}, {1.05f, 1.05f, 0.05f}}),
                  pose(0.0, 0.0, 0.0));
        EXPECT_EQ(fuser.size(), 1u);
        fuser.add(cloudOf({{1.05f, 1.05f, 0.05f}}), pose(1e13, 0.0, 0.0));  // beyond 2^35 voxels
        EXPECT_EQ(fuser.size(), 0u);  // the old point is out of range, the new one cannot be stored
    }

    TEST(SweepFuser, OptionsAreValidated)
    {
        BevOptions options;
        options.voxel_size = -1.0;
        expectInputError([&] { SweepFuser fuser(options); }, {"BEV options", "voxel_size"});
    }
}  // namespace trav::bev
