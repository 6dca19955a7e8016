#include "SimTestSupport.h"

#include "trav/sim/Sensors.h"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>

namespace trav::sim::test
{
    namespace
    {
        constexpr double kPi = 3.14159265358979323846;

        World flatWorld(std::vector<WorldObject> objects = {})
        {
            FlatWorldSpec spec;
            spec.objects = std::move(objects);
            return makeFlatWorld(spec);
        }

        LidarOptions smallLidar()
        {
            LidarOptions options;
            options.beams = 16;
            options.columns = 360;
            return options;
        }

        /// A LiDAR 1.8 m above flat ground at the origin, level.
        Eigen::Isometry3d lidarPose()
        {
            return Eigen::Isometry3d(Eigen::Translation3d(0.0, 0.0, 1.8));
        }
    }  // namespace

    TEST(Lidar, RangesMatchTheGeometryOfFlatGround)
    {
        LidarOptions options = smallLidar();
        options.range_noise_sigma = 0.0;
        options.dropout_probability = 0.0;
        const SimulatedSweep sweep = simulateSweep(flatWorld(), lidarPose(), options, 1);
        ASSERT_EQ(sweep.xyz.size(), static_cast<std::size_t>(16 * 360));
        for (int beam = 0; beam < options.beams; ++beam)
        {
            const double elevation = (-25.0 + 40.0 * beam / 15.0) * kPi / 180.0;
            const double expected = elevation < 0.0 ? 1.8 / std::sin(-elevation) : 0.0;
            for (int column = 0; column < options.columns; column += 17)
            {
                const Eigen::Vector3f &p = sweep.xyz[static_cast<std::size_t>(beam * options.columns + column)];
                if (elevation >= 0.0 || expected > options.max_range)
                {
                    EXPECT_FALSE(p.allFinite()) << beam;
                    continue;
                }
                ASSERT_TRUE(p.allFinite()) << beam << " " << column;
                EXPECT_NEAR(p.norm(), expected, 1e-3) << beam;
                EXPECT_NEAR(p.z(), -1.8, 1e-3);
                EXPECT_NEAR(std::atan2(p.y(), p.x()), std::remainder(2.0 * kPi * column / 360.0, 2.0 * kPi), 1e-5);
                const float intensity = sweep.intensity[static_cast<std::size_t>(beam * options.columns + column)];
                EXPECT_GT(intensity, 0.0f);
                EXPECT_LE(intensity, lidarReflectivity(SurfaceClass::Asphalt) * 1.2);
            }
        }
    }

    TEST(Lidar, HasRangeNoiseAndAFewPercentDropouts)
    {
        const LidarOptions options = smallLidar();
        const SimulatedSweep sweep = simulateSweep(flatWorld(), lidarPose(), options, 2);
        int ground_rays = 0;
        int lost = 0;
        double sum_squares = 0.0;
        for (int beam = 0; beam < 8; ++beam)  // the beams below -6 deg all reach the ground within 60 m
        {
            const double elevation = (-25.0 + 40.0 * beam / 15.0) * kPi / 180.0;
            for (int column = 0; column < options.columns; ++column)
            {
                const Eigen::Vector3f &p = sweep.xyz[static_cast<std::size_t>(beam * options.columns + column)];
                ++ground_rays;
                if (!p.allFinite())
                {
                    ++lost;
                    continue;
                }
                const double error = p.norm() - 1.8 / std::sin(-elevation);
                sum_squares += error * error;
            }
        }
        const double dropout = static_cast<double>(lost) / ground_rays;
        EXPECT_GT(dropout, 0.005);
        EXPECT_LT(dropout, 0.04);
        EXPECT_NEAR(std::sqrt(sum_squares / (ground_rays - lost)), options.range_noise_sigma, 0.004);
        const drive::PointCloud finite = sweep.finitePoints();
        const drive::PointCloud all = sweep.allPoints();
        EXPECT_EQ(all.size(), sweep.xyz.size());
        EXPECT_EQ(finite.size() + finite.skipped_non_finite, sweep.xyz.size());
        EXPECT_TRUE(finite.validate().empty());
    }

