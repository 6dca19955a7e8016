// The two real drives of shared/data load, and their calibration projects LiDAR points where they belong.
#include "trav/drive/Drive.h"
#include "trav/drive/RigidTransform.h"

#include "DriveTestSupport.h"

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <set>

namespace trav::drive
{
    namespace
    {
        std::string realDrive(const std::string &name)
        {
            const std::string data = test::sharedDataDir();
            if (data.empty())
                return "";
            const std::string folder = (test::fs::path(data) / name).string();
            return test::fs::is_directory(folder) ? folder : "";
        }

#define TRAV_REQUIRE_REAL_DRIVE(folder, name)                                                                  \
    const std::string folder = realDrive(name);                                                              \
    if (folder.empty())                                                                                      \
    GTEST_SKIP() << "shared data drive '" << name << "' not found (TRAV_SHARED_DATA_DIR); skipping"

        struct ProjectionCount
        {
            std::size_t in_front = 0;  ///< points with positive depth in the camera
            std::size_t inside = 0;    ///< of those, points that land in the image
            double fraction() const
            {
                return in_front == 0 ? 0.0 : static_cast<double>(inside) / static_cast<double>(in_front);
            }
        };

        ProjectionCount countProjections(const CameraModel &camera, const PointCloud &cloud)
        {
            ProjectionCount count;
            for (const Eigen::Vector3f &p : cloud.xyz)
            {
                const Eigen::Vector3d p_lidar = p.cast<double>();
                if ((camera.T_camera_lidar * p_lidar).z() <= 0.0)
                    continue;
                ++count.in_front;
                count.inside += camera.project(p_lidar).has_value() ? 1 : 0;
            }
            return count;
        }

        struct LabelAgreement
        {
            std::size_t compared = 0;
            std::size_t agreeing = 0;
            void add(bool agrees)
            {
                ++compared;
                agreeing += agrees ? 1 : 0;
            }
            double fraction() const
            {
                return compared == 0 ? 0.0 : static_cast<double>(agreeing) / static_cast<double>(compared);
            }
        };

        cv::Point pixelOf(const Eigen::Vector2d &uv)
        {
            return {static_cast<int>(std::lround(uv.x())), static_cast<int>(std::lround(uv.y()))};
        }
    }  // namespace

    TEST(RealDrives, Rellis3dFrameLoads)
    {
        TRAV_REQUIRE_REAL_DRIVE(folder, "rellis3d-frame");
        const Drive drive = Drive::open(folder);
        ASSERT_EQ(drive.frames().size(), 1u);
        const Frame &frame = drive.frames()[0];
        EXPECT_EQ(frame.stamp_text, "1581624663.149");
        EXPECT_EQ(frame.stem, "000104");
        const auto pose = drive.poses().poseAt(frame.stamp);
        ASSERT_TRUE(pose.has_value());
        EXPECT_TRUE(pose->isApprox(Eigen::Isometry3d::Identity()));
        EXPECT_DOUBLE_EQ(drive.spec().vehicle.rearOverhang(), 0.35);

        const PointCloud cloud = drive.loadSweep(frame);
        EXPECT_EQ(cloud.raw_point_count, 131072u);
        EXPECT_EQ(cloud.size() + cloud.skipped_non_finite, 131072u);
        EXPECT_EQ(cloud.intensity.size(), cloud.size());
        std::cout << "[ rellis3d ] finite points " << cloud.size() << " of " << cloud.raw_point_count << "\n";

        ASSERT_EQ(drive.spec().cameras.size(), 1u);
        const CameraModel &camera = drive.spec().cameras[0];
        const cv::Mat image = drive.loadImage(frame, camera.name);
        EXPECT_EQ(image.cols, camera.width);
        EXPECT_EQ(image.rows, camera.height);
        EXPECT_EQ(image.cols, 1920);
        EXPECT_EQ(image.rows, 1200);

        const std::vector<std::uint32_t> labels = drive.loadPointLabels(frame);
        EXPECT_EQ(labels.size(), 131072u);
        const std::vector<std::uint32_t> aligned = selectBySourceIndex(cloud, labels);
        EXPECT_EQ(aligned.size(), cloud.size());
        std::size_t named = 0;
        for (const std::uint32_t label : aligned)
            named += drive.spec().point_labels->names.count(classIdOf(label));
        EXPECT_EQ(named, aligned.size()) << "every class id of the sweep is in drive.yaml's names";
    }

    TEST(RealDrives, Rellis3dProjectedPointLabelsAgreeWithThePixelLabels)
    {
        // The drive's calibration projects labelled points onto pixels of the same class: overall (large
        // regions of grass, trees, bushes), and for the small class 'person' (17), whose pixels cover about 2 %
        // of the image, so that agreement there means the projection is right to a few tens of pixels.
        TRAV_REQUIRE_REAL_DRIVE(folder, "rellis3d-frame");
        const Drive drive = Drive::open(folder);
        const Frame &frame = drive.frames()[0];
        const PointCloud cloud = drive.loadSweep(frame);
        const std::vector<std::uint32_t> labels = selectBySourceIndex(cloud, drive.loadPointLabels(frame));
        const cv::Mat pixel_labels = cv::imread(drive.pathOf("camera_front_labels/" + frame.stem + ".png"),
                                                cv::IMREAD_UNCHANGED);
        ASSERT_FALSE(pixel_labels.empty());
        const CameraModel &camera = drive.spec().cameras[0];
        constexpr std::uint16_t kPerson = 17;
        LabelAgreement all, person;
        for (std::size_t i = 0; i < cloud.size(); ++i)
        {
            const auto uv = camera.project(cloud.xyz[i].cast<double>());
            const std::uint16_t point_class = classIdOf(labels[i]);
            if (!uv || point_class == 0)
                continue;
            const std::uint8_t pixel_class = pixel_labels.at<std::uint8_t>(pixelOf(*uv));
            if (pixel_class != 0)
                all.add(pixel_class == point_class);
            if (point_class == kPerson)
                person.add(pixel_class == kPerson);
        }
        const ProjectionCount count = countProjections(camera, cloud);
        std::cout << "[ rellis3d ] in front of the camera " << count.in_front << ", in the image " << count.inside
                  << " (" << count.fraction() << "); labelled points compared " << all.compared << ", same class "
                  << all.fraction() << "; person points " << person.compared << ", on person pixels "
                  << person.fraction() << "\n";
        EXPECT_GT(count.fraction(), 0.1);  // a narrow camera (fx 2814 px: 38 degrees across)
        EXPECT_GT(all.compared, 5000u);
        EXPECT_GT(all.fraction(), 0.7);
        EXPECT_GT(person.compared, 100u);
        EXPECT_GT(person.fraction(), 0.6);
    }

