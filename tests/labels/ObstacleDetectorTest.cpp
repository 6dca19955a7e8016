// The obstacle detector is conservative: slopes, sparse noise and canopy never fire; boxes on flat ground
// and on slopes do, inside their footprint; the occupancy map confirms evidence over frames.
#include "trav/core/Error.h"
#include "trav/labels/LabelPrecision.h"
#include "trav/labels/ObstacleDetector.h"

#include "labels/LabelsTestSupport.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

namespace trav::labels
{
    namespace
    {
        using test::Box;
        using test::Scene;

        constexpr double kPi = 3.14159265358979323846;

        /// The simulator's LiDAR mounting: 1.3 m ahead of the rear axle, 1.8 m up, level.
        Eigen::Isometry3d lidarMount()
        {
            return Eigen::Isometry3d(Eigen::Translation3d(1.3, 0.0, 1.8));
        }

        test::LidarModel testLidar(unsigned seed = 1)
        {
            test::LidarModel lidar;
            lidar.beams = 32;
            lidar.columns = 900;
            lidar.max_range = 30.0;
            lidar.noise_sigma = 0.02;
            lidar.seed = seed;
            return lidar;
        }

        /// One sweep of `scene` from a vehicle at `T_world_vehicle`, in the vehicle frame.
        std::vector<Eigen::Vector3f> sweep(const Scene &scene, const Eigen::Isometry3d &T_world_vehicle, unsigned seed = 1)
        {
            return test::scanScene(scene, T_world_vehicle * lidarMount(), T_world_vehicle, testLidar(seed));
        }

        /// Adds a sweep to `detector` and returns the frame's labels.
        ObstacleLabels detect(ObstacleDetector &detector, const Scene &scene, const Eigen::Isometry3d &T_world_vehicle,
                              unsigned seed = 1)
        {
            return detector.addScan(sweep(scene, T_world_vehicle, seed), T_world_vehicle, lidarMount().translation());
        }

        /// A label image with the obstacle cells of `labels` (0) and nothing else (128).
        cv::Mat obstacleLabelImage(const ObstacleLabels &labels)
        {
            cv::Mat image(labels.non_traversable.size(), CV_8UC1, cv::Scalar(kLabelUnlabelled));
            image.setTo(kLabelNonTraversable, labels.non_traversable);
            return image;
        }

        /// Precision of the obstacle labels against the scene's box footprints.
        ClassScore scoreAgainstScene(const ObstacleLabels &labels, const Scene &scene, const Eigen::Isometry3d &T_world_vehicle)
        {
            return scoreLabels(obstacleLabelImage(labels), test::sceneTruth(scene, T_world_vehicle)).non_traversable;
        }

        Scene planarSlope(double degrees, double heading)
        {
            const double gradient = std::tan(degrees * kPi / 180.0);
            Scene scene;
            scene.ground = [=](double x, double y) { return gradient * (std::cos(heading) * x + std::sin(heading) * y); };
            return scene;
        }

        TEST(ObstacleDetector, FlatAndRollingGroundDoNotFire)
        {
            Scene rolling;
            rolling.ground = [](double x, double y) { return 0.5 * std::sin(0.6 * x) + 0.4 * std::cos(0.45 * y); };
            for (const Scene &scene : {Scene(), rolling})
            {
                ObstacleDetector detector;
                const ObstacleLabels labels = detect(detector, scene, test::poseOnGround(scene, 0.0, 0.0, 0.0));
                EXPECT_EQ(labels.labelled_cells, 0u);
            }
        }

        TEST(ObstacleDetector, SlopesDoNotFire)
        {
            for (const double degrees : {10.0, 20.0, 30.0})
                for (const double heading : {0.0, 1.2})
                {
                    const Scene scene = planarSlope(degrees, heading);
                    ObstacleDetector detector;
                    const ObstacleLabels labels = detect(detector, scene, test::poseOnGround(scene, 0.0, 0.0, 0.3));
                    EXPECT_EQ(labels.labelled_cells, 0u) << degrees << " deg, heading " << heading;
                    EXPECT_EQ(labels.candidate_cells, 0u) << degrees << " deg, heading " << heading;
                }
        }

