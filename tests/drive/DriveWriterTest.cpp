#include "trav/drive/DriveWriter.h"

#include "trav/drive/Drive.h"
#include "trav/drive/RigidTransform.h"

#include "DriveTestSupport.h"

#include <gtest/gtest.h>

#include <stdexcept>

namespace trav::drive
{
    namespace
    {
        using test::expectInputError;
        using test::TempDir;

        CameraModel camera(const std::string &name, int width, int height, bool distorted)
        {
            CameraModel c;
            c.name = name;
            c.folder = "camera_" + name;
            c.width = width;
            c.height = height;
            c.K << 12.5, 0.1, width / 2.0, 0, 13.25, height / 2.0, 0, 0, 1;
            c.distortion_model = distorted ? DistortionModel::PlumbBob : DistortionModel::None;
            if (distorted)
                c.distortion = PlumbBobCoefficients{-0.123456789, 0.0123, 1e-4, -2e-4, 1e-5};
            c.T_camera_lidar = Eigen::Translation3d(0.1, -0.02, 0.3) *
                               Eigen::AngleAxisd(1.234, Eigen::Vector3d(0.3, -0.4, 0.8).normalized());
            return c;
        }

        DriveSpec fullSpec()
        {
            DriveSpec spec;
            spec.name = "synthetic world \"one\"";
            spec.vehicle.wheelbase = 2.7;
            spec.vehicle.rear_overhang = 0.9;
            spec.vehicle.base_to_ground = 0.35;
            spec.vehicle.min_turning_radius = 5.5;
            spec.lidar.T_vehicle_lidar =
                Eigen::Translation3d(1.1, 0.0, 1.9) * Eigen::AngleAxisd(0.01, Eigen::Vector3d::UnitY());
            spec.cameras = {camera("front", 16, 12, true), camera("left", 10, 8, false)};
            spec.pose_max_gap = 0.25;
            spec.gt = GroundTruthSpec{};
            spec.point_labels = PointLabelSpec{"gt_points", {1, 3}, {4, 7}, {{1, "dirt"}, {3, "grass"}, {4, "tree"}}};
            return spec;
        }

        cv::Mat noiseImage(int width, int height, int seed)
        {
            cv::Mat image(height, width, CV_8UC3);
            cv::randu(image, cv::Scalar::all(0), cv::Scalar::all(256));
            image.at<cv::Vec3b>(0, 0) = cv::Vec3b(static_cast<std::uint8_t>(seed), 0, 0);
            return image;
        }

        cv::Mat someGroundTruth()
        {
            cv::Mat gt(kBevCells, kBevCells, CV_8UC1, cv::Scalar(kGtUnknown));
            gt(cv::Rect(140, 100, 20, 60)).setTo(kGtTraversable);
            gt(cv::Rect(10, 10, 30, 5)).setTo(kGtNonTraversable);
            return gt;
        }

        Eigen::Isometry3d poseAt(double s)
        {
            return Eigen::Translation3d(s, 0.5 * s, 0.01 * s) * Eigen::AngleAxisd(0.1 * s, Eigen::Vector3d::UnitZ());
        }