    TEST(Lidar, PointsAreInTheLidarFrameOfAnyPose)
    {
        Eigen::Isometry3d T_world_lidar = Eigen::Isometry3d::Identity();
        T_world_lidar.linear() =
            (Eigen::AngleAxisd(1.0, Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(0.08, Eigen::Vector3d::UnitY()) *
             Eigen::AngleAxisd(-0.05, Eigen::Vector3d::UnitX()))
                .toRotationMatrix();
        T_world_lidar.translation() = Eigen::Vector3d(12.0, -4.0, 1.9);
        const SimulatedSweep sweep = simulateSweep(flatWorld(), T_world_lidar, smallLidar(), 3);
        int finite = 0;
        for (const Eigen::Vector3f &p : sweep.xyz)
        {
            if (!p.allFinite())
                continue;
            ++finite;
            EXPECT_NEAR((T_world_lidar * p.cast<double>()).z(), 0.0, 0.1);  // on the ground, 2 cm noise
        }
        EXPECT_GT(finite, 16 * 360 / 3);
    }

    TEST(Lidar, BadOptionsAreNamed)
    {
        LidarOptions options;
        options.beams = 0;
        EXPECT_NE(options.validate().find("beams"), std::string::npos);
        options = LidarOptions{};
        options.max_range = 0.1;
        EXPECT_NE(options.validate().find("max_range"), std::string::npos);
        options = LidarOptions{};
        options.dropout_probability = 1.0;
        EXPECT_NE(options.validate().find("dropout_probability"), std::string::npos);
        EXPECT_THROW(simulateSweep(flatWorld(), lidarPose(), options, 1), InputError);
        EXPECT_TRUE(LidarOptions{}.validate().empty());
    }

    TEST(Camera, AKnownObjectAppearsWhereCameraModelProjectsIt)
    {
        CameraOptions camera;
        camera.width = 320;
        camera.height = 200;
        camera.fx = 200.0;
        camera.fy = 200.0;
        camera.render_scale = 1.0;
        camera.noise_sigma = 0.0;
        const LidarOptions lidar;
        const drive::CameraModel model = cameraModel(camera, lidar);
        const Eigen::Isometry3d T_world_vehicle(Eigen::Translation3d(-20.0, 3.0, 0.0));
        const Eigen::Isometry3d T_world_lidar = T_world_vehicle * lidar.T_vehicle_lidar;
        const Eigen::Isometry3d T_world_camera = T_world_vehicle * camera.T_vehicle_camera;
        WorldObject object;
        object.shape = ObjectShape::Box;
        object.surface = SurfaceClass::Building;
        object.centre = T_world_vehicle * Eigen::Vector3d(16.0, 1.0, 4.0);  // ahead, a little left, in the sky
        object.half_extents = {0.5, 1.0, 1.0};
        const cv::Mat empty = renderCamera(flatWorld(), T_world_camera, camera, 3);
        const cv::Mat with = renderCamera(flatWorld({object}), T_world_camera, camera, 3);
        ASSERT_EQ(with.type(), CV_8UC3);
        ASSERT_EQ(with.cols, 320);
        ASSERT_EQ(with.rows, 200);
        const auto difference = [&](const Eigen::Vector2d &uv) {
            const cv::Point pixel(static_cast<int>(std::lround(uv.x())), static_cast<int>(std::lround(uv.y())));
            return cv::norm(cv::Vec3d(with.at<cv::Vec3b>(pixel)) - cv::Vec3d(empty.at<cv::Vec3b>(pixel)));
        };
        const auto project = [&](const Eigen::Vector3d &p_vehicle) {
            const auto uv = model.project(T_world_lidar.inverse(Eigen::Isometry) * (T_world_vehicle * p_vehicle));
            EXPECT_TRUE(uv);
            return uv.value_or(Eigen::Vector2d::Zero());
        };
        // the front face spans y in [0, 2], z in [3, 5] at x = 15.5 (vehicle frame)
        for (const auto &[y, z] : {std::pair{1.0, 4.0}, std::pair{0.2, 3.2}, std::pair{1.8, 4.8}, std::pair{0.2, 4.8}})
            EXPECT_GT(difference(project({15.5, y, z})), 40.0) << y << " " << z;
        for (const auto &[y, z] : {std::pair{1.0, 5.3}, std::pair{-0.3, 4.0}, std::pair{2.3, 4.0}, std::pair{1.0, 6.5}})
            EXPECT_LT(difference(project({15.5, y, z})), 3.0) << y << " " << z;
    }

    TEST(Camera, ModelMatchesTheMount)
    {
        const CameraOptions camera;
        const LidarOptions lidar;
        const drive::CameraModel model = cameraModel(camera, lidar);
        EXPECT_EQ(model.name, "front");
        EXPECT_EQ(model.folder, "camera_front");
        EXPECT_TRUE(model.validate().empty()) << model.validate();
        EXPECT_NEAR(model.K(0, 2), 319.5, 1e-12);
        // a point straight ahead of the camera, 10 m along its optical axis, projects to the principal point
        const Eigen::Vector3d ahead_vehicle = camera.T_vehicle_camera * Eigen::Vector3d(0.0, 0.0, 10.0);
        const auto uv = model.project(lidar.T_vehicle_lidar.inverse(Eigen::Isometry) * ahead_vehicle);
        ASSERT_TRUE(uv);
        EXPECT_NEAR(uv->x(), 319.5, 1e-9);
        EXPECT_NEAR(uv->y(), 199.5, 1e-9);
        CameraOptions bad;
        bad.render_scale = 0.0;
        EXPECT_NE(bad.validate().find("render_scale"), std::string::npos);
        bad = CameraOptions{};
        bad.name = "front camera";
        EXPECT_NE(bad.validate().find("name"), std::string::npos);
    }

    // White balance scales each channel's linear radiance before gamma: with a red gain of 2 and no noise, every
    // pixel's red code is that of twice the radiance (saturating), green and blue are unchanged.
    TEST(Camera, WhiteBalanceScalesEachChannelBeforeGamma)
    {
        CameraOptions camera;
        camera.width = 64;
        camera.height = 40;
        camera.fx = camera.fy = 40.0;
        camera.render_scale = 1.0;
        camera.noise_sigma = 0.0;
        const Eigen::Isometry3d T_world_camera =
            Eigen::Isometry3d(Eigen::Translation3d(0.0, 0.0, 0.0)) * camera.T_vehicle_camera;
        const cv::Mat neutral = renderCamera(flatWorld(), T_world_camera, camera, 5);
        camera.white_balance = Eigen::Vector3d(2.0, 1.0, 1.0);
        const cv::Mat warm = renderCamera(flatWorld(), T_world_camera, camera, 5);
        int brighter = 0;
        for (int r = 0; r < neutral.rows; ++r)
            for (int c = 0; c < neutral.cols; ++c)
            {
                const cv::Vec3b a = neutral.at<cv::Vec3b>(r, c), b = warm.at<cv::Vec3b>(r, c);
                ASSERT_EQ(a[0], b[0]);  // blue
                ASSERT_EQ(a[1], b[1]);  // green
                const double linear = std::pow(a[2] / 255.0, 2.2);
                const double expected = 255.0 * std::pow(std::min(1.0, 2.0 * linear), 1.0 / 2.2);
                EXPECT_NEAR(b[2], expected, 2.5) << r << ", " << c;  // the neutral code is itself rounded
                brighter += b[2] > a[2] ? 1 : 0;
            }
        EXPECT_GT(brighter, neutral.rows * neutral.cols / 2);
        camera.white_balance = Eigen::Vector3d(1.0, 0.0, 1.0);
        EXPECT_NE(camera.validate().find("white_balance"), std::string::npos);
        camera.white_balance = Eigen::Vector3d(1.0, 1.0, std::nan(""));
        EXPECT_NE(camera.validate().find("white_balance"), std::string::npos);
    }

    TEST(Camera, FieldOfViewSetsTheFocalLength)
    {
        CameraOptions camera;
        camera.width = 640;
        camera.setHorizontalFieldOfView(90.0);
        EXPECT_NEAR(camera.fx, 320.0, 1e-9);
        EXPECT_NEAR(camera.fy, 320.0, 1e-9);
        EXPECT_THROW(camera.setHorizontalFieldOfView(180.0), InputError);
        EXPECT_THROW(camera.setHorizontalFieldOfView(0.0), InputError);
        EXPECT_THROW(camera.setHorizontalFieldOfView(std::nan("")), InputError);
    }
    // At night the sky and what lies outside the headlights' beam are near black; the track ahead, inside the beam,
    // is lit. Dusk is darker than day. The names round-trip and a wrong one is named.
    TEST(Camera, AtNightOnlyTheHeadlightsLightTheTrack)
    {
        CameraOptions camera;
        camera.width = 64;
        camera.height = 40;
        camera.fx = camera.fy = 40.0;  // 77 deg wide: the bottom corners lie outside the 35 deg beam
        camera.render_scale = 1.0;
        camera.noise_sigma = 0.0;
        const World day = flatWorld();
        const Eigen::Isometry3d T_world_camera = camera.T_vehicle_camera;
        const auto meanGrey = [](const cv::Mat &image, int row0, int row1, int col0, int col1) {
            cv::Mat grey;
            cv::cvtColor(image(cv::Range(row0, row1), cv::Range(col0, col1)), grey, cv::COLOR_BGR2GRAY);
            return cv::mean(grey)[0];
        };
        const cv::Mat day_image = renderCamera(day, T_world_camera, camera, 7);
        const cv::Mat dusk_image =
            renderCamera(day.withLighting(lightingAt(day.lighting(), TimeOfDay::Dusk)), T_world_camera, camera, 7);
        const cv::Mat night_image =
            renderCamera(day.withLighting(lightingAt(day.lighting(), TimeOfDay::Night)), T_world_camera, camera, 7);
        EXPECT_LT(meanGrey(dusk_image, 25, 40, 0, 64), 0.8 * meanGrey(day_image, 25, 40, 0, 64));  // the ground
        const double sky = meanGrey(night_image, 0, 10, 0, 64);
        const double track = meanGrey(night_image, 30, 40, 24, 40);
        const double beside = meanGrey(night_image, 36, 40, 0, 4);
        EXPECT_LT(sky, 20.0);
        EXPECT_GT(track, 40.0);
        EXPECT_GT(track, 3.0 * beside) << "beside the beam " << beside;
        EXPECT_EQ(day.lighting().headlight_colour, Eigen::Vector3f::Zero());  // the world itself is unchanged

        for (const TimeOfDay time : {TimeOfDay::Day, TimeOfDay::Dusk, TimeOfDay::Night})
            EXPECT_EQ(parseTimeOfDay(toString(time)), time);
        try
        {
            parseTimeOfDay("noon");
            FAIL() << "noon was accepted";
        }
        catch (const InputError &error)
        {
            EXPECT_NE(std::string(error.what()).find("'noon'"), std::string::npos) << error.what();
        }
    }
}  // namespace trav::sim::test
