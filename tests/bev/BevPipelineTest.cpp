// The pipeline: frames with and without pose, camera or points are handled and flagged; images of the
// wrong size or from unknown cameras are rejected; a recorded drive is processed frame by frame.
#include "trav/bev/BevPipeline.h"
#include "trav/drive/DriveWriter.h"

#include "BevTestSupport.h"

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>

namespace trav::bev
{
    namespace
    {
        using test::expectInputError;
        using test::forwardCamera;
        using test::TempDir;
        using test::uniformImage;

        /// A LiDAR 1 m above the vehicle's origin; one forward camera at the LiDAR (64 x 48 px).
        Eigen::Isometry3d lidarMount()
        {
            Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
            T.translation().z() = 1.0;
            return T;
        }

        /// Ground 1 m below the LiDAR, 2..12 m around it, a point every ~0.1 m.
        drive::PointCloud groundSweep(float offset = 0.0f)
        {
            drive::PointCloud sweep;
            for (int i = -120; i <= 120; ++i)
                for (int j = -120; j <= 120; ++j)
                {
                    const float x = 0.1f * static_cast<float>(i) + 0.003f + offset;
                    const float y = 0.1f * static_cast<float>(j) + 0.007f;
                    const float range = std::hypot(x, y);
                    if (range > 2.0f && range < 12.0f)
                        sweep.xyz.emplace_back(x, y, -1.0f);
                }
            return sweep;
        }

        Eigen::Isometry3d at(double x)
        {
            Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
            T.translation().x() = x;
            return T;
        }

        const drive::CameraModel kCamera = forwardCamera("front", 64, 48, 40.0);
    }  // namespace

    TEST(BevPipeline, FusesColouredSweepsWithTheirPoses)
    {
        BevPipeline pipeline(lidarMount(), {kCamera});
        const std::map<std::string, cv::Mat> images = {{"front", uniformImage(64, 48, {0, 200, 0})}};
        const BevImage first = pipeline.process(groundSweep(), images, at(0.0), 10.0);
        EXPECT_TRUE(first.info.has_pose);
        EXPECT_TRUE(first.info.has_colour);
        EXPECT_EQ(first.info.cameras_used, 1u);
        EXPECT_EQ(first.info.sweep_points, groundSweep().size());
        EXPECT_GT(first.info.coloured_points, 1000u);
        EXPECT_GT(first.info.bev_points, 10000u);
        EXPECT_GT(first.observedFraction(), 0.04);
        // The camera sees ahead only: coloured cells are in the upper half (forward), green.
        const BevCell ahead = first.geometry.cellOf(6.0, 0.0);
        const BevCell behind = first.geometry.cellOf(-6.0, 0.0);
        EXPECT_EQ(first.coloured.at<std::uint8_t>(ahead.row, ahead.col), 255);
        EXPECT_EQ(first.rgb.at<cv::Vec3b>(ahead.row, ahead.col), cv::Vec3b(0, 200, 0));
        EXPECT_EQ(first.observed.at<std::uint8_t>(behind.row, behind.col), 255);
        EXPECT_EQ(first.coloured.at<std::uint8_t>(behind.row, behind.col), 0);
        EXPECT_NEAR(first.height_max.at<float>(ahead.row, ahead.col), 0.0f, 0.01f);
        EXPECT_GE(first.info.timings.colourise_ms, 0.0);

        // 5 m later the ground seen from the first pose is still there, now 5 m further back.
        const BevImage second = pipeline.process(groundSweep(), images, at(5.0), 10.1);
        const BevCell old_ground = second.geometry.cellOf(-15.0, 0.0);  // 10 m behind the first pose
        EXPECT_EQ(second.observed.at<std::uint8_t>(old_ground.row, old_ground.col), 255);
        EXPECT_GT(second.observedFraction(), first.observedFraction());
        EXPECT_GT(pipeline.fuser().size(), first.info.bev_points);
    }

    TEST(BevPipeline, AFrameWithoutAPoseShowsItsSweepAloneAndFusesNothing)
    {
        BevPipeline pipeline(lidarMount(), {kCamera});
        const std::map<std::string, cv::Mat> images = {{"front", uniformImage(64, 48, {1, 2, 3})}};
        pipeline.process(groundSweep(), images, at(0.0));
        const std::size_t fused = pipeline.fuser().size();
        const BevImage lost = pipeline.process(groundSweep(0.05f), images, std::nullopt);
        EXPECT_FALSE(lost.info.has_pose);
        EXPECT_TRUE(lost.info.has_colour);
        EXPECT_EQ(pipeline.fuser().size(), fused);
        EXPECT_EQ(pipeline.fuser().sweepCount(), 1u);
        // The sweep alone, in the vehicle frame (1 m below the LiDAR = on the vehicle's ground).
        const BevCell cell = lost.geometry.cellOf(6.0, 0.0);
        EXPECT_EQ(lost.observed.at<std::uint8_t>(cell.row, cell.col), 255);
        EXPECT_GT(lost.info.bev_points, 10000u);
        const BevCell far = lost.geometry.cellOf(-15.0, 0.0);
        EXPECT_EQ(lost.observed.at<std::uint8_t>(far.row, far.col), 0);
    }

