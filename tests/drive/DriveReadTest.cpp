#include "trav/drive/Drive.h"

#include "DriveTestSupport.h"

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>

#include <cmath>
#include <cstring>
#include <limits>

namespace trav::drive
{
    namespace
    {
        using test::TempDir;

        constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();
        constexpr float kInf = std::numeric_limits<float>::infinity();

        /// Appends `bytes` as LZF literal runs (control byte = run length - 1, at most 32 bytes a run): a valid
        /// LZF stream that PCL's decompressor accepts.
        std::vector<char> lzfLiterals(const std::vector<char> &bytes)
        {
            std::vector<char> out;
            for (std::size_t start = 0; start < bytes.size(); start += 32)
            {
                const std::size_t run = std::min<std::size_t>(32, bytes.size() - start);
                out.push_back(static_cast<char>(run - 1));
                out.insert(out.end(), bytes.begin() + static_cast<long>(start),
                           bytes.begin() + static_cast<long>(start + run));
            }
            return out;
        }

        /// A binary_compressed PCD with float fields x y z intensity and a uint16 ring; the uncompressed
        /// data is stored field by field (all x, then all y, ...), as PCL does.
        void writeCompressedPcd(const std::string &path, const std::vector<std::array<float, 4>> &points,
                                const std::vector<std::uint16_t> &rings)
        {
            std::vector<char> data;
            const auto append = [&](const void *value, std::size_t size) {
                const char *bytes = static_cast<const char *>(value);
                data.insert(data.end(), bytes, bytes + size);
            };
            for (int field = 0; field < 4; ++field)
                for (const auto &point : points)
                    append(&point[static_cast<std::size_t>(field)], sizeof(float));
            for (const std::uint16_t ring : rings)
                append(&ring, sizeof(ring));
            const std::vector<char> compressed = lzfLiterals(data);
            std::string header = "# .PCD v0.7 - Point Cloud Data file format\nVERSION 0.7\n"
                                 "FIELDS x y z intensity ring\nSIZE 4 4 4 4 2\nTYPE F F F F U\nCOUNT 1 1 1 1 1\n"
                                 "WIDTH " + std::to_string(points.size()) + "\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\n"
                                 "POINTS " + std::to_string(points.size()) + "\nDATA binary_compressed\n";
            const std::uint32_t sizes[2] = {static_cast<std::uint32_t>(compressed.size()),
                                            static_cast<std::uint32_t>(data.size())};
            std::vector<char> file(header.begin(), header.end());
            file.insert(file.end(), reinterpret_cast<const char *>(sizes), reinterpret_cast<const char *>(sizes) + 8);
            file.insert(file.end(), compressed.begin(), compressed.end());
            test::writeBytes(path, file.data(), file.size());
        }

        cv::Mat solidImage(int width, int height, std::uint8_t value)
        {
            return cv::Mat(height, width, CV_8UC3, cv::Scalar(value, value / 2, 255 - value));
        }
    }  // namespace

    TEST(DriveRead, ParsesDriveYaml)
    {
        TempDir dir;
        test::writeSmallDrive(dir);
        const Drive drive = Drive::open(dir.str());
        const DriveSpec &spec = drive.spec();
        EXPECT_EQ(spec.name, "small");
        EXPECT_DOUBLE_EQ(spec.vehicle.wheelbase, 2.5);
        EXPECT_DOUBLE_EQ(spec.vehicle.track_width, 1.5);
        EXPECT_DOUBLE_EQ(spec.vehicle.rearOverhang(), 0.75);
        EXPECT_FALSE(spec.vehicle.rear_overhang.has_value());
        EXPECT_DOUBLE_EQ(spec.vehicle.base_to_ground, 0.0);
        EXPECT_DOUBLE_EQ(*spec.vehicle.min_turning_radius, 4.5);
        EXPECT_EQ(spec.lidar.folder, "lidar");
        EXPECT_EQ(spec.lidar.T_vehicle_lidar.translation(), Eigen::Vector3d(0.5, 0, 1.8));
        ASSERT_EQ(spec.cameras.size(), 2u);
        const CameraModel &front = spec.cameras[0];
        EXPECT_EQ(front.name, "front");
        EXPECT_EQ(front.width, 8);
        EXPECT_EQ(front.height, 6);
        EXPECT_DOUBLE_EQ(front.K(0, 2), 3.5);
        EXPECT_EQ(front.distortion_model, DistortionModel::PlumbBob);
        EXPECT_DOUBLE_EQ(front.distortion.k1, -0.1);
        EXPECT_DOUBLE_EQ(front.distortion.p2, -0.001);
        EXPECT_DOUBLE_EQ(front.T_camera_lidar.translation().z(), -0.2);
        EXPECT_EQ(spec.cameras[1].distortion_model, DistortionModel::None);
        EXPECT_EQ(spec.camera("left"), &spec.cameras[1]);
        EXPECT_EQ(spec.camera("rear"), nullptr);
        EXPECT_DOUBLE_EQ(spec.pose_max_gap, kDefaultPoseMaxGap);
        ASSERT_TRUE(spec.gt.has_value());
        EXPECT_EQ(spec.gt->folder, "gt");
        EXPECT_FALSE(spec.world_gt.has_value());
        ASSERT_TRUE(spec.point_labels.has_value());
        EXPECT_EQ(spec.point_labels->traversable, (std::vector<std::uint16_t>{1, 3}));
        EXPECT_EQ(spec.point_labels->non_traversable, (std::vector<std::uint16_t>{4}));
        EXPECT_EQ(spec.point_labels->names.at(3), "grass");
    }

