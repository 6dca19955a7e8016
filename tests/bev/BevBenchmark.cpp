// Google Benchmark of the BEV pipeline on a 131,072-point sweep with one 1920 x 1200 camera: the RELLIS-3D
// frame of shared/data when present (TRAV_SHARED_DATA_DIR), else a synthetic sweep and image of the same
// sizes. Run on one core:  taskset -c 0 ./trav_bev_benchmark
// The "Moving" cases replay that one sweep at poses 0.2 m apart (2 m/s at 10 Hz) with a slow yaw, after a
// warm-up of kWarmUpSweeps sweeps: a stress case (every sweep shows the fuser a new world, so the fused
// cloud holds kWarmUpSweeps full sweeps and more); "Static" replays it at one pose (the fused cloud stays one sweep).
#include "trav/bev/BevPipeline.h"
#include "trav/drive/Drive.h"

#include <benchmark/benchmark.h>
#include <opencv2/core.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <random>

namespace
{
    using namespace trav;

    constexpr int kRings = 64;
    constexpr int kColumns = 2048;
    constexpr int kWarmUpSweeps = 20;  ///< sweeps fused before a "Moving" case is timed

    /// The sweep, the camera and its image the benchmarks use.
    struct Scene
    {
        drive::PointCloud sweep;
        drive::CameraModel camera;
        cv::Mat image;
        Eigen::Isometry3d T_vehicle_lidar = Eigen::Isometry3d::Identity();
        std::string source;
    };

    /// An Ouster-like sweep over gently rolling ground with some posts, seen from 1 m up; a forward camera.
    Scene syntheticScene()
    {
        Scene scene;
        scene.source = "synthetic";
        std::mt19937 random(7);
        std::uniform_real_distribution<float> jitter(-0.01f, 0.01f);
        for (int ring = 0; ring < kRings; ++ring)
        {
            const double elevation = (-22.5 + 45.0 * ring / (kRings - 1)) * M_PI / 180.0;
            for (int column = 0; column < kColumns; ++column)
            {
                const double azimuth = 2.0 * M_PI * column / kColumns;
                const double range = elevation < -0.02 ? std::min(60.0, 1.0 / std::tan(-elevation))
                                                       : 8.0 + 20.0 * std::fabs(std::sin(3.0 * azimuth));
                const Eigen::Vector3d direction(std::cos(elevation) * std::cos(azimuth),
                                                std::cos(elevation) * std::sin(azimuth), std::sin(elevation));
                const Eigen::Vector3f p = (range * direction).cast<float>();
                scene.sweep.xyz.emplace_back(p.x() + jitter(random), p.y() + jitter(random), p.z() + jitter(random));
            }
        }
        scene.T_vehicle_lidar.translation() = Eigen::Vector3d(0.0, 0.0, 1.0);
        scene.camera.name = "front";
        scene.camera.folder = "camera_front";
        scene.camera.width = 1920;
        scene.camera.height = 1200;
        scene.camera.K << 1200.0, 0.0, 960.0, 0.0, 1200.0, 600.0, 0.0, 0.0, 1.0;
        scene.camera.distortion_model = drive::DistortionModel::PlumbBob;
        scene.camera.distortion = {-0.2, 0.06, 0.0002, -0.0001, 0.0};
        Eigen::Matrix3d R;  // camera z = LiDAR x, camera x = -LiDAR y, camera y = -LiDAR z
        R << 0, -1, 0, 0, 0, -1, 1, 0, 0;
        scene.camera.T_camera_lidar.linear() = R;
        scene.camera.T_camera_lidar.translation() = Eigen::Vector3d(0.05, 0.1, -0.1);
        scene.image = cv::Mat(1200, 1920, CV_8UC3);
        cv::randu(scene.image, cv::Scalar::all(0), cv::Scalar::all(256));
        return scene;
    }

    Scene rellisScene(const std::string &folder)
    {
        const drive::Drive drive = drive::Drive::open(folder);
        const drive::Frame &frame = drive.frames().at(0);
        Scene scene;
        scene.source = "rellis3d-frame";
        scene.sweep = drive.loadSweep(frame);
        scene.camera = drive.spec().cameras.at(0);
        scene.image = drive.loadImage(frame, scene.camera.name);
        scene.T_vehicle_lidar = drive.spec().lidar.T_vehicle_lidar;
        return scene;
    }

    const Scene &scene()
    {
        static const Scene loaded = []
        {
#ifdef TRAV_SHARED_DATA_DIR
            const std::string folder = std::string(TRAV_SHARED_DATA_DIR) + "/rellis3d-frame";
            if (std::filesystem::is_directory(folder))
                return rellisScene(folder);
#endif
            return syntheticScene();
        }();
        return loaded;
    }

    /// The pose of sweep i of the moving cases.
    Eigen::Isometry3d movingPose(int i)
    {
        Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
        const double yaw = 0.3 * std::sin(0.02 * i);
        T.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
        T.translation() = Eigen::Vector3d(0.2 * i, 2.0 * std::sin(0.01 * i), 0.0);
        return T;
    }

