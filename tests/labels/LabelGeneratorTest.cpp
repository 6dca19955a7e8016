// The generator combines wheel tracks and obstacles conservatively, flags frames without a pose, and writes
// label images atomically.
#include "trav/core/Error.h"
#include "trav/labels/LabelGenerator.h"
#include "trav/labels/LabelPrecision.h"

#include "labels/LabelsTestSupport.h"

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>

#include <filesystem>
#include <limits>

namespace trav::labels
{
    namespace
    {
        TEST(CombineLabels, ConflictsStayUnlabelled)
        {
            cv::Mat traversable = cv::Mat::zeros(2, 3, CV_8UC1), blocked = cv::Mat::zeros(2, 3, CV_8UC1);
            traversable.at<std::uint8_t>(0, 0) = 255;
            traversable.at<std::uint8_t>(0, 1) = 255;
            blocked.at<std::uint8_t>(0, 1) = 255;
            blocked.at<std::uint8_t>(1, 2) = 1;  // any non-zero value claims the cell
            std::size_t conflicts = 0;
            const cv::Mat labels = combineLabels(traversable, blocked, &conflicts);
            EXPECT_EQ(labels.at<std::uint8_t>(0, 0), kLabelTraversable);
            EXPECT_EQ(labels.at<std::uint8_t>(0, 1), kLabelUnlabelled);
            EXPECT_EQ(labels.at<std::uint8_t>(1, 2), kLabelNonTraversable);
            EXPECT_EQ(labels.at<std::uint8_t>(1, 0), kLabelUnlabelled);
            EXPECT_EQ(conflicts, 1u);
            EXPECT_THROW(combineLabels(traversable, cv::Mat::zeros(3, 3, CV_8UC1)), InputError);
        }

        drive::VehicleGeometry simCar()
        {
            drive::VehicleGeometry vehicle;  // the spec's example car: 2.8 m wheelbase, 1.6 m track
            vehicle.min_turning_radius = 5.0;
            return vehicle;
        }

        const Eigen::Isometry3d kLidarMount(Eigen::Translation3d(1.3, 0.0, 1.8));

        /// A straight drive along +x at 2 m/s past boxes beside the road, 10 Hz sweeps.
        struct StraightDrive
        {
            test::Scene scene;
            drive::PoseTrack poses;
            std::vector<double> stamps;

            StraightDrive()
            {
                scene.boxes.push_back(test::boxOnGround(scene, 12.0, 4.0, 1.5, 1.5, 1.4));
                scene.boxes.push_back(test::boxOnGround(scene, 6.0, -4.5, 1.0, 2.0, 1.0));
                std::vector<Eigen::Isometry3d> track;
                for (int k = 0; k <= 100; ++k)
                {
                    stamps.push_back(0.1 * k);
                    track.emplace_back(Eigen::Translation3d(0.2 * k - 5.0, 0.0, 0.0));
                }
                poses = drive::PoseTrack(stamps, track);
            }
            std::vector<Eigen::Vector3f> sweepAt(double stamp) const
            {
                const Eigen::Isometry3d T = *poses.poseAt(stamp);
                test::LidarModel lidar;
                lidar.columns = 900;
                lidar.max_range = 30.0;
                lidar.noise_sigma = 0.02;
                lidar.seed = static_cast<unsigned>(stamp * 10 + 1);
                return test::scanScene(scene, T * kLidarMount, T, lidar);
            }
        };

        TEST(LabelGenerator, LabelsWheelTracksAndObstaclesPrecisely)
        {
            const StraightDrive run;
            LabelGenerator generator(simCar(), run.poses, kLidarMount);
            const cv::Mat observed = LabelGrid().makeImage(255);
            LabelScores total;
            FrameLabels last;
            for (const double stamp : {2.0, 2.1, 2.2, 2.3})
            {
                last = generator.labelFrame(stamp, run.sweepAt(stamp), observed);
                EXPECT_TRUE(last.has_pose);
                EXPECT_EQ(last.conflicting_cells, 0u);
                total += scoreLabels(last.labels, test::sceneTruth(run.scene, *run.poses.poseAt(stamp)));
            }
            EXPECT_GT(last.traversable_cells, 300u);
            EXPECT_GT(last.non_traversable_cells, 5u);
            EXPECT_DOUBLE_EQ(total.traversable.precision(), 1.0);
            EXPECT_GE(total.non_traversable.precision(), 0.97) << total.summary();
            EXPECT_EQ(generator.labels(2.4, run.sweepAt(2.4), observed).size(), cv::Size(300, 300));
        }

        TEST(LabelGenerator, ObstaclesOnlyWhereObserved)
        {
            const StraightDrive run;
            cv::Mat observed = LabelGrid().makeImage(255);
            observed.colRange(0, 150).setTo(0);  // the left half (the box at y = +4) is not observed
            LabelGenerator generator(simCar(), run.poses, kLidarMount);
            const FrameLabels labels = generator.labelFrame(2.0, run.sweepAt(2.0), observed);
            cv::Mat left_labelled;
            cv::compare(labels.labels.colRange(0, 150), cv::Scalar(kLabelUnlabelled), left_labelled, cv::CMP_NE);
            EXPECT_EQ(cv::countNonZero(left_labelled), 0);
            EXPECT_GT(labels.non_traversable_cells, 0u);  // the box on the right
        }