    TEST(DriveRead, ParsesFramesKeepingEveryDigitOfTheStamps)
    {
        TempDir dir;
        test::writeSmallDrive(dir);
        const Drive drive = Drive::open(dir.str());
        ASSERT_EQ(drive.frames().size(), 3u);
        const Frame &first = drive.frames()[0];
        EXPECT_EQ(first.stamp_text, "100.000000001");
        EXPECT_DOUBLE_EQ(first.stamp, 100.000000001);
        EXPECT_EQ(first.stem, "a");
        EXPECT_EQ(first.lidar_file, "lidar/a.bin");
        EXPECT_EQ(first.camera_files.at("front"), "camera_front/a.png");
        EXPECT_EQ(first.camera_files.at("left"), "camera_left/a.png");
        EXPECT_EQ(drive.frames()[1].camera_files.count("left"), 0u);
        EXPECT_TRUE(drive.frames()[2].camera_files.empty());
        EXPECT_EQ(drive.pathOf("lidar/a.bin"), (test::fs::path(dir.str()) / "lidar/a.bin").string());
    }

    TEST(DriveRead, PosesInterpolateWithTheDrivesMaxGap)
    {
        TempDir dir;
        test::writeSmallDrive(dir);
        const Drive drive = Drive::open(dir.str());
        ASSERT_EQ(drive.poses().size(), 3u);
        EXPECT_DOUBLE_EQ(drive.poses().maxGap(), 0.5);
        EXPECT_NEAR(drive.poses().poseAt(100.2)->translation().x(), 0.5, 1e-9);
        EXPECT_FALSE(drive.poses().poseAt(100.7).has_value());  // 100.4 .. 101 is a 0.6 s gap
        EXPECT_FALSE(drive.poses().poseAt(drive.frames()[2].stamp).has_value());  // after the last pose
        EXPECT_TRUE(drive.poses().poseAt(drive.frames()[0].stamp).has_value());
    }

    TEST(DriveRead, KittiBinSkipsNonFinitePointsAndKeepsTheirIndices)
    {
        TempDir dir;
        test::writeSmallDrive(dir);
        test::writeKittiBin(dir.file("lidar/a.bin"), {1, 2, 3, 0.5f, kNaN, 0, 0, 9, 4, 5, 6, 0.25f, 7, kInf, 8, 1,
                                                      -1, -2, -3, 0.75f});
        const Drive drive = Drive::open(dir.str());
        const PointCloud cloud = drive.loadSweep(drive.frames()[0]);
        EXPECT_EQ(cloud.raw_point_count, 5u);
        EXPECT_EQ(cloud.skipped_non_finite, 2u);
        ASSERT_EQ(cloud.size(), 3u);
        EXPECT_EQ(cloud.xyz[1], Eigen::Vector3f(4, 5, 6));
        EXPECT_EQ(cloud.intensity, (std::vector<float>{0.5f, 0.25f, 0.75f}));
        EXPECT_EQ(cloud.source_index, (std::vector<std::uint32_t>{0, 2, 4}));
        EXPECT_TRUE(cloud.ring.empty());
        EXPECT_TRUE(cloud.t.empty());
        EXPECT_EQ(drive.sweepPointCount(drive.frames()[0]), 5u);
    }