        TEST(ObstacleDetector, AHillRisingAheadDoesNotFire)
        {
            // Flat ground, then from 8 m ahead a 25 deg ramp: a break in slope right in front of the vehicle.
            Scene scene;
            const double gradient = std::tan(25.0 * kPi / 180.0);
            scene.ground = [gradient](double x, double) { return x > 8.0 ? gradient * (x - 8.0) : 0.0; };
            ObstacleDetector detector;
            EXPECT_EQ(detect(detector, scene, Eigen::Isometry3d::Identity()).labelled_cells, 0u);
        }

        TEST(ObstacleDetector, ABoxOnFlatGroundFiresInsideItsFootprint)
        {
            Scene scene;
            scene.boxes.push_back(test::boxOnGround(scene, 9.0, 2.0, 1.5, 1.5, 1.2));
            ObstacleDetector detector;
            const Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
            const ObstacleLabels labels = detect(detector, scene, T);
            const ClassScore score = scoreAgainstScene(labels, scene, T);
            EXPECT_GE(score.labelled, 5u);
            EXPECT_GE(score.precision(), 0.97) << score.correct << " of " << score.labelled;
        }

        TEST(ObstacleDetector, ABoxOnASlopeFires)
        {
            for (const double degrees : {12.0, 20.0})
            {
                Scene scene = planarSlope(degrees, 0.4);
                scene.boxes.push_back(test::boxOnGround(scene, 8.0, -3.0, 1.2, 1.8, 1.0));
                scene.boxes.push_back(test::boxOnGround(scene, -7.0, 4.0, 2.0, 1.0, 1.5));
                ObstacleDetector detector;
                const Eigen::Isometry3d T = test::poseOnGround(scene, 0.0, 0.0, 0.2);
                const ObstacleLabels labels = detect(detector, scene, T);
                const ClassScore score = scoreAgainstScene(labels, scene, T);
                EXPECT_GE(score.labelled, 8u) << degrees << " deg";
                EXPECT_GE(score.precision(), 0.97) << degrees << " deg: " << score.correct << " of " << score.labelled;
            }
        }

        TEST(ObstacleDetector, SparseNoiseDoesNotFire)
        {
            const Scene scene;
            std::vector<Eigen::Vector3f> points = sweep(scene, Eigen::Isometry3d::Identity());
            std::mt19937 random(11);
            std::uniform_real_distribution<float> across(-25.0f, 25.0f), up(0.3f, 2.2f);
            for (int i = 0; i < 400; ++i)
                points.emplace_back(across(random), across(random), up(random));
            ObstacleDetector detector;
            for (int frame = 0; frame < 3; ++frame)
            {
                const ObstacleLabels labels =
                    detector.addScan(points, Eigen::Isometry3d::Identity(), lidarMount().translation());
                EXPECT_EQ(labels.labelled_cells, 0u) << "frame " << frame;
            }
        }

        TEST(ObstacleDetector, CanopyAboveTheVehicleDoesNotFire)
        {
            Scene scene;
            scene.boxes.push_back(Box{Eigen::Vector3d(6.0, -3.0, 2.8), Eigen::Vector3d(10.0, 3.0, 4.5)});
            ObstacleDetector detector;
            EXPECT_EQ(detect(detector, scene, Eigen::Isometry3d::Identity()).labelled_cells, 0u);
        }

        /// A few returns within one voxel (a bird, dust), in the vehicle frame, and the voxel's centre.
        std::vector<Eigen::Vector3f> returnCluster(const Eigen::Vector3f &centre)
        {
            std::vector<Eigen::Vector3f> cluster;
            for (const float dx : {-0.03f, 0.03f})
                for (const float dz : {-0.03f, 0.0f, 0.03f})
                    cluster.push_back(centre + Eigen::Vector3f(dx, 0.01f, dz));
            return cluster;
        }