    void reportScene(benchmark::State &state, std::size_t fused)
    {
        state.counters["points"] = static_cast<double>(scene().sweep.size());
        state.counters["fused_points"] = static_cast<double>(fused);
        state.SetLabel(scene().source);
    }

    void addTimings(bev::BevTimings &sum, const bev::BevImage &bev)
    {
        sum.colourise_ms += bev.info.timings.colourise_ms;
        sum.fuse_ms += bev.info.timings.fuse_ms;
        sum.rasterise_ms += bev.info.timings.rasterise_ms;
    }

    /// The pipeline's own per-stage timings (wall clock, BevTimings), averaged.
    void reportStages(benchmark::State &state, const bev::BevTimings &sum)
    {
        const double n = static_cast<double>(std::max<benchmark::IterationCount>(1, state.iterations()));
        state.counters["colourise_ms"] = sum.colourise_ms / n;
        state.counters["fuse_ms"] = sum.fuse_ms / n;
        state.counters["rasterise_ms"] = sum.rasterise_ms / n;
    }

    void BM_Colourise(benchmark::State &state)
    {
        bev::Colouriser colouriser({scene().camera});
        std::vector<bev::PointColour> colours;
        for (auto _ : state)
        {
            const bev::ColourStats stats = colouriser.colourise(scene().sweep.xyz, {scene().image}, colours);
            benchmark::DoNotOptimize(stats.coloured);
        }
        reportScene(state, 0);
    }
    BENCHMARK(BM_Colourise)->Unit(benchmark::kMillisecond);

    /// A fuser warmed up on `warm_up` moving sweeps; returns the next sweep's number.
    int warmUp(bev::SweepFuser &fuser, const std::vector<bev::PointColour> &colours, int warm_up)
    {
        for (int i = 0; i < warm_up; ++i)
            fuser.add(scene().sweep.xyz, colours, movingPose(i), scene().T_vehicle_lidar);
        return warm_up;
    }

    void BM_FuseMoving(benchmark::State &state)
    {
        const bev::BevOptions options;
        bev::SweepFuser fuser(options);
        const std::vector<bev::PointColour> colours(scene().sweep.size());
        int i = warmUp(fuser, colours, kWarmUpSweeps);
        bev::ColouredCloud fused;
        for (auto _ : state)
        {
            fuser.add(scene().sweep.xyz, colours, movingPose(i), scene().T_vehicle_lidar);
            fuser.inVehicleFrame(movingPose(i), fused);
            ++i;
        }
        reportScene(state, fused.size());
    }
    BENCHMARK(BM_FuseMoving)->Unit(benchmark::kMillisecond);

    void BM_Rasterise(benchmark::State &state)
    {
        const bev::BevOptions options;
        bev::SweepFuser fuser(options);
        const int next = warmUp(fuser, std::vector<bev::PointColour>(scene().sweep.size()), kWarmUpSweeps);
        const bev::ColouredCloud fused = fuser.inVehicleFrame(movingPose(next - 1));
        bev::BevRasteriser rasteriser(options);
        for (auto _ : state)
        {
            const bev::BevImage bev = rasteriser.rasterise(fused);
            benchmark::DoNotOptimize(bev.info.bev_points);
        }
        reportScene(state, fused.size());
    }
    BENCHMARK(BM_Rasterise)->Unit(benchmark::kMillisecond);

    /// BevPipeline::process(): colourise + fuse + rasterise, as one frame of a drive.
    void BM_PipelineMoving(benchmark::State &state)
    {
        const bev::BevOptions options;
        bev::BevPipeline pipeline(scene().T_vehicle_lidar, {scene().camera}, options);
        const std::map<std::string, cv::Mat> images = {{scene().camera.name, scene().image}};
        int i = 0;
        for (; i < kWarmUpSweeps; ++i)
            pipeline.process(scene().sweep, images, movingPose(i));
        bev::BevTimings sum;
        for (auto _ : state)
            addTimings(sum, pipeline.process(scene().sweep, images, movingPose(i++)));
        reportStages(state, sum);
        reportScene(state, pipeline.fuser().size());
    }
    BENCHMARK(BM_PipelineMoving)->Unit(benchmark::kMillisecond);

    /// The same with the vehicle standing still (the fused cloud stays the size of about one sweep).
    void BM_PipelineStatic(benchmark::State &state)
    {
        bev::BevPipeline pipeline(scene().T_vehicle_lidar, {scene().camera});
        const std::map<std::string, cv::Mat> images = {{scene().camera.name, scene().image}};
        const Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
        pipeline.process(scene().sweep, images, pose);
        bev::BevTimings sum;
        for (auto _ : state)
            addTimings(sum, pipeline.process(scene().sweep, images, pose));
        reportStages(state, sum);
        reportScene(state, pipeline.fuser().size());
    }
    BENCHMARK(BM_PipelineStatic)->Unit(benchmark::kMillisecond);
}  // namespace

BENCHMARK_MAIN();