        void expectSameSpec(const DriveSpec &a, const DriveSpec &b)
        {
            EXPECT_EQ(a.name, b.name);
            EXPECT_EQ(a.vehicle.wheelbase, b.vehicle.wheelbase);
            EXPECT_EQ(a.vehicle.track_width, b.vehicle.track_width);
            EXPECT_EQ(a.vehicle.wheel_width, b.vehicle.wheel_width);
            EXPECT_EQ(a.vehicle.length, b.vehicle.length);
            EXPECT_EQ(a.vehicle.width, b.vehicle.width);
            EXPECT_EQ(a.vehicle.rear_overhang, b.vehicle.rear_overhang);
            EXPECT_EQ(a.vehicle.base_to_ground, b.vehicle.base_to_ground);
            EXPECT_EQ(a.vehicle.min_turning_radius, b.vehicle.min_turning_radius);
            EXPECT_EQ(a.lidar.folder, b.lidar.folder);
            EXPECT_EQ(a.lidar.T_vehicle_lidar.matrix(), b.lidar.T_vehicle_lidar.matrix());
            ASSERT_EQ(a.cameras.size(), b.cameras.size());
            for (std::size_t i = 0; i < a.cameras.size(); ++i)
            {
                const CameraModel &x = a.cameras[i];
                const CameraModel &y = b.cameras[i];
                EXPECT_EQ(x.name, y.name);
                EXPECT_EQ(x.folder, y.folder);
                EXPECT_EQ(x.width, y.width);
                EXPECT_EQ(x.height, y.height);
                EXPECT_EQ(x.K, y.K);
                EXPECT_EQ(x.distortion_model, y.distortion_model);
                EXPECT_EQ(x.distortion.k1, y.distortion.k1);
                EXPECT_EQ(x.distortion.k2, y.distortion.k2);
                EXPECT_EQ(x.distortion.p1, y.distortion.p1);
                EXPECT_EQ(x.distortion.p2, y.distortion.p2);
                EXPECT_EQ(x.distortion.k3, y.distortion.k3);
                EXPECT_EQ(x.T_camera_lidar.matrix(), y.T_camera_lidar.matrix());
            }
            EXPECT_EQ(a.frames_file, b.frames_file);
            EXPECT_EQ(a.poses_file, b.poses_file);
            EXPECT_EQ(a.pose_max_gap, b.pose_max_gap);
            ASSERT_EQ(a.gt.has_value(), b.gt.has_value());
            EXPECT_EQ(a.world_gt, b.world_gt);
            ASSERT_EQ(a.point_labels.has_value(), b.point_labels.has_value());
            if (a.point_labels)
            {
                EXPECT_EQ(a.point_labels->folder, b.point_labels->folder);
                EXPECT_EQ(a.point_labels->traversable, b.point_labels->traversable);
                EXPECT_EQ(a.point_labels->non_traversable, b.point_labels->non_traversable);
                EXPECT_EQ(a.point_labels->names, b.point_labels->names);
            }
        }

        void expectSameCloud(const PointCloud &written, const PointCloud &read)
        {
            EXPECT_EQ(read.xyz, written.xyz);
            EXPECT_EQ(read.intensity, written.intensity);
            EXPECT_EQ(read.ring, written.ring);
            EXPECT_EQ(read.t, written.t);
            EXPECT_EQ(read.raw_point_count, written.size());
            EXPECT_EQ(read.skipped_non_finite, 0u);
        }

        std::vector<std::uint32_t> labelsFor(const PointCloud &cloud)
        {
            std::vector<std::uint32_t> labels;
            for (std::size_t i = 0; i < cloud.size(); ++i)
                labels.push_back(static_cast<std::uint32_t>((i << 16) | (i % 2 == 0 ? 1u : 4u)));
            return labels;
        }

