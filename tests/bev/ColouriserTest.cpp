// Colouring: eq. 1 exactly as drive::CameraModel projects, the depth buffer hides occluded points, the
// most central camera wins, and bad images are rejected.
#include "trav/bev/Colouriser.h"

#include "BevTestSupport.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace trav::bev
{
    namespace
    {
        using test::coordinateImage;
        using test::expectInputError;
        using test::forwardCamera;
        using test::pixelOfColour;
        using test::uniformImage;

        /// The pixel CameraModel says a point lands on: (round(u), round(v)).
        cv::Point modelPixel(const drive::CameraModel &camera, const Eigen::Vector3f &p)
        {
            const auto uv = camera.project(p.cast<double>());
            return {static_cast<int>(std::floor(uv->x() + 0.5)), static_cast<int>(std::floor(uv->y() + 0.5))};
        }

        drive::CameraModel distortedCamera()
        {
            drive::CameraModel camera = forwardCamera("front", 640, 480, 400.0);
            camera.K(0, 1) = 0.5;  // skew, which CameraModel applies
            camera.distortion_model = drive::DistortionModel::PlumbBob;
            camera.distortion = {-0.25, 0.07, 0.001, -0.0005, -0.01};
            camera.T_camera_lidar.translation() = Eigen::Vector3d(0.05, -0.1, 0.2);
            camera.T_camera_lidar.linear() =
                camera.T_camera_lidar.linear() * Eigen::AngleAxisd(0.1, Eigen::Vector3d(0.2, 1.0, 0.3).normalized());
            return camera;
        }

        /// Grid points on the plane x = `depth` (LiDAR frame), |y|, |z| <= half, `step` apart.
        void addPlane(std::vector<Eigen::Vector3f> &points, float depth, float half, float step)
        {
            const int n = static_cast<int>(std::lround(2.0f * half / step));
            for (int i = 0; i <= n; ++i)
                for (int j = 0; j <= n; ++j)
                    points.emplace_back(depth, -half + step * static_cast<float>(i), -half + step * static_cast<float>(j));
        }
    }  // namespace

    TEST(Colouriser, AKnownPointTakesTheColourOfItsKnownPixel)
    {
        // Pinhole f = 100 px, principal point (49.5, 39.5): the LiDAR point (2, -0.5, 0.25) is at camera
        // (0.5, -0.25, 2), i.e. u = 100 * 0.25 + 49.5 = 74.5, v = 100 * -0.125 + 39.5 = 27.
        const drive::CameraModel camera = forwardCamera("front", 100, 80, 100.0);
        const Eigen::Vector3f p(2.0f, -0.5f, 0.25f);
        const auto pixel = camera.projectWithDepth(p.cast<double>());
        ASSERT_TRUE(pixel.has_value());
        EXPECT_NEAR(pixel->uv.x(), 74.5, 1e-12);
        EXPECT_NEAR(pixel->uv.y(), 27.0, 1e-12);
        EXPECT_NEAR(pixel->depth, 2.0, 1e-12);

        Colouriser colouriser({camera});
        std::vector<PointColour> colours;
        const ColourStats stats = colouriser.colourise({p}, {coordinateImage(100, 80)}, colours);
        ASSERT_EQ(colours.size(), 1u);
        ASSERT_TRUE(colours[0].coloured());
        EXPECT_EQ(colours[0].camera, 0);
        EXPECT_EQ(pixelOfColour(colours[0].b, colours[0].g, colours[0].r), cv::Point(75, 27));  // round(74.5) = 75
        EXPECT_EQ(stats.points, 1u);
        EXPECT_EQ(stats.in_view, 1u);
        EXPECT_EQ(stats.coloured, 1u);
        EXPECT_EQ(stats.per_camera, std::vector<std::size_t>{1u});
    }

    TEST(Colouriser, ProjectsExactlyLikeTheCameraModelWithDistortion)
    {
        const drive::CameraModel camera = distortedCamera();
        std::mt19937 random(3);
        std::uniform_real_distribution<float> lateral(-12.0f, 12.0f);
        std::uniform_real_distribution<float> ahead(-2.0f, 15.0f);
        std::vector<Eigen::Vector3f> points;
        for (int i = 0; i < 20000; ++i)
            points.emplace_back(ahead(random), lateral(random), lateral(random));
        BevOptions options;
        options.depth_test = false;  // every point the model sees must be coloured
        Colouriser colouriser({camera}, options);
        std::vector<PointColour> colours;
        colouriser.colourise(points, {coordinateImage(640, 480)}, colours);
        std::size_t seen = 0, compared = 0;
        for (std::size_t i = 0; i < points.size(); ++i)
        {
            const auto uv = camera.project(points[i].cast<double>());
            const bool near_an_edge = uv && (std::fabs(uv->x() + 0.5 - std::round(uv->x() + 0.5)) < 1e-3 ||
                                             std::fabs(uv->y() + 0.5 - std::round(uv->y() + 0.5)) < 1e-3);
            if (near_an_edge)
                continue;  // float and double may round a pixel edge either way
            ++compared;
            ASSERT_EQ(colours[i].coloured(), uv.has_value()) << "point " << points[i].transpose();
            if (!uv)
                continue;
            ++seen;
            EXPECT_EQ(pixelOfColour(colours[i].b, colours[i].g, colours[i].r), modelPixel(camera, points[i]));
        }
        EXPECT_GT(seen, 2000u);
        EXPECT_GT(compared, 19000u);
    }

    TEST(Colouriser, RejectsPointsWhereTheDistortionFoldsOverLikeTheCameraModel)
    {
        // k1 = -0.5: r_d = r (1 - 0.5 r^2) stops growing at r^2 = 2/3; beyond, points fold back into the image.
        drive::CameraModel camera = forwardCamera("wide", 400, 400, 100.0);
        camera.distortion_model = drive::DistortionModel::PlumbBob;
        camera.distortion = {-0.5, 0.0, 0.0, 0.0, 0.0};
        BevOptions options;
        options.depth_test = false;
        Colouriser colouriser({camera}, options);
        std::vector<Eigen::Vector3f> points;
        for (float r : {0.5f, 0.8f, 0.81f, 0.82f, 0.9f, 1.0f, 1.1f, 1.3f})  // r = |y| / x, sqrt(2/3) = 0.8165
            points.emplace_back(1.0f, -r, 0.0f);
        std::vector<PointColour> colours;
        colouriser.colourise(points, {uniformImage(400, 400, {1, 2, 3})}, colours);
        for (std::size_t i = 0; i < points.size(); ++i)
            EXPECT_EQ(colours[i].coloured(), camera.project(points[i].cast<double>()).has_value())
                << "r = " << -points[i].y();
        EXPECT_TRUE(colours[0].coloured());
        EXPECT_TRUE(colours[1].coloured());
        EXPECT_FALSE(colours[3].coloured());
        EXPECT_FALSE(colours[6].coloured());  // r = 1.1 would land at r_d = 0.435, inside the image
    }

    TEST(Colouriser, PointsBehindANearBoxTakeNoColourFromTheCamera)
    {
        // A wall 10 m ahead, a 1 m box face 3 m ahead, both sampled about every 0.25 degrees as a LiDAR
        // from another viewpoint would: the wall points behind the box are hidden from the camera.
        const drive::CameraModel camera = forwardCamera("front", 640, 480, 500.0);
        std::vector<Eigen::Vector3f> points;
        addPlane(points, 10.0f, 4.0f, 0.04f);
        const std::size_t wall_points = points.size();
        addPlane(points, 3.0f, 0.5f, 0.0125f);
        Colouriser colouriser({camera});
        std::vector<PointColour> colours;
        const ColourStats stats = colouriser.colourise(points, {uniformImage(640, 480, {10, 20, 30})}, colours);

        std::size_t behind = 0, beside = 0;
        for (std::size_t i = 0; i < wall_points; ++i)
        {
            // Seen from the camera, the box covers |y|, |z| < 0.5 * 10 / 3 = 1.667 m of the wall.
            const float extent = std::max(std::fabs(points[i].y()), std::fabs(points[i].z()));
            const bool in_view = camera.project(points[i].cast<double>()).has_value();
            if (extent < 1.45f)
            {
                EXPECT_FALSE(colours[i].coloured()) << "hidden wall point " << points[i].transpose();
                ++behind;
            }
            else if (extent > 1.9f && in_view)
            {
                EXPECT_TRUE(colours[i].coloured()) << "visible wall point " << points[i].transpose();
                ++beside;
            }
        }
        for (std::size_t i = wall_points; i < points.size(); ++i)
            EXPECT_TRUE(colours[i].coloured()) << "box point " << points[i].transpose();
        EXPECT_GT(behind, 4000u);
        EXPECT_GT(beside, 5000u);
        EXPECT_GE(stats.hidden, behind);

        // Without the depth test, the hidden wall points would take the box's pixels' colour.
        BevOptions no_depth_test;
        no_depth_test.depth_test = false;
        Colouriser plain({camera}, no_depth_test);
        plain.colourise(points, {uniformImage(640, 480, {10, 20, 30})}, colours);
        std::size_t coloured_behind = 0;
        for (std::size_t i = 0; i < wall_points; ++i)
            coloured_behind += std::max(std::fabs(points[i].y()), std::fabs(points[i].z())) < 1.45f && colours[i].coloured();
        EXPECT_EQ(coloured_behind, behind);
    }

    TEST(Colouriser, SlopingGroundIsNotHiddenByNearerGround)
    {
        // Flat ground 1 m below a forward camera, sampled in rings 0.5 degrees apart out to 40 m: every
        // ground point in view keeps its colour (the buffer looks for occluders beside and above a point).
        const drive::CameraModel camera = forwardCamera("front", 1280, 720, 1000.0);
        std::vector<Eigen::Vector3f> points;
        for (double depression = 1.5; depression < 20.0; depression += 0.5)
            for (double azimuth = -30.0; azimuth <= 30.0; azimuth += 0.18)
            {
                const double range = 1.0 / std::tan(depression * M_PI / 180.0);
                points.emplace_back(static_cast<float>(range * std::cos(azimuth * M_PI / 180.0)),
                                    static_cast<float>(range * std::sin(azimuth * M_PI / 180.0)), -1.0f);
            }
        Colouriser colouriser({camera});
        std::vector<PointColour> colours;
        const ColourStats stats = colouriser.colourise(points, {uniformImage(1280, 720, {1, 1, 1})}, colours);
        EXPECT_GT(stats.in_view, 5000u);
        EXPECT_EQ(stats.hidden, 0u);
        EXPECT_EQ(stats.coloured, stats.in_view);
    }

    TEST(Colouriser, TheMostCentralCameraColoursAPointSeveralSee)
    {
        // Camera 0 looks ahead, camera 1 30 degrees to the left; both see azimuths 10 and 20 degrees.
        const drive::CameraModel ahead = forwardCamera("ahead", 640, 480, 400.0);
        const drive::CameraModel left = forwardCamera("left", 640, 480, 400.0, 30.0 * M_PI / 180.0);
        const auto at = [](double azimuth_deg)
        {
            const double a = azimuth_deg * M_PI / 180.0;
            return Eigen::Vector3f(static_cast<float>(5.0 * std::cos(a)), static_cast<float>(5.0 * std::sin(a)), 0.0f);
        };
        const std::vector<Eigen::Vector3f> points = {at(10.0), at(20.0), at(-20.0), at(50.0), at(180.0)};
        Colouriser colouriser({ahead, left});
        std::vector<PointColour> colours;
        const ColourStats stats = colouriser.colourise(
            points, {uniformImage(640, 480, {0, 0, 255}), uniformImage(640, 480, {255, 0, 0})}, colours);
        EXPECT_EQ(colours[0].camera, 0);  // 10 degrees from camera 0's axis, 20 from camera 1's
        EXPECT_EQ(colours[0].r, 255);
        EXPECT_EQ(colours[1].camera, 1);  // 20 from camera 0's, 10 from camera 1's
        EXPECT_EQ(colours[1].b, 255);
        EXPECT_EQ(colours[2].camera, 0);  // only camera 0 sees it
        EXPECT_EQ(colours[3].camera, 1);  // only camera 1 sees it
        EXPECT_FALSE(colours[4].coloured());  // behind both
        EXPECT_EQ(colours[4].b + colours[4].g + colours[4].r, 0);
        EXPECT_EQ(stats.per_camera, (std::vector<std::size_t>{2u, 2u}));
        EXPECT_EQ(stats.coloured, 4u);
        EXPECT_EQ(stats.cameras_used, 2u);

        // Without camera 0's image, camera 1 colours what it sees; a missing image is an empty Mat or absent.
        colouriser.colourise(points, {cv::Mat(), uniformImage(640, 480, {255, 0, 0})}, colours);
        EXPECT_EQ(colours[0].camera, 1);
        EXPECT_FALSE(colours[2].coloured());
        const ColourStats none = colouriser.colourise(points, {}, colours);
        EXPECT_EQ(none.coloured, 0u);
        EXPECT_EQ(none.cameras_used, 0u);
        EXPECT_EQ(colours.size(), points.size());
    }

    TEST(Colouriser, RejectsImagesOfTheWrongSizeOrTypeNamingTheCamera)
    {
        Colouriser colouriser({forwardCamera("front", 640, 480, 400.0)});
        std::vector<PointColour> colours;
        const std::vector<Eigen::Vector3f> points = {{5.0f, 0.0f, 0.0f}};
        expectInputError([&] { colouriser.colourise(points, {uniformImage(320, 240, {0, 0, 0})}, colours); },
                         {"camera 'front'", "320 x 240", "expected 640 x 480"});
        expectInputError([&] { colouriser.colourise(points, {cv::Mat(480, 640, CV_8UC1, cv::Scalar(0))}, colours); },
                         {"camera 'front'", "CV_8UC1", "CV_8UC3"});
        expectInputError(
            [&] { colouriser.colourise(points, {cv::Mat(), uniformImage(640, 480, {0, 0, 0})}, colours); },
            {"2 images for 1 cameras"});
        drive::CameraModel bad = forwardCamera("bad", 640, 480, 400.0);
        bad.K(0, 0) = -1.0;
        expectInputError([&] { Colouriser({bad}); }, {"camera 'bad'", "fx"});
    }
}  // namespace trav::bev
