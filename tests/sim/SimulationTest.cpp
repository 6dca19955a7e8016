#include "SimTestSupport.h"

#include "trav/drive/Drive.h"
#include "trav/io/MapServerIO.h"
#include "trav/sim/Simulation.h"

#include <fstream>
#include <iterator>
#include <set>

namespace trav::sim::test
{
    namespace
    {
        std::string contentOf(const fs::path &path)
        {
            std::ifstream in(path, std::ios::binary);
            return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
        }

        /// Every file below `folder` (relative path -> content).
        std::map<std::string, std::string> filesOf(const std::string &folder)
        {
            std::map<std::string, std::string> files;
            for (const auto &entry : fs::recursive_directory_iterator(folder))
                if (entry.is_regular_file())
                    files[fs::relative(entry.path(), folder).generic_string()] = contentOf(entry.path());
            return files;
        }
    }  // namespace

    TEST(GroundTruthBev, FollowsTheStandardLayout)
    {
        // a rock about 10 m ahead and 5 m to the left of a vehicle at (20, -7) heading 60 deg
        const double yaw = 60.0 * 3.14159265358979323846 / 180.0;
        Eigen::Isometry3d T_world_vehicle = Eigen::Isometry3d::Identity();
        T_world_vehicle.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
        T_world_vehicle.translation() = Eigen::Vector3d(20.0, -7.0, 0.0);
        const Eigen::Vector2d rock_centre(10.05, 5.05);  // edges between cell centres
        WorldObject rock;
        rock.shape = ObjectShape::Box;
        rock.surface = SurfaceClass::Rock;
        rock.centre = T_world_vehicle * Eigen::Vector3d(rock_centre.x(), rock_centre.y(), 0.5);
        rock.half_extents = {1.0, 0.5, 0.5};
        rock.yaw = yaw;
        FlatWorldSpec spec;
        spec.objects = {rock};
        const World world = makeFlatWorld(spec);
        const cv::Mat bev = groundTruthBev(world, T_world_vehicle);
        ASSERT_EQ(bev.type(), CV_8UC1);
        ASSERT_EQ(bev.rows, 300);
        ASSERT_EQ(bev.cols, 300);
        int blocked = 0;
        int unknown = 0;
        for (int r = 0; r < 300; ++r)
            for (int c = 0; c < 300; ++c)
            {
                const Eigen::Vector2d cell((150 - r - 0.5) * 0.2, (150 - c - 0.5) * 0.2);
                const Eigen::Vector3d p = T_world_vehicle * Eigen::Vector3d(cell.x(), cell.y(), 0.0);
                const bool in_rock =
                    std::abs(cell.x() - rock_centre.x()) < 1.0 && std::abs(cell.y() - rock_centre.y()) < 0.5;
                const int expected = !world.bounds().contains(p.x(), p.y()) ? 128 : in_rock ? 0 : 255;
                ASSERT_EQ(bev.at<std::uint8_t>(r, c), expected) << r << ", " << c;
                blocked += expected == 0;
                unknown += expected == 128;
            }
        EXPECT_EQ(blocked, 10 * 5);
        EXPECT_GT(unknown, 0);                           // the BEV reaches past the world's edge
        EXPECT_EQ(bev.at<std::uint8_t>(99, 124), 0);     // x = 10.1, y = 5.1
        EXPECT_EQ(bev.at<std::uint8_t>(200, 175), 255);  // mirrored: behind and to the right
    }

    class ScenarioSimulation : public ::testing::TestWithParam<Scenario>
    {
    };

    TEST_P(ScenarioSimulation, ADriveRoundTripsThroughDriveOpen)
    {
        TempDir dir;
        const SimulationOptions options = smallDrive(GetParam(), 21, 3);
        std::vector<std::pair<int, int>> calls;
        simulateDrive(options, dir.file("drive"), [&calls](int done, int total) { calls.emplace_back(done, total); });
        EXPECT_EQ(calls, (std::vector<std::pair<int, int>>{{1, 3}, {2, 3}, {3, 3}}));

        const drive::Drive drive = drive::Drive::open(dir.file("drive"));
        EXPECT_EQ(drive.spec().name, std::string("sim-") + toString(GetParam()) + "-21");
        ASSERT_EQ(drive.frames().size(), 3u);
        ASSERT_EQ(drive.spec().cameras.size(), 1u);
        EXPECT_NEAR(*drive.spec().vehicle.min_turning_radius, options.vehicle.minTurningRadius(), 1e-9);
        EXPECT_TRUE(drive.spec().lidar.T_vehicle_lidar.isApprox(options.lidar.T_vehicle_lidar));
        const std::vector<double> &stamps = drive.poses().stamps();
        ASSERT_GE(stamps.size(), 11u);
        EXPECT_EQ(stamps.front(), 0.0);
        for (std::size_t k = 1; k < stamps.size(); ++k)
            EXPECT_NEAR(stamps[k] - stamps[k - 1], 0.02, 1e-12);
        for (std::size_t i = 0; i < drive.frames().size(); ++i)
        {
            const drive::Frame &frame = drive.frames()[i];
            EXPECT_NEAR(frame.stamp, 0.1 * static_cast<double>(i), 1e-12);
            const auto pose = drive.poses().poseAt(frame.stamp);
            ASSERT_TRUE(pose) << frame.stem;
            EXPECT_EQ(std::count(stamps.begin(), stamps.end(), frame.stamp), 1) << "a pose at the frame's stamp";
            EXPECT_EQ(drive.sweepPointCount(frame), static_cast<std::size_t>(16 * 256));
            const drive::PointCloud sweep = drive.loadSweep(frame);
            EXPECT_GT(sweep.size(), 16u * 256u / 3u);
            EXPECT_GT(sweep.skipped_non_finite, 0u);
            const cv::Mat image = drive.loadImage(frame, "front");
            EXPECT_EQ(image.cols, 160);
            EXPECT_EQ(image.rows, 100);
            const cv::Mat truth = drive.loadGroundTruth(frame);
            ASSERT_EQ(truth.rows, drive::kBevCells);
            std::set<int> values(truth.begin<std::uint8_t>(), truth.end<std::uint8_t>());
            EXPECT_EQ(values.count(255), 1u) << frame.stem;
            EXPECT_EQ(values.count(0), 1u) << frame.stem;
            // the vehicle stands on traversable ground: the cells just ahead of the rear axle
            EXPECT_EQ(truth.at<std::uint8_t>(145, 150), 255);
        }
        const auto world_gt = drive.worldGroundTruthPath();
        ASSERT_TRUE(world_gt);
        const io::RawImageLayer layer = io::loadRawImageLayer(*world_gt);
        EXPECT_EQ(layer.values.rows(), 1200);
    }