        /// Writes three frames (the second without a 'left' image, the third with nothing but the sweep)
        /// and five poses, reads the drive back and compares everything.
        void roundTrip(SweepFileFormat format, bool with_ring_and_t)
        {
            TempDir dir;
            const std::string folder = dir.file("drive");
            const DriveSpec spec = fullSpec();
            DriveWriterOptions options;
            options.sweep_format = format;
            DriveWriter writer(folder, spec, options);
            const std::vector<PointCloud> clouds = {test::syntheticCloud(50, with_ring_and_t),
                                                    test::syntheticCloud(7, with_ring_and_t),
                                                    test::syntheticCloud(0, with_ring_and_t)};
            const cv::Mat front0 = noiseImage(16, 12, 1), left0 = noiseImage(10, 8, 2), front1 = noiseImage(16, 12, 3);
            FrameExtras first;
            first.images = {{"front", front0}, {"left", left0}};
            first.ground_truth = someGroundTruth();
            first.point_labels = labelsFor(clouds[0]);
            writer.addFrame("1725981157.851716757", "1725981157.851716757", clouds[0], first);
            FrameExtras second;
            second.images = {{"front", front1}};
            writer.addFrame(1725981158.25, "000002", clouds[1], second);
            writer.addFrame("1725981159", "000003", clouds[2]);
            for (int i = 0; i < 5; ++i)
                writer.addPose(1725981157.5 + 0.2 * i, poseAt(0.2 * i));
            writer.finish();

            const Drive drive = Drive::open(folder);
            expectSameSpec(drive.spec(), spec);
            ASSERT_EQ(drive.frames().size(), 3u);
            EXPECT_EQ(drive.frames()[0].stamp_text, "1725981157.851716757");
            EXPECT_EQ(drive.frames()[1].stamp_text, "1725981158.250000000");
            EXPECT_EQ(drive.frames()[2].stamp_text, "1725981159");
            EXPECT_EQ(drive.frames()[0].stem, "1725981157.851716757");
            EXPECT_EQ(drive.frames()[1].stem, "000002");
            EXPECT_EQ(drive.frames()[1].camera_files.count("left"), 0u);
            EXPECT_TRUE(drive.frames()[2].camera_files.empty());
            for (std::size_t i = 0; i < 3; ++i)
            {
                EXPECT_EQ(drive.frames()[i].lidar_file, writer.frames()[i].lidar_file);
                expectSameCloud(clouds[i], drive.loadSweep(drive.frames()[i]));
            }
            EXPECT_EQ(cv::norm(drive.loadImage(drive.frames()[0], "front"), front0, cv::NORM_INF), 0.0);
            EXPECT_EQ(cv::norm(drive.loadImage(drive.frames()[0], "left"), left0, cv::NORM_INF), 0.0);
            EXPECT_EQ(cv::norm(drive.loadImage(drive.frames()[1], "front"), front1, cv::NORM_INF), 0.0);
            EXPECT_EQ(cv::norm(drive.loadGroundTruth(drive.frames()[0]), someGroundTruth(), cv::NORM_INF), 0.0);
            EXPECT_EQ(drive.loadPointLabels(drive.frames()[0]), first.point_labels);
            ASSERT_EQ(drive.poses().size(), 5u);
            EXPECT_EQ(drive.poses().maxGap(), 0.25);
            for (int i = 0; i < 5; ++i)
            {
                EXPECT_EQ(drive.poses().stamps()[static_cast<std::size_t>(i)], 1725981157.5 + 0.2 * i);
                EXPECT_EQ(drive.poses().poses()[static_cast<std::size_t>(i)].matrix(), poseAt(0.2 * i).matrix());
            }
        }
    }  // namespace

    TEST(DriveWriter, RoundTripWithKittiBin)
    {
        roundTrip(SweepFileFormat::KittiBin, false);
    }

    TEST(DriveWriter, RoundTripWithPcdIncludingRingAndTime)
    {
        roundTrip(SweepFileFormat::PcdBinary, true);
    }

    TEST(DriveWriter, ARejectedFrameLeavesNothingBehind)
    {
        TempDir dir;
        const std::string folder = dir.file("drive");
        DriveWriter writer(folder, fullSpec());
        writer.addFrame("1", "a", test::syntheticCloud(3));
        const std::vector<std::string> before = test::filesBelow(folder);
        EXPECT_EQ(before, (std::vector<std::string>{"drive.yaml", "lidar/a.bin"}));

        FrameExtras wrong_size;
        wrong_size.images = {{"front", noiseImage(16, 12, 0)}, {"left", noiseImage(9, 8, 0)}};
        expectInputError([&] { writer.addFrame("2", "b", test::syntheticCloud(3), wrong_size); },
                         {"camera_left/b.png", "9 x 8", "'left' is 10 x 8"});
        FrameExtras bad_gt;
        bad_gt.ground_truth = cv::Mat(kBevCells, kBevCells, CV_8UC1, cv::Scalar(7));
        expectInputError([&] { writer.addFrame("2", "b", test::syntheticCloud(3), bad_gt); }, {"gt/b.png", "128"});
        FrameExtras bad_labels;
        bad_labels.point_labels = {1, 2};
        expectInputError([&] { writer.addFrame("2", "b", test::syntheticCloud(3), bad_labels); },
                         {"gt_points/b.label", "2 labels for 3 points"});
        FrameExtras unknown_camera;
        unknown_camera.images = {{"rear", noiseImage(16, 12, 0)}};
        expectInputError([&] { writer.addFrame("2", "b", test::syntheticCloud(3), unknown_camera); }, {"no camera 'rear'"});
        PointCloud with_nan = test::syntheticCloud(3);
        with_nan.xyz[1].x() = std::numeric_limits<float>::quiet_NaN();
        expectInputError([&] { writer.addFrame("2", "b", with_nan); }, {"lidar/b.bin", "finite"});
        expectInputError([&] { writer.addFrame("2", "b", test::syntheticCloud(3, true)); },
                         {"lidar/b.bin", "cannot store ring or t"});
        PointCloud no_intensity = test::syntheticCloud(3);
        no_intensity.intensity.clear();
        expectInputError([&] { writer.addFrame("2", "b", no_intensity); }, {"lidar/b.bin", "intensity"});
        expectInputError([&] { writer.addFrame("0.5", "b", test::syntheticCloud(3)); }, {"not greater", "1"});
        expectInputError([&] { writer.addFrame("1", "b", test::syntheticCloud(3)); }, {"not greater"});
        expectInputError([&] { writer.addFrame("2", "a", test::syntheticCloud(3)); }, {"stem is used"});
        expectInputError([&] { writer.addFrame("2", "b/c", test::syntheticCloud(3)); }, {"stem must be"});
        expectInputError([&] { writer.addFrame("2s", "b", test::syntheticCloud(3)); }, {"'2s'"});
        EXPECT_EQ(test::filesBelow(folder), before);  // no files, no temporaries
    }

