// The live cost layer on a short simulated drive: maps arrive at a plugin::CostLayer, traversability is in
// [0, 1] and 0 on sure obstacles, the queue grows from the wheel tracks, and frames without a pose, points
// or camera are handled and reported.
#include "trav/core/Error.h"
#include "trav/drive/Drive.h"
#include "trav/learning/ModelFiles.h"
#include "trav/online/TraversabilityCostLayer.h"
#include "trav/plugin/CostLayer.h"
#include "trav/sim/Simulation.h"

#include "TempDir.h"
#include "TinyLiveSetup.h"

#include <gtest/gtest.h>
#include <torch/torch.h>

#include <cmath>
#include <cstdlib>
#include <memory>

namespace trav::online
{
    namespace
    {
        constexpr int kCells = 64;  // a small BEV (12.8 m) keeps the test fast

        class CostLayerTest : public ::testing::Test
        {
        protected:
            static void SetUpTestSuite()
            {
                folder_ = std::make_unique<test::TempDir>();
                test::simulateShortDrive(30, folder_->file("drive"));  // ~3 s: the wheels reach ground observed earlier
                test::saveTinyModel(kCells, 8, folder_->file("model"));
            }
            static void TearDownTestSuite()
            {
                folder_.reset();
            }
            static CostLayerOptions options()
            {
                CostLayerOptions options;
                options.bev.rows = options.bev.cols = kCells;
                options.map.cells = kCells;
                return options;
            }
            static std::string file(const std::string &name)
            {
                return folder_->file(name);
            }

        private:
            static std::unique_ptr<test::TempDir> folder_;
        };
        std::unique_ptr<test::TempDir> CostLayerTest::folder_;

        TEST_F(CostLayerTest, PublishesMapsTheQueueGrowsAndObstaclesAreZero)
        {
            const drive::Drive drive = drive::Drive::open(file("drive"));
            plugin::CostLayer layer;
            TraversabilityCostLayer costs(drive.spec(), learning::TraversabilityModel::load(file("model")), options(),
                                          PrototypeBank(8), [&](std::shared_ptr<const TraversabilityMap> map, double stamp) {
                                              layer.publish(std::move(map), stamp);
                                          });
            CostLayerFrame last;
            for (const drive::Frame &frame : drive.frames())
                last = costs.update(liveFrameFromDrive(drive, frame));
            ASSERT_NE(layer.latest(), nullptr);
            EXPECT_EQ(layer.latest()->version, drive.frames().size());
            EXPECT_DOUBLE_EQ(layer.latest()->stamp, drive.frames().back().stamp);
            EXPECT_TRUE(last.published);
            EXPECT_GE(last.prototypes, 1u);
            EXPECT_GT(cv::countNonZero(last.observed), 100);
            // With a prototype, T is defined wherever the BEV observed the ground, and on every sure obstacle.
            EXPECT_EQ(cv::countNonZero(last.known), cv::countNonZero(last.observed | last.lethal));
            double low = 0, high = 0;
            cv::minMaxLoc(last.traversability, &low, &high);
            EXPECT_GE(low, 0.0);
            EXPECT_LE(high, 1.0);
            cv::Mat on_lethal;
            last.traversability.copyTo(on_lethal, last.lethal);
            EXPECT_EQ(cv::countNonZero(on_lethal), 0);
            EXPECT_GT(last.timings.total_ms, 0.0);
            // The published map is the frame's traversability around the vehicle, in the odom frame.
            const Eigen::Isometry3d pose = *drive.poses().poseAt(drive.frames().back().stamp);
            const TraversabilityMap &map = *layer.latest()->map;
            EXPECT_TRUE(map.geometry().contains(pose.translation().head<2>()));
        }

        // Until the queue holds a prototype the layer knows no traversable terrain: the published map and `known`
        // hold the sure obstacles only (T = 0, lethal); every other cell is unknown, not 0. An empty Fixed bank
        // never learns, so every frame of the drive is in that state.
        TEST_F(CostLayerTest, BeforeTheFirstPrototypeOnlySureObstaclesAreKnown)
        {
            const drive::Drive drive = drive::Drive::open(file("drive"));
            PrototypeBankOptions never_learns;
            never_learns.mode = PrototypeMode::Fixed;
            std::shared_ptr<const TraversabilityMap> published;
            TraversabilityCostLayer costs(drive.spec(), learning::TraversabilityModel::load(file("model")), options(),
                                          PrototypeBank(8, never_learns),
                                          [&](std::shared_ptr<const TraversabilityMap> map, double) { published = map; });
            std::size_t obstacle_frames = 0;
            for (const drive::Frame &frame : drive.frames())
            {
                const CostLayerFrame result = costs.update(liveFrameFromDrive(drive, frame));
                ASSERT_EQ(result.prototypes, 0u);
                ASSERT_TRUE(result.published);
                EXPECT_GT(cv::countNonZero(result.observed), 100) << frame.stem;
                EXPECT_EQ(cv::countNonZero(result.known != result.lethal), 0) << frame.stem;
                obstacle_frames += cv::countNonZero(result.lethal) > 0 ? 1 : 0;
                const GridGeometry &grid = published->geometry();
                std::size_t known_cells = 0;
                for (int y = 0; y < grid.sizeY(); ++y)
                    for (int x = 0; x < grid.sizeX(); ++x)
                        if (published->observed({x, y}))
                        {
                            ++known_cells;
                            EXPECT_TRUE(published->lethal({x, y})) << frame.stem << " cell " << x << ", " << y;
                        }
                EXPECT_EQ(known_cells == 0, cv::countNonZero(result.lethal) == 0) << frame.stem;
            }
            EXPECT_GT(obstacle_frames, 0u);  // the drive has obstacles: the case is not vacuous
        }