    TEST(DriveRead, PointLabelsStayAlignedWithTheFinitePoints)
    {
        TempDir dir;
        test::writeSmallDrive(dir);
        test::writeKittiBin(dir.file("lidar/a.bin"), {1, 2, 3, 0, kNaN, kNaN, kNaN, 0, 4, 5, 6, 0});
        const std::uint32_t labels[3] = {(7u << 16) | 1u, 0u, (2u << 16) | 4u};
        test::writeBytes(dir.file("gt_points/a.label"), labels, sizeof(labels));
        const Drive drive = Drive::open(dir.str());
        const std::vector<std::uint32_t> raw = drive.loadPointLabels(drive.frames()[0]);
        ASSERT_EQ(raw.size(), 3u);
        const PointCloud cloud = drive.loadSweep(drive.frames()[0]);
        const std::vector<std::uint32_t> aligned = selectBySourceIndex(cloud, raw);
        ASSERT_EQ(aligned.size(), 2u);
        EXPECT_EQ(classIdOf(aligned[0]), 1u);
        EXPECT_EQ(classIdOf(aligned[1]), 4u);
    }

    TEST(DriveRead, AsciiPcdWithIntensityRingAndTime)
    {
        TempDir dir;
        test::writeSmallDrive(dir, test::smallDriveYaml(),
                              "stamp,lidar,camera_front,camera_left\n1.5,lidar/p.pcd,,\n");
        test::writeText(dir.file("lidar/p.pcd"), "# .PCD v0.7\nVERSION 0.7\nFIELDS x y z intensity ring t\n"
                                                 "SIZE 4 4 4 4 2 4\nTYPE F F F F U U\nCOUNT 1 1 1 1 1 1\n"
                                                 "WIDTH 3\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS 3\nDATA ascii\n"
                                                 "1 2 3 10 5 100\nnan nan nan 0 6 200\n-1.5 0.25 8 12 7 300\n");
        const Drive drive = Drive::open(dir.str());
        const PointCloud cloud = drive.loadSweep(drive.frames()[0]);
        EXPECT_EQ(cloud.raw_point_count, 3u);
        EXPECT_EQ(cloud.skipped_non_finite, 1u);
        ASSERT_EQ(cloud.size(), 2u);
        EXPECT_EQ(cloud.xyz[1], Eigen::Vector3f(-1.5f, 0.25f, 8.0f));
        EXPECT_EQ(cloud.intensity, (std::vector<float>{10, 12}));
        EXPECT_EQ(cloud.ring, (std::vector<std::uint16_t>{5, 7}));
        EXPECT_EQ(cloud.t, (std::vector<float>{100, 300}));
        EXPECT_EQ(cloud.source_index, (std::vector<std::uint32_t>{0, 2}));
    }

    TEST(DriveRead, PcdFieldsOfOtherNumericTypesAndOrganisedClouds)
    {
        TempDir dir;
        test::writeSmallDrive(dir, test::smallDriveYaml(),
                              "stamp,lidar,camera_front,camera_left\n1.5,lidar/d.pcd,,\n");
        test::writeText(dir.file("lidar/d.pcd"), "VERSION 0.7\nFIELDS x y z intensity\nSIZE 8 8 8 1\nTYPE F F F U\n"
                                                 "COUNT 1 1 1 1\nWIDTH 2\nHEIGHT 2\nPOINTS 4\nDATA ascii\n"
                                                 "0.125 2 3 200\n4 5 6 7\n7 8 9 1\n-1 -2 -3 255\n");
        const Drive drive = Drive::open(dir.str());
        const PointCloud cloud = drive.loadSweep(drive.frames()[0]);
        EXPECT_EQ(cloud.raw_point_count, 4u);
        ASSERT_EQ(cloud.size(), 4u);
        EXPECT_EQ(cloud.xyz[0], Eigen::Vector3f(0.125f, 2, 3));
        EXPECT_EQ(cloud.xyz[3], Eigen::Vector3f(-1, -2, -3));
        EXPECT_EQ(cloud.intensity, (std::vector<float>{200, 7, 1, 255}));
    }

