// The labels on the real drives of shared/data: the RELLIS-3D frame's obstacle cells are precise against its
// hand-made point labels; the TRADR forest drive gets wheel (track) labels from its poses.
#include "trav/drive/Drive.h"
#include "trav/labels/LabelGenerator.h"
#include "trav/labels/LabelPrecision.h"

#include "labels/LabelsTestSupport.h"

#include <gtest/gtest.h>

#include <iostream>

namespace trav::labels
{
    namespace
    {
#define TRAV_REQUIRE_SHARED_DRIVE(folder, name)                                                                \
    const std::string folder = test::sharedDrive(name);                                                      \
    if (folder.empty())                                                                                      \
    GTEST_SKIP() << "shared data drive '" << name << "' not found (TRAV_SHARED_DATA_DIR); skipping"

        std::vector<std::uint16_t> classIds(const drive::Drive &drive, const drive::Frame &frame,
                                            const drive::PointCloud &sweep)
        {
            std::vector<std::uint16_t> ids;
            for (const std::uint32_t label : drive::selectBySourceIndex(sweep, drive.loadPointLabels(frame)))
                ids.push_back(drive::classIdOf(label));
            return ids;
        }

        TEST(RealData, Rellis3dObstacleCellsArePrecise)
        {
            TRAV_REQUIRE_SHARED_DRIVE(folder, "rellis3d-frame");
            const drive::Drive drive = drive::Drive::open(folder);
            ASSERT_TRUE(drive.spec().point_labels);
            const drive::Frame &frame = drive.frames().at(0);
            const drive::PointCloud sweep = drive.loadSweep(frame);
            const Eigen::Isometry3d &T_vehicle_lidar = drive.spec().lidar.T_vehicle_lidar;
            const std::vector<Eigen::Vector3f> points = pointsInVehicleFrame(sweep.xyz, T_vehicle_lidar);

            ObstacleDetector detector;
            const ObstacleLabels obstacles =
                detector.addScan(points, *drive.poses().poseAt(frame.stamp), T_vehicle_lidar.translation());
            const cv::Mat truth = groundTruthFromPointLabels(points, classIds(drive, frame, sweep), *drive.spec().point_labels);
            cv::Mat labels = LabelGrid().makeImage(kLabelUnlabelled);
            labels.setTo(kLabelNonTraversable, obstacles.non_traversable);
            const LabelScores scores = scoreLabels(labels, truth);

            std::cout << "RELLIS-3D 000104 obstacle cells: precision " << scores.non_traversable.precision() << " ("
                      << scores.non_traversable.correct << " of " << scores.non_traversable.labelled
                      << " scored labels), recall " << scores.non_traversable.recall() << " (of "
                      << scores.non_traversable.truth << " truly non-traversable cells); " << obstacles.labelled_cells
                      << " cells labelled, " << scores.unscored_labelled << " of them without truth\n";
            EXPECT_GE(scores.non_traversable.labelled, 100u);
            EXPECT_GE(scores.non_traversable.precision(), 0.90);
            EXPECT_GT(scores.non_traversable.recall(), 0.03);
        }

        TEST(RealData, TradrForestDriveGetsTrackLabels)
        {
            TRAV_REQUIRE_SHARED_DRIVE(folder, "tradr-offroad");
            const drive::Drive drive = drive::Drive::open(folder);
            std::vector<FrameLabels> results;
            labelDrive(
                drive, [](const drive::Frame &) { return LabelGrid().makeImage(255); },
                [&](const drive::Frame &, const FrameLabels &labels) { results.push_back(labels); });
            ASSERT_EQ(results.size(), drive.frames().size());
            const FrameLabels &labels = results.front();
            EXPECT_TRUE(labels.has_pose);
            EXPECT_GT(labels.traversable_cells, 50u);  // 57 poses over the forest drive
            EXPECT_EQ(labels.skipped_non_finite, 0u);   // the loader already skipped the sweep's NaN points
            std::cout << "TRADR forest frame: " << labels.traversable_cells << " traversable, "
                      << labels.non_traversable_cells << " non-traversable, " << labels.conflicting_cells
                      << " conflicting cells\n";
        }
    }  // namespace
}  // namespace trav::labels
