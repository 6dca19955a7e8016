#include "trav/drive/CameraModel.h"

#include <gtest/gtest.h>
#include <opencv2/calib3d.hpp>

#include <random>

namespace trav::drive
{
    namespace
    {
        /// 640 x 480, fx 1000, fy 1100, principal point (320, 240), all five plumb_bob coefficients non-zero,
        /// T_camera_lidar a pure translation (0.1, -0.2, 0.3).
        CameraModel handCamera()
        {
            CameraModel camera;
            camera.name = "front";
            camera.folder = "camera_front";
            camera.width = 640;
            camera.height = 480;
            camera.K << 1000, 0, 320, 0, 1100, 240, 0, 0, 1;
            camera.distortion_model = DistortionModel::PlumbBob;
            camera.distortion = PlumbBobCoefficients{-0.2, 0.05, 0.001, -0.002, 0.01};
            camera.T_camera_lidar = Eigen::Translation3d(0.1, -0.2, 0.3) * Eigen::Isometry3d::Identity();
            return camera;
        }

        CameraModel rotatedCamera()
        {
            CameraModel camera = handCamera();
            camera.T_camera_lidar = Eigen::Translation3d(0.05, -0.3, 0.2) *
                                    Eigen::AngleAxisd(0.3, Eigen::Vector3d(0.2, -1.0, 0.4).normalized());
            return camera;
        }

        cv::Point2d opencvProjection(const CameraModel &camera, const Eigen::Vector3d &p_lidar)
        {
            const Eigen::Matrix3d R = camera.T_camera_lidar.linear();
            cv::Mat R_cv(3, 3, CV_64F);
            for (int r = 0; r < 3; ++r)
                for (int c = 0; c < 3; ++c)
                    R_cv.at<double>(r, c) = R(r, c);
            cv::Mat rvec;
            cv::Rodrigues(R_cv, rvec);
            const Eigen::Vector3d t = camera.T_camera_lidar.translation();
            const cv::Mat tvec = (cv::Mat_<double>(3, 1) << t.x(), t.y(), t.z());
            const cv::Mat K = (cv::Mat_<double>(3, 3) << camera.K(0, 0), 0, camera.K(0, 2), 0, camera.K(1, 1),
                               camera.K(1, 2), 0, 0, 1);
            const PlumbBobCoefficients &d = camera.distortion;
            const cv::Mat coefficients = (cv::Mat_<double>(1, 5) << d.k1, d.k2, d.p1, d.p2, d.k3);
            std::vector<cv::Point3d> points = {{p_lidar.x(), p_lidar.y(), p_lidar.z()}};
            std::vector<cv::Point2d> pixels;
            cv::projectPoints(points, rvec, tvec, K, coefficients, pixels);
            return pixels[0];
        }
    }  // namespace

    TEST(CameraModel, ProjectsAKnownPointToItsHandComputedPixelWithDistortion)
    {
        // p_cam = p_lidar + (0.1, -0.2, 0.3) = (0.5, 0.25, 2.0): x = 0.25, y = 0.125, r^2 = 0.078125.
        // radial = 1 - 0.2 r^2 + 0.05 r^4 + 0.01 r^6 = 0.98468494415283203125
        // x' = 0.25 radial + 2 (0.001)(0.25)(0.125) - 0.002 (r^2 + 2 (0.0625)) = 0.245827486038208...
        // y' = 0.125 radial + 0.001 (r^2 + 2 (0.015625)) + 2 (-0.002)(0.25)(0.125) = 0.123069993019104...
        // u = 1000 x' + 320, v = 1100 y' + 240.
        const std::optional<CameraPixel> pixel = handCamera().projectWithDepth(Eigen::Vector3d(0.4, 0.45, 1.7));
        ASSERT_TRUE(pixel.has_value());
        EXPECT_NEAR(pixel->uv.x(), 565.827486038208, 1e-9);
        EXPECT_NEAR(pixel->uv.y(), 375.3769923210144, 1e-9);
        EXPECT_DOUBLE_EQ(pixel->depth, 2.0);
        EXPECT_EQ(*handCamera().project(Eigen::Vector3d(0.4, 0.45, 1.7)), pixel->uv);
    }

    TEST(CameraModel, WithoutDistortionIsThePinholeModel)
    {
        CameraModel camera = handCamera();
        camera.distortion_model = DistortionModel::None;
        camera.distortion = {};
        const auto uv = camera.project(Eigen::Vector3d(0.4, 0.45, 1.7));
        ASSERT_TRUE(uv.has_value());
        EXPECT_NEAR(uv->x(), 1000 * 0.25 + 320, 1e-12);
        EXPECT_NEAR(uv->y(), 1100 * 0.125 + 240, 1e-12);
    }