        TEST(ObstacleDetector, TheOccupancyMapConfirmsOnlyPersistentEvidence)
        {
            const Scene scene;
            const Eigen::Vector3f cluster_centre(8.1f, 2.1f, 1.1f);  // a voxel centre of the 0.2 m map
            const std::vector<Eigen::Vector3f> ground = sweep(scene, Eigen::Isometry3d::Identity());
            std::vector<Eigen::Vector3f> with_cluster = ground;
            for (const Eigen::Vector3f &p : returnCluster(cluster_centre))
                with_cluster.push_back(p);
            const Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
            const Eigen::Vector3d origin = lidarMount().translation();

            // Seen once: a candidate, but one voxel hit once is not sure.
            ObstacleDetector detector;
            ObstacleLabels labels = detector.addScan(with_cluster, T, origin);
            EXPECT_EQ(labels.candidate_cells, 1u);
            EXPECT_EQ(labels.confirmed_cells, 0u);
            const double once = detector.occupancyAt(cluster_centre.cast<double>());
            EXPECT_NEAR(once, 0.7, 1e-3);

            // Seen again and again: the voxel's confidence grows until the cell is confirmed.
            double previous = once;
            for (int frame = 1; frame < 5; ++frame)
            {
                labels = detector.addScan(with_cluster, T, origin);
                const double now = detector.occupancyAt(cluster_centre.cast<double>());
                EXPECT_GE(now, previous);
                previous = now;
            }
            EXPECT_EQ(labels.confirmed_cells, 1u);
            EXPECT_GE(previous, 0.97);

            // A spurious return that is gone in the next sweeps: the rays through its voxel clear it.
            ObstacleDetector cleared;
            cleared.addScan(with_cluster, T, origin);
            for (int frame = 0; frame < 3; ++frame)
                cleared.addScan(ground, T, origin);
            EXPECT_LT(cleared.occupancyAt(cluster_centre.cast<double>()), 0.5);
            EXPECT_EQ(cleared.scanCount(), 4u);
        }

        TEST(ObstacleDetector, ForgetsEvidenceFarBehindTheVehicle)
        {
            const Scene scene;
            const Eigen::Vector3f cluster_centre(8.1f, 2.1f, 1.1f);
            std::vector<Eigen::Vector3f> with_cluster = sweep(scene, Eigen::Isometry3d::Identity());
            for (const Eigen::Vector3f &p : returnCluster(cluster_centre))
                with_cluster.push_back(p);
            const Eigen::Vector3d origin = lidarMount().translation();
            ObstacleOptions options;
            options.forget_every_scans = 4;
            ObstacleDetector detector(options);
            for (int frame = 0; frame < 3; ++frame)
                detector.addScan(with_cluster, Eigen::Isometry3d::Identity(), origin);
            EXPECT_GT(detector.occupancyAt(cluster_centre.cast<double>()), 0.9);
            // The fourth scan, 100 m away (its returns there): at the check the cluster is 100 m behind.
            Eigen::Isometry3d far = Eigen::Isometry3d::Identity();
            far.translation().x() = 100.0;
            detector.addScan(with_cluster, far, origin);
            EXPECT_DOUBLE_EQ(detector.occupancyAt(cluster_centre.cast<double>()), 0.5);  // forgotten: unknown
            EXPECT_GT(detector.occupancyAt((far * cluster_centre.cast<double>())), 0.5);  // what it saw there stays

            options.forget_distance = options.max_range - 1.0;
            EXPECT_NE(options.validate().find("forget_distance"), std::string::npos);
            options.forget_every_scans = -1;
            EXPECT_NE(options.validate().find("forget_every_scans"), std::string::npos);
        }