    TEST(RealDrives, TradrOffroadLoads)
    {
        TRAV_REQUIRE_REAL_DRIVE(folder, "tradr-offroad");
        const Drive drive = Drive::open(folder);
        ASSERT_EQ(drive.frames().size(), 1u);
        const Frame &frame = drive.frames()[0];
        EXPECT_EQ(frame.stamp_text, "1725981157.851716757");
        EXPECT_EQ(drive.poses().size(), 57u);
        EXPECT_DOUBLE_EQ(drive.poses().maxGap(), 5.0);
        EXPECT_DOUBLE_EQ(drive.spec().vehicle.base_to_ground, 0.068);
        for (const Eigen::Isometry3d &pose : drive.poses().poses())
            EXPECT_LT(orthonormalityError(pose.linear()), 1e-12);

        const auto pose = drive.poses().poseAt(frame.stamp);
        ASSERT_TRUE(pose.has_value());
        const auto &stamps = drive.poses().stamps();
        const std::size_t after = static_cast<std::size_t>(
            std::upper_bound(stamps.begin(), stamps.end(), frame.stamp) - stamps.begin());
        ASSERT_GT(after, 0u);
        ASSERT_LT(after, stamps.size());
        const Eigen::Vector3d a = drive.poses().poses()[after - 1].translation();
        const Eigen::Vector3d b = drive.poses().poses()[after].translation();
        const double fraction = (frame.stamp - stamps[after - 1]) / (stamps[after] - stamps[after - 1]);
        EXPECT_TRUE(pose->translation().isApprox(a + fraction * (b - a), 1e-9));
        // Half-way to the next pose (1.4 s later, within pose_max_gap = 5 s) the pose is interpolated.
        const double mid_stamp = 0.5 * (stamps[after - 1] + stamps[after]);
        const auto mid = drive.poses().poseAt(mid_stamp);
        ASSERT_TRUE(mid.has_value());
        const double mid_fraction = (mid_stamp - stamps[after - 1]) / (stamps[after] - stamps[after - 1]);
        EXPECT_NEAR(mid_fraction, 0.5, 1e-6);  // stamps near 1.7e9 s are doubles 2.4e-7 s apart
        EXPECT_TRUE(mid->translation().isApprox(a + mid_fraction * (b - a), 1e-12));
        std::cout << "[ tradr ] pose at the frame: between poses " << after - 1 << " and " << after
                  << " (fraction " << fraction << "), translation " << pose->translation().transpose() << "\n";

        const PointCloud cloud = drive.loadSweep(frame);
        EXPECT_EQ(cloud.raw_point_count, 131072u);
        const double nan_fraction =
            static_cast<double>(cloud.skipped_non_finite) / static_cast<double>(cloud.raw_point_count);
        std::cout << "[ tradr ] finite points " << cloud.size() << ", skipped " << cloud.skipped_non_finite << " ("
                  << nan_fraction << ")\n";
        EXPECT_GT(nan_fraction, 0.25);
        EXPECT_LT(nan_fraction, 0.31);
        EXPECT_EQ(cloud.intensity.size(), cloud.size());
        EXPECT_EQ(cloud.t.size(), cloud.size());
        EXPECT_TRUE(cloud.ring.empty());
        EXPECT_EQ(cloud.source_index.size(), cloud.size());

        ASSERT_EQ(drive.spec().cameras.size(), 3u);
        for (const CameraModel &camera : drive.spec().cameras)
        {
            ASSERT_EQ(frame.camera_files.count(camera.name), 1u);
            const cv::Mat image = drive.loadImage(frame, camera.name);
            EXPECT_EQ(image.cols, 1920);
            EXPECT_EQ(image.rows, 1200);
            EXPECT_EQ(image.type(), CV_8UC3);
        }
    }

    TEST(RealDrives, TradrCamerasSeeAGoodFractionOfThePointsInFrontOfThem)
    {
        TRAV_REQUIRE_REAL_DRIVE(folder, "tradr-offroad");
        const Drive drive = Drive::open(folder);
        const PointCloud cloud = drive.loadSweep(drive.frames()[0]);
        for (const CameraModel &camera : drive.spec().cameras)
        {
            const ProjectionCount count = countProjections(camera, cloud);
            std::cout << "[ tradr ] camera " << camera.name << ": in front " << count.in_front << ", in the image "
                      << count.inside << " (" << count.fraction() << ")\n";
            EXPECT_GT(count.in_front, cloud.size() / 4);
            EXPECT_GT(count.fraction(), 0.3) << camera.name;
        }
    }
}  // namespace trav::drive