    TEST(CameraModel, AgreesWithOpenCvProjectPoints)
    {
        const CameraModel camera = rotatedCamera();
        std::mt19937 random(7);
        std::uniform_real_distribution<double> lateral(-1.5, 1.5);
        std::uniform_real_distribution<double> depth(0.5, 10.0);
        int compared = 0;
        for (int i = 0; i < 2000; ++i)
        {
            const Eigen::Vector3d p(lateral(random), lateral(random), depth(random));
            const std::optional<Eigen::Vector2d> uv = camera.project(p);
            if (!uv)
                continue;
            const cv::Point2d expected = opencvProjection(camera, p);
            EXPECT_NEAR(uv->x(), expected.x, 1e-7);
            EXPECT_NEAR(uv->y(), expected.y, 1e-7);
            ++compared;
        }
        EXPECT_GT(compared, 200);
    }

    TEST(CameraModel, PointsBehindOrOnTheCameraPlaneHaveNoPixel)
    {
        const CameraModel camera = handCamera();  // camera z = lidar z + 0.3
        EXPECT_FALSE(camera.project(Eigen::Vector3d(0.0, 0.0, -0.3)).has_value());
        EXPECT_FALSE(camera.project(Eigen::Vector3d(0.0, 0.0, -0.3 + 1e-7)).has_value());
        EXPECT_FALSE(camera.project(Eigen::Vector3d(-0.1, 0.2, -5.0)).has_value());
        EXPECT_TRUE(camera.project(Eigen::Vector3d(-0.1, 0.2, 1.0)).has_value());
    }

    TEST(CameraModel, PointsOutsideTheImageHaveNoPixel)
    {
        CameraModel camera = handCamera();
        camera.distortion_model = DistortionModel::None;
        camera.distortion = {};
        camera.T_camera_lidar = Eigen::Isometry3d::Identity();
        // u = 1000 x / z + 320: the image spans -0.5 <= u < 639.5.
        EXPECT_TRUE(camera.project(Eigen::Vector3d(-0.3204, 0.0, 1.0)).has_value());   // u = -0.4
        EXPECT_FALSE(camera.project(Eigen::Vector3d(-0.3206, 0.0, 1.0)).has_value());  // u = -0.6
        EXPECT_TRUE(camera.project(Eigen::Vector3d(0.3194, 0.0, 1.0)).has_value());    // u = 639.4
        EXPECT_FALSE(camera.project(Eigen::Vector3d(0.3196, 0.0, 1.0)).has_value());   // u = 639.6
        EXPECT_FALSE(camera.project(Eigen::Vector3d(0.0, 0.3, 1.0)).has_value());      // v = 570
        EXPECT_FALSE(camera.project(Eigen::Vector3d(5.0, 5.0, 1.0)).has_value());
    }

    TEST(CameraModel, RejectsPointsWhereTheRadialDistortionFoldsBack)
    {
        // k1 = -0.5: r (1 - 0.5 r^2) peaks at r = 0.816 and falls again; r = 1.2 lands at 0.336, inside the
        // image by OpenCV's formula, though the point is far outside the field of view.
        CameraModel camera;
        camera.name = "wide";
        camera.folder = "wide";
        camera.width = 640;
        camera.height = 480;
        camera.K << 500, 0, 320, 0, 500, 240, 0, 0, 1;
        camera.distortion_model = DistortionModel::PlumbBob;
        camera.distortion.k1 = -0.5;
        const Eigen::Vector3d folded(1.2, 0.0, 1.0);
        const cv::Point2d opencv = opencvProjection(camera, folded);
        EXPECT_NEAR(opencv.x, 320 + 500 * 1.2 * (1 - 0.5 * 1.44), 1e-9);
        EXPECT_FALSE(camera.project(folded).has_value());
        EXPECT_TRUE(camera.project(Eigen::Vector3d(0.5, 0.0, 1.0)).has_value());
    }

    TEST(CameraModel, ValidateNamesTheBadField)
    {
        EXPECT_EQ(handCamera().validate(), "");
        CameraModel camera = handCamera();
        camera.K(1, 1) = 0.0;
        EXPECT_NE(camera.validate().find("K"), std::string::npos);
        camera = handCamera();
        camera.width = 0;
        EXPECT_NE(camera.validate().find("width"), std::string::npos);
        camera = handCamera();
        camera.distortion_model = DistortionModel::None;
        EXPECT_NE(camera.validate().find("distortion"), std::string::npos);
        camera = handCamera();
        camera.name = "front,left";
        EXPECT_NE(camera.validate().find("name"), std::string::npos);
    }
}  // namespace trav::drive