        TEST(ObstacleDetector, APersistentLowObstacleIsLabelledAsFramesAccumulate)
        {
            // 0.6 m high: only 0.3 m of it lies above min_height, a few voxels per cell; seen from a vehicle
            // creeping closer, more of it is confirmed over frames.
            Scene scene;
            scene.boxes.push_back(test::boxOnGround(scene, 9.0, 0.0, 1.4, 2.0, 0.6));
            ObstacleDetector detector;
            std::size_t first = 0, last = 0;
            for (int frame = 0; frame < 6; ++frame)
            {
                const Eigen::Isometry3d T(Eigen::Translation3d(0.1 * frame, 0.0, 0.0));
                const ObstacleLabels labels = detect(detector, scene, T, 1 + frame);
                (frame == 0 ? first : last) = labels.confirmed_cells;
                if (frame == 5)
                {
                    const ClassScore score = scoreAgainstScene(labels, scene, T);
                    EXPECT_GE(score.labelled, 3u);
                    EXPECT_GE(score.precision(), 0.97);
                }
            }
            EXPECT_GT(last, first);
        }

        TEST(ObstacleDetector, SkipsNonFinitePointsAndCountsThem)
        {
            Scene scene;
            scene.boxes.push_back(test::boxOnGround(scene, 9.0, 2.0, 1.5, 1.5, 1.2));
            std::vector<Eigen::Vector3f> points = sweep(scene, Eigen::Isometry3d::Identity());
            ObstacleDetector clean_detector;
            const ObstacleLabels clean =
                clean_detector.addScan(points, Eigen::Isometry3d::Identity(), lidarMount().translation());
            const float nan = std::numeric_limits<float>::quiet_NaN();
            points.insert(points.begin() + 10, 50, Eigen::Vector3f(nan, nan, nan));
            points.emplace_back(std::numeric_limits<float>::infinity(), 0.0f, 0.0f);
            ObstacleDetector detector;
            const ScanEvidence evidence = detector.analyse(points, lidarMount().translation());
            EXPECT_EQ(evidence.skipped_non_finite, 51u);
            detector.integrate(evidence, points, Eigen::Isometry3d::Identity(), lidarMount().translation());
            const ObstacleLabels labels = detector.confirm(evidence, Eigen::Isometry3d::Identity());
            EXPECT_EQ(labels.labelled_cells, clean.labelled_cells);
            EXPECT_GT(labels.labelled_cells, 0u);
            EXPECT_EQ(detector.addScan({}, Eigen::Isometry3d::Identity(), lidarMount().translation()).labelled_cells, 0u);
        }

        TEST(ObstacleDetector, RejectsBadInput)
        {
            ObstacleOptions options;
            EXPECT_EQ(options.validate(), "");
            options.max_height = 0.2;
            EXPECT_NE(options.validate().find("max_height"), std::string::npos);
            EXPECT_THROW(ObstacleDetector{options}, InputError);
            options = ObstacleOptions();
            options.ground.fit_radius = -1.0;
            EXPECT_EQ(options.validate().rfind("ground.fit_radius", 0), 0u) << options.validate();
            options = ObstacleOptions();
            options.confidence_threshold = 1.0;
            EXPECT_NE(options.validate().find("confidence_threshold"), std::string::npos);
            options = ObstacleOptions();
            options.min_points_per_cell = 0;
            EXPECT_NE(options.validate().find("min_points_per_cell"), std::string::npos);

            const ObstacleDetector detector;
            const Eigen::Vector3d nan_origin(std::nan(""), 0.0, 0.0);
            EXPECT_THROW(detector.analyse({}, nan_origin), InputError);
            EXPECT_THROW(detector.analyse({}, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()), InputError);
            EXPECT_DOUBLE_EQ(detector.occupancyAt(Eigen::Vector3d(1e9, 0.0, 0.0)), 0.5);
        }
    }  // namespace
}  // namespace trav::labels