    TEST(BevPipeline, AFrameWithoutCamerasIsGeometryOnly)
    {
        BevPipeline pipeline(lidarMount(), {kCamera});
        const BevImage bev = pipeline.process(groundSweep(), {}, at(0.0));
        EXPECT_TRUE(bev.info.has_pose);
        EXPECT_FALSE(bev.info.has_colour);
        EXPECT_EQ(bev.info.cameras_used, 0u);
        EXPECT_EQ(bev.info.coloured_points, 0u);
        EXPECT_EQ(bev.colouredCells(), 0u);
        EXPECT_GT(bev.observedCells(), 1000u);

        BevPipeline no_cameras(lidarMount(), {});
        EXPECT_FALSE(no_cameras.process(groundSweep(), {}, at(0.0)).info.has_colour);
    }

    TEST(BevPipeline, AFrameWithoutPointsKeepsTheFusedCloud)
    {
        BevPipeline pipeline(lidarMount(), {kCamera});
        const BevImage empty_first = pipeline.process(drive::PointCloud{}, {}, at(0.0));
        EXPECT_EQ(empty_first.observedCells(), 0u);
        EXPECT_EQ(empty_first.info.sweep_points, 0u);
        EXPECT_TRUE(empty_first.info.has_pose);
        pipeline.process(groundSweep(), {}, at(0.0));
        const BevImage empty_later = pipeline.process(drive::PointCloud{}, {}, at(1.0));
        EXPECT_GT(empty_later.observedCells(), 1000u);
        const BevImage empty_lost = pipeline.process(drive::PointCloud{}, {}, std::nullopt);
        EXPECT_EQ(empty_lost.observedCells(), 0u);
        EXPECT_FALSE(empty_lost.info.has_pose);
    }

    TEST(BevPipeline, RejectsWrongImagesAndUnknownCameras)
    {
        BevPipeline pipeline(lidarMount(), {kCamera});
        expectInputError([&] { pipeline.process(groundSweep(), {{"front", uniformImage(32, 24, {0, 0, 0})}}, at(0.0)); },
                         {"camera 'front'", "32 x 24", "expected 64 x 48"});
        expectInputError([&] { pipeline.process(groundSweep(), {{"rear", uniformImage(64, 48, {0, 0, 0})}}, at(0.0)); },
                         {"unknown camera 'rear'"});
        EXPECT_EQ(pipeline.fuser().sweepCount(), 0u) << "a rejected frame fuses nothing";
        BevOptions bad;
        bad.voxel_size = 0.0;
        expectInputError([&] { BevPipeline(lidarMount(), {kCamera}, bad); }, {"voxel_size"});
    }

    TEST(BevPipeline, ProcessesARecordedDriveFrameByFrame)
    {
        // Three frames: with pose and image, with pose and no image, and after the poses end (no pose).
        const TempDir dir;
        drive::DriveSpec spec;
        spec.name = "bev-test";
        spec.vehicle.wheelbase = 2.0;
        spec.lidar.T_vehicle_lidar = lidarMount();
        spec.cameras = {kCamera};
        const std::string folder = dir.file("drive");
        {
            drive::DriveWriter writer(folder, spec);
            drive::PointCloud sweep = groundSweep();
            sweep.intensity.assign(sweep.size(), 1.0f);
            drive::FrameExtras with_image;
            with_image.images["front"] = uniformImage(64, 48, {5, 6, 7});
            writer.addFrame(1.0, "a", sweep, with_image);
            writer.addFrame(1.1, "b", sweep);
            writer.addFrame(5.0, "c", sweep);
            writer.addPose(1.0, at(0.0));
            writer.addPose(1.2, at(0.4));
            writer.finish();
        }
        const drive::Drive drive = drive::Drive::open(folder);
        BevPipeline pipeline(drive.spec());
        const BevImage a = pipeline.process(drive, drive.frames()[0]);
        const BevImage b = pipeline.process(drive, drive.frames()[1]);
        const BevImage c = pipeline.process(drive, drive.frames()[2]);
        EXPECT_TRUE(a.info.has_pose);
        EXPECT_TRUE(a.info.has_colour);
        EXPECT_GT(a.info.timings.load_ms, 0.0);
        EXPECT_TRUE(b.info.has_pose);
        EXPECT_FALSE(b.info.has_colour);
        EXPECT_GT(b.colouredCells(), 0u) << "colour fused from frame a";
        EXPECT_FALSE(c.info.has_pose);
        EXPECT_EQ(c.colouredCells(), 0u);
        EXPECT_EQ(pipeline.fuser().sweepCount(), 2u);

        // An image replaced by one of the wrong size on disk: the drive's loader rejects it.
        cv::imwrite(drive.pathOf("camera_front/a.png"), uniformImage(32, 24, {0, 0, 0}));
        expectInputError([&] { pipeline.process(drive, drive.frames()[0]); }, {"a.png"});
    }
}  // namespace trav::bev