        TEST(LabelGenerator, WithoutAPoseThereAreNoTraversableLabelsAndAFlag)
        {
            const StraightDrive run;
            LabelGenerator generator(simCar(), run.poses, kLidarMount);
            const std::vector<Eigen::Vector3f> points = run.sweepAt(2.0);
            const FrameLabels labels = generator.labelFrame(99.0, points, LabelGrid().makeImage(255));
            EXPECT_FALSE(labels.has_pose);
            EXPECT_EQ(labels.traversable_cells, 0u);
            // The scan alone still shows the tall boxes (confirmed within the one sweep).
            EXPECT_GT(labels.non_traversable_cells, 0u);
        }

        TEST(LabelGenerator, HandlesNaNPointsAndRejectsBadMasks)
        {
            const StraightDrive run;
            LabelGenerator generator(simCar(), run.poses, kLidarMount);
            std::vector<Eigen::Vector3f> points = run.sweepAt(2.0);
            const float nan = std::numeric_limits<float>::quiet_NaN();
            points.insert(points.end(), 25, Eigen::Vector3f(nan, 1.0f, nan));
            const FrameLabels labels = generator.labelFrame(2.0, points, LabelGrid().makeImage(255));
            EXPECT_EQ(labels.skipped_non_finite, 25u);
            EXPECT_GT(labels.traversable_cells, 0u);
            EXPECT_THROW(generator.labelFrame(2.0, points, cv::Mat(300, 299, CV_8UC1, cv::Scalar(255))), InputError);
            EXPECT_THROW(generator.labelFrame(2.0, points, cv::Mat()), InputError);
            EXPECT_THROW(generator.labelFrame(2.0, points, cv::Mat(300, 300, CV_16UC1)), InputError);
        }

        TEST(LabelGenerator, RejectsBadOptions)
        {
            LabelGeneratorOptions options;
            EXPECT_EQ(options.validate(), "");
            options.wheels.sample_step = -1.0;
            EXPECT_EQ(options.validate().rfind("wheels.sample_step", 0), 0u) << options.validate();
            try
            {
                LabelGenerator(simCar(), drive::PoseTrack(), kLidarMount, options);
                FAIL() << "expected an InputError";
            }
            catch (const InputError &error)
            {
                EXPECT_NE(std::string(error.what()).find("label generator: wheels.sample_step"), std::string::npos)
                    << error.what();
            }
            options = LabelGeneratorOptions();
            options.obstacles.min_height = 0.0;
            EXPECT_EQ(options.validate().rfind("obstacles.min_height", 0), 0u) << options.validate();
        }

        TEST(LabelImages, AreWrittenAtomicallyAndReadBack)
        {
            const test::TempDir dir;
            cv::Mat labels = LabelGrid().makeImage(kLabelUnlabelled);
            labels.rowRange(0, 10).setTo(kLabelTraversable);
            labels.rowRange(290, 300).setTo(kLabelNonTraversable);
            const std::string path = dir.file("000001.png");
            writeLabelImage(path, labels);
            const cv::Mat read = cv::imread(path, cv::IMREAD_UNCHANGED);
            ASSERT_EQ(read.type(), CV_8UC1);
            EXPECT_EQ(cv::countNonZero(read != labels), 0);
            std::size_t files = 0;
            for (const auto &entry : std::filesystem::directory_iterator(std::filesystem::path(path).parent_path()))
                files += entry.is_regular_file() ? 1 : 0;
            EXPECT_EQ(files, 1u) << "no temporary file is left behind";

            labels.at<std::uint8_t>(5, 5) = 17;
            EXPECT_THROW(writeLabelImage(dir.file("bad.png"), labels), InputError);
            EXPECT_FALSE(std::filesystem::exists(dir.file("bad.png")));
            EXPECT_THROW(writeLabelImage(dir.file("small.png"), cv::Mat(10, 10, CV_8UC1, cv::Scalar(128))), InputError);
            EXPECT_THROW(writeLabelImage(dir.file("no/such/folder/x.png"), LabelGrid().makeImage(128)), InputError);
        }

        TEST(PointsInVehicleFrame, AppliesTheMounting)
        {
            const std::vector<Eigen::Vector3f> moved = pointsInVehicleFrame({Eigen::Vector3f(1.0f, 2.0f, 3.0f)}, kLidarMount);
            ASSERT_EQ(moved.size(), 1u);
            EXPECT_TRUE(moved[0].isApprox(Eigen::Vector3f(2.3f, 2.0f, 4.8f)));
        }
    }  // namespace
}  // namespace trav::labels