    TEST(DriveRead, BinaryCompressedPcd)
    {
        TempDir dir;
        test::writeSmallDrive(dir, test::smallDriveYaml(),
                              "stamp,lidar,camera_front,camera_left\n1.5,lidar/c.pcd,,\n");
        std::vector<std::array<float, 4>> points;
        std::vector<std::uint16_t> rings;
        for (int i = 0; i < 40; ++i)
        {
            const float f = static_cast<float>(i);
            points.push_back({f, -f, i % 10 == 3 ? kNaN : 0.5f * f, 2 * f});
            rings.push_back(static_cast<std::uint16_t>(i % 16));
        }
        writeCompressedPcd(dir.file("lidar/c.pcd"), points, rings);
        const Drive drive = Drive::open(dir.str());
        const PointCloud cloud = drive.loadSweep(drive.frames()[0]);
        EXPECT_EQ(cloud.raw_point_count, 40u);
        EXPECT_EQ(cloud.skipped_non_finite, 4u);
        ASSERT_EQ(cloud.size(), 36u);
        EXPECT_EQ(cloud.xyz[4], Eigen::Vector3f(5, -5, 2.5f));  // points 0 1 2 4 5: the 5th is i = 5
        EXPECT_EQ(cloud.intensity[4], 10.0f);
        EXPECT_EQ(cloud.ring[4], 5u);
        EXPECT_EQ(cloud.source_index[4], 5u);
    }

    TEST(DriveRead, ImagesAreBgrOfTheCamerasSize)
    {
        TempDir dir;
        test::writeSmallDrive(dir);
        const cv::Mat written = solidImage(8, 6, 200);
        ASSERT_TRUE(cv::imwrite(dir.file("camera_front/a.png"), written));
        const Drive drive = Drive::open(dir.str());
        const cv::Mat image = drive.loadImage(drive.frames()[0], "front");
        EXPECT_EQ(image.type(), CV_8UC3);
        EXPECT_EQ(cv::norm(image, written, cv::NORM_INF), 0.0);
    }

    TEST(DriveRead, GroundTruthIsTheStandardBev)
    {
        TempDir dir;
        test::writeSmallDrive(dir);
        cv::Mat gt(kBevCells, kBevCells, CV_8UC1, cv::Scalar(kGtUnknown));
        gt(cv::Rect(0, 0, 10, 20)).setTo(kGtTraversable);
        gt(cv::Rect(100, 50, 5, 5)).setTo(kGtNonTraversable);
        ASSERT_TRUE(cv::imwrite(dir.file("gt/b.png"), gt));
        const Drive drive = Drive::open(dir.str());
        const cv::Mat loaded = drive.loadGroundTruth(drive.frames()[1]);
        EXPECT_EQ(loaded.type(), CV_8UC1);
        EXPECT_EQ(cv::norm(loaded, gt, cv::NORM_INF), 0.0);
    }

    TEST(DriveRead, OptionalFieldsAndNoCameras)
    {
        TempDir dir;
        const std::string yaml = "format: trav-drive/1\nname: bare\n"
                                 "vehicle: {wheelbase: 1, track_width: 1, wheel_width: 0.1, length: 2, width: 1.2,\n"
                                 "          rear_overhang: 0.2, base_to_ground: 0.4}\n"
                                 "lidar: {folder: scans, T_vehicle_lidar: [1,0,0,0, 0,1,0,0, 0,0,1,0, 0,0,0,1]}\n"
                                 "frames: frames.csv\nposes: poses.csv\npose_max_gap: 2.5\nworld_gt: world.yaml\n";
        test::writeText(dir.file("drive.yaml"), yaml);
        test::writeText(dir.file("frames.csv"), "stamp,lidar\n7,scans/x.bin\n");
        test::writeText(dir.file("poses.csv"), "stamp,T00,T01,T02,T03,T10,T11,T12,T13,T20,T21,T22,T23\n");
        test::writeText(dir.file("world.yaml"), "image: world.png\n");
        test::fs::create_directories(dir.file("scans"));
        const Drive drive = Drive::open(dir.str());
        EXPECT_TRUE(drive.spec().cameras.empty());
        EXPECT_FALSE(drive.spec().gt.has_value());
        EXPECT_FALSE(drive.spec().point_labels.has_value());
        EXPECT_DOUBLE_EQ(*drive.spec().vehicle.rear_overhang, 0.2);
        EXPECT_DOUBLE_EQ(drive.spec().vehicle.base_to_ground, 0.4);
        EXPECT_DOUBLE_EQ(drive.poses().maxGap(), 2.5);
        EXPECT_TRUE(drive.poses().empty());
        EXPECT_EQ(*drive.worldGroundTruthPath(), dir.file("world.yaml"));
        ASSERT_EQ(drive.frames().size(), 1u);
        EXPECT_FALSE(drive.poses().poseAt(drive.frames()[0].stamp).has_value());  // no pose: not an error
    }
}  // namespace trav::drive