    TEST(DriveWriter, AnUnfinishedDriveDoesNotOpen)
    {
        TempDir dir;
        const std::string folder = dir.file("drive");
        {
            DriveWriter writer(folder, fullSpec());
            writer.addFrame("1", "a", test::syntheticCloud(3));
        }
        expectInputError([&] { Drive::open(folder); }, {"frames.csv", "missing"});
    }

    TEST(DriveWriter, DriveYamlAloneRoundTrips)
    {
        TempDir dir;
        const std::string folder = dir.file("drive");
        DriveSpec spec = fullSpec();
        spec.cameras.clear();
        spec.point_labels.reset();
        spec.gt.reset();
        spec.vehicle.rear_overhang.reset();
        spec.vehicle.min_turning_radius.reset();
        DriveWriter writer(folder, spec);
        writer.finish();
        const Drive drive = Drive::open(folder);
        expectSameSpec(drive.spec(), spec);
        EXPECT_TRUE(drive.frames().empty());
        EXPECT_TRUE(drive.poses().empty());
        EXPECT_THROW(writer.finish(), std::logic_error);
        EXPECT_THROW(writer.addPose(1.0, Eigen::Isometry3d::Identity()), std::logic_error);
    }

    TEST(DriveWriter, RefusesBadSpecsNonEmptyFoldersAndBadPoses)
    {
        TempDir dir;
        DriveSpec bad = fullSpec();
        bad.vehicle.track_width = -1.0;
        expectInputError([&] { DriveWriter(dir.file("bad"), bad); }, {"vehicle.track_width"});
        EXPECT_FALSE(test::fs::exists(dir.file("bad")));
        bad = fullSpec();
        bad.cameras[1].name = "front";
        expectInputError([&] { DriveWriter(dir.file("bad"), bad); }, {"cameras[1].name", "another camera"});
        DriveWriterOptions options;
        options.png_compression = 11;
        expectInputError([&] { DriveWriter(dir.file("bad"), fullSpec(), options); }, {"png_compression"});
        EXPECT_FALSE(test::fs::exists(dir.file("bad")));

        test::writeText(dir.file("used/something.txt"), "x");
        expectInputError([&] { DriveWriter(dir.file("used"), fullSpec()); }, {"used", "not empty"});

        DriveWriter writer(dir.file("drive"), fullSpec());
        writer.addPose(1.0, Eigen::Isometry3d::Identity());
        expectInputError([&] { writer.addPose(1.0, Eigen::Isometry3d::Identity()); }, {"not greater"});
        Eigen::Isometry3d sheared = Eigen::Isometry3d::Identity();
        sheared.linear()(0, 1) = 0.5;
        expectInputError([&] { writer.addPose(2.0, sheared); }, {"not a rigid transform"});
        expectInputError([&] { writer.addPose(-1.0, Eigen::Isometry3d::Identity()); }, {">= 0"});
        writer.setPoses(PoseTrack({3.0, 4.0}, {Eigen::Isometry3d::Identity(), Eigen::Isometry3d::Identity()}));
        writer.finish();
        EXPECT_EQ(Drive::open(dir.file("drive")).poses().stamps(), (std::vector<double>{3.0, 4.0}));
    }

    TEST(DriveWriter, FormatStampKeepsNanoseconds)
    {
        EXPECT_EQ(DriveWriter::formatStamp(12.5), "12.500000000");
        EXPECT_EQ(DriveWriter::formatStamp(0.0), "0.000000000");
        EXPECT_THROW(DriveWriter::formatStamp(-1.0), InputError);
    }
}  // namespace trav::drive