        TEST_F(CostLayerTest, FramesWithoutPosePointsOrCameraAreHandledAndReported)
        {
            const drive::Drive drive = drive::Drive::open(file("drive"));
            std::size_t published = 0;
            TraversabilityCostLayer costs(drive.spec(), learning::TraversabilityModel::load(file("model")), options(),
                                          PrototypeBank(8), [&](auto, double) { ++published; });
            LiveFrame frame = liveFrameFromDrive(drive, drive.frames().front());
            frame.T_odom_vehicle.reset();
            CostLayerFrame result = costs.update(frame);
            EXPECT_FALSE(result.published);
            EXPECT_FALSE(result.has_pose);
            ASSERT_FALSE(result.notes.empty());
            EXPECT_NE(result.notes.front().find("no pose"), std::string::npos) << result.notes.front();

            frame = liveFrameFromDrive(drive, drive.frames()[1]);
            frame.sweep = drive::PointCloud();
            frame.images.clear();
            result = costs.update(frame);
            EXPECT_FALSE(result.has_points);
            EXPECT_TRUE(result.published);
            EXPECT_EQ(published, 1u);
            EXPECT_GE(result.notes.size(), 2u);

            frame = liveFrameFromDrive(drive, drive.frames()[2]);
            frame.images.begin()->second = cv::Mat(10, 10, CV_8UC3);
            EXPECT_THROW(costs.update(frame), InputError);
        }

        TEST_F(CostLayerTest, RejectsAMismatchedModelOrBank)
        {
            const drive::Drive drive = drive::Drive::open(file("drive"));
            CostLayerOptions standard;  // 300 x 300: the model was trained on 64 x 64
            EXPECT_THROW(TraversabilityCostLayer(drive.spec(), learning::TraversabilityModel::load(file("model")),
                                                 standard, PrototypeBank(8)),
                         InputError);
            EXPECT_THROW(TraversabilityCostLayer(drive.spec(), learning::TraversabilityModel::load(file("model")),
                                                 options(), PrototypeBank(5)),
                         InputError);
            CostLayerOptions bad = options();
            bad.mapping.zero_at = 1.0;
            EXPECT_NE(bad.validate().find("mapping"), std::string::npos);
            bad = options();
            bad.wheel_sample_margin = -0.2;
            EXPECT_NE(bad.validate().find("wheel_sample_margin"), std::string::npos);
            bad.wheel_sample_margin = 1e12;  // beyond the BEV
            EXPECT_NE(bad.validate().find("wheel_sample_margin"), std::string::npos);
            bad.wheel_sample_margin = std::nan("");
            EXPECT_NE(bad.validate().find("wheel_sample_margin"), std::string::npos);
        }

        /// Wheel-track cells the layer sampled over the whole drive, and whether each had its
        /// (2 margin + 1)^2 neighbourhood observed, inside the BEV.
        struct WheelSampling
        {
            int cells = 0;
            int without_observed_neighbourhood = 0;
        };

        WheelSampling wheelSampling(const drive::Drive &drive, const std::string &model, CostLayerOptions options,
                                    int margin_cells)
        {
            TraversabilityCostLayer costs(drive.spec(), learning::TraversabilityModel::load(model), options, PrototypeBank(8));
            WheelSampling sampling;
            for (const drive::Frame &frame : drive.frames())
            {
                const CostLayerFrame result = costs.update(liveFrameFromDrive(drive, frame));
                for (int row = 0; row < result.wheel_cells.rows; ++row)
                    for (int col = 0; col < result.wheel_cells.cols; ++col)
                    {
                        if (result.wheel_cells.at<std::uint8_t>(row, col) == 0)
                            continue;
                        ++sampling.cells;
                        const cv::Rect window(col - margin_cells, row - margin_cells, 2 * margin_cells + 1,
                                              2 * margin_cells + 1);
                        const bool inside = (window & cv::Rect(0, 0, kCells, kCells)) == window;
                        if (!inside || cv::countNonZero(result.observed(window)) != window.area())
                            ++sampling.without_observed_neighbourhood;
                    }
            }
            return sampling;
        }

        // The queue learns only from wheel cells observed 0.4 m (2 cells) all around: the rule holds for every
        // sampled cell, and on this drive it leaves out some cells that the tracks alone would give.
        TEST_F(CostLayerTest, WheelSamplesComeOnlyFromGroundObservedAllAround)
        {
            const drive::Drive drive = drive::Drive::open(file("drive"));
            CostLayerOptions with_margin = options();
            with_margin.obstacle_override = false;
            with_margin.wheel_sample_margin = 0.4;  // 2 cells of 0.2 m
            CostLayerOptions without_margin = with_margin;
            without_margin.wheel_sample_margin = 0.0;
            const WheelSampling kept = wheelSampling(drive, file("model"), with_margin, 2);
            const WheelSampling all = wheelSampling(drive, file("model"), without_margin, 2);
            std::cout << "wheel cells sampled over the drive: " << kept.cells << " with the margin, " << all.cells
                      << " without (" << all.without_observed_neighbourhood << " of them near unobserved cells)\n";
            EXPECT_GT(kept.cells, 0);
            EXPECT_EQ(kept.without_observed_neighbourhood, 0);
            EXPECT_GT(all.without_observed_neighbourhood, 0);
            EXPECT_EQ(kept.cells, all.cells - all.without_observed_neighbourhood);
        }
    }  // namespace
}  // namespace trav::online