    INSTANTIATE_TEST_SUITE_P(Scenarios, ScenarioSimulation, ::testing::ValuesIn(kAllScenarios), scenarioName);

    TEST(Simulation, IsDeterministicPerSeed)
    {
        TempDir dir;
        simulateDrive(smallDrive(Scenario::OffroadSummer, 5, 2), dir.file("a"));
        simulateDrive(smallDrive(Scenario::OffroadSummer, 5, 2), dir.file("b"));
        SimulationOptions other = smallDrive(Scenario::OffroadSummer, 6, 2);
        other.name = "sim-offroad-summer-5";  // only the seed differs
        simulateDrive(other, dir.file("c"));
        const auto a = filesOf(dir.file("a"));
        const auto b = filesOf(dir.file("b"));
        const auto c = filesOf(dir.file("c"));
        ASSERT_EQ(a.size(), 11u);  // drive.yaml, frames.csv, poses.csv, world_gt.yaml + .png, 2 x (bin, png, gt)
        EXPECT_TRUE(a == b);
        for (const char *file :
             {"lidar/000001.bin", "camera_front/000001.png", "gt/000001.png", "poses.csv", "world_gt.png"})
            EXPECT_NE(a.at(file), c.at(file)) << file;
        EXPECT_EQ(a.at("drive.yaml"), c.at("drive.yaml"));
    }

    TEST(Simulation, OdometryDriftChangesOnlyThePoses)
    {
        TempDir dir;
        simulateDrive(smallDrive(Scenario::Paved, 8, 2), dir.file("true"));
        SimulationOptions drifting = smallDrive(Scenario::Paved, 8, 2);
        drifting.odometry_drift = true;
        simulateDrive(drifting, dir.file("drift"));
        const auto truth = filesOf(dir.file("true"));
        const auto drift = filesOf(dir.file("drift"));
        EXPECT_NE(truth.at("poses.csv"), drift.at("poses.csv"));
        for (const char *file : {"lidar/000001.bin", "camera_front/000001.png", "gt/000001.png"})
            EXPECT_EQ(truth.at(file), drift.at(file)) << file;
    }

    TEST(Simulation, RefusesANonEmptyFolder)
    {
        TempDir dir;
        fs::create_directories(dir.file("out"));
        std::ofstream(dir.file("out/keep.txt")) << "x";
        const std::string message =
            inputErrorOf([&] { simulateDrive(smallDrive(Scenario::Paved, 1, 1), dir.file("out")); });
        EXPECT_NE(message.find("not empty"), std::string::npos) << message;
        EXPECT_EQ(filesOf(dir.file("out")).size(), 1u);
    }

    TEST(Simulation, BadOptionsAreInputErrorsNamingTheOption)
    {
        TempDir dir;
        const auto messageFor = [&](const std::function<void(SimulationOptions &)> &change) {
            SimulationOptions options = smallDrive(Scenario::Paved, 1, 1);
            change(options);
            return inputErrorOf([&] { simulateDrive(options, dir.file("never")); });
        };
        EXPECT_NE(messageFor([](SimulationOptions &o) { o.frames = 0; }).find("frames"), std::string::npos);
        EXPECT_NE(messageFor([](SimulationOptions &o) { o.frames = -3; }).find("frames"), std::string::npos);
        EXPECT_NE(messageFor([](SimulationOptions &o) { o.lidar_rate_hz = 0.0; }).find("lidar_rate_hz"),
                  std::string::npos);
        EXPECT_NE(messageFor([](SimulationOptions &o) { o.scenario = static_cast<Scenario>(17); }).find("scenario"),
                  std::string::npos);
        EXPECT_NE(messageFor([](SimulationOptions &o) { o.lidar.beams = 500; }).find("lidar.beams"), std::string::npos);
        EXPECT_NE(messageFor([](SimulationOptions &o) { o.camera.width = 2; }).find("camera.width"), std::string::npos);
        EXPECT_NE(messageFor([](SimulationOptions &o) { o.name = "a/b"; }).find("name"), std::string::npos);
        EXPECT_FALSE(fs::exists(dir.file("never")));
        EXPECT_TRUE(SimulationOptions{}.validate().empty());
    }
}  // namespace trav::sim::test
