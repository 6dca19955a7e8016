// The two real drives of shared/data give sensible BEVs: a good part of the grid observed, colour on a good
// part of what the cameras can see, flat-ish ground near the vehicle, files that read back.
#include "trav/bev/BevFiles.h"
#include "trav/bev/BevPipeline.h"

#include "BevTestSupport.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iostream>

namespace trav::bev
{
    namespace
    {
#define TRAV_REQUIRE_REAL_DRIVE(folder, name)                                                                  \
    const std::string folder = test::realDrive(name);                                                        \
    if (folder.empty())                                                                                      \
    GTEST_SKIP() << "shared data drive '" << name << "' not found (TRAV_SHARED_DATA_DIR); skipping"

        /// Observed cells within `radius` [m] of the vehicle, and of those the coloured ones.
        struct Coverage
        {
            std::size_t observed = 0;
            std::size_t coloured = 0;
            double colouredFraction() const
            {
                return observed == 0 ? 0.0 : static_cast<double>(coloured) / static_cast<double>(observed);
            }
        };

        /// Coverage of the cells within `radius` [m] whose direction from the vehicle is within
        /// `half_angle` [rad] of `heading` [rad] (the vehicle's x = 0, counter-clockwise).
        Coverage coverage(const BevImage &bev, double radius, double heading = 0.0, double half_angle = M_PI)
        {
            Coverage c;
            for (int r = 0; r < bev.geometry.rows(); ++r)
                for (int col = 0; col < bev.geometry.cols(); ++col)
                {
                    const BevPoint p = bev.geometry.cellCenter(r, col);
                    const double off = std::remainder(std::atan2(p.y, p.x) - heading, 2.0 * M_PI);
                    if (std::hypot(p.x, p.y) > radius || std::fabs(off) > half_angle ||
                        bev.observed.at<std::uint8_t>(r, col) == 0)
                        continue;
                    ++c.observed;
                    c.coloured += bev.coloured.at<std::uint8_t>(r, col) != 0 ? 1 : 0;
                }
            return c;
        }

        void print(const std::string &name, const BevImage &bev)
        {
            std::cout << "[ " << name << " ] sweep " << bev.info.sweep_points << " points, coloured "
                      << bev.info.coloured_points << ", hidden " << bev.info.hidden_points << "; BEV points "
                      << bev.info.bev_points << "; observed " << 100.0 * bev.observedFraction() << " % of the grid, coloured "
                      << 100.0 * bev.colouredFraction() << " % of the observed; colourise "
                      << bev.info.timings.colourise_ms << " ms, fuse " << bev.info.timings.fuse_ms << " ms, rasterise "
                      << bev.info.timings.rasterise_ms << " ms\n";
        }

        /// The `fraction` quantile of a height layer over the observed cells within `radius` of the vehicle.
        float percentileNear(const cv::Mat &layer, const BevImage &bev, double radius, double fraction)
        {
            std::vector<float> heights;
            for (int r = 0; r < bev.geometry.rows(); ++r)
                for (int c = 0; c < bev.geometry.cols(); ++c)
                {
                    const BevPoint p = bev.geometry.cellCenter(r, c);
                    if (std::hypot(p.x, p.y) <= radius && bev.observed.at<std::uint8_t>(r, c) != 0)
                        heights.push_back(layer.at<float>(r, c));
                }
            if (heights.empty())
                return 0.0f;
            const auto k = static_cast<std::size_t>(fraction * static_cast<double>(heights.size() - 1));
            std::nth_element(heights.begin(), heights.begin() + static_cast<long>(k), heights.end());
            return heights[k];
        }
    }  // namespace

    TEST(BevRealDrives, Rellis3dFrameGivesASensibleBev)
    {
        TRAV_REQUIRE_REAL_DRIVE(folder, "rellis3d-frame");
        const drive::Drive drive = drive::Drive::open(folder);
        BevPipeline pipeline(drive.spec());
        const BevImage bev = pipeline.process(drive, drive.frames()[0]);
        print("rellis3d", bev);
        EXPECT_TRUE(bev.info.has_pose);
        EXPECT_TRUE(bev.info.has_colour);
        EXPECT_EQ(bev.info.sweep_points, 131072u);
        // One sweep: rings get sparse with range, so the whole 60 m grid is not densely observed ...
        EXPECT_GT(bev.observedFraction(), 0.10);
        // ... but near the vehicle about half the cells are (the rings are 0.2 m apart and more there).
        const Coverage near = coverage(bev, 12.0);
        EXPECT_GT(static_cast<double>(near.observed), 0.4 * M_PI * 12.0 * 12.0 / 0.04);
        // The camera (38 degrees wide) looks forward: within its view, most observed cells have colour.
        const Coverage in_view = coverage(bev, 25.0, 0.0, 15.0 * M_PI / 180.0);
        std::cout << "[ rellis3d ] in the camera's view (+-15 deg, 25 m): " << in_view.observed
                  << " observed cells, " << 100.0 * in_view.colouredFraction() << " % coloured\n";
        EXPECT_GT(in_view.observed, 500u);
        EXPECT_GT(in_view.colouredFraction(), 0.8);
        EXPECT_LT(coverage(bev, 25.0, M_PI, 60.0 * M_PI / 180.0).colouredFraction(), 0.01) << "nothing behind";
        // Open grass: the ground near the vehicle reads as ground.
        EXPECT_LT(std::fabs(percentileNear(bev.height_max, bev, 10.0, 0.5)), 0.1f);

        const test::TempDir out;
        writeBevFrame(bev, out.str(), drive.frames()[0].stem);
        const BevImage back = readBevFrame(out.str(), drive.frames()[0].stem);
        EXPECT_EQ(back.observedCells(), bev.observedCells());
        EXPECT_EQ(back.colouredCells(), bev.colouredCells());
    }

    TEST(BevRealDrives, TradrOffroadGivesASensibleBevWithThreeCameras)
    {
        TRAV_REQUIRE_REAL_DRIVE(folder, "tradr-offroad");
        const drive::Drive drive = drive::Drive::open(folder);
        BevPipeline pipeline(drive.spec());
        const BevImage bev = pipeline.process(drive, drive.frames()[0]);
        print("tradr", bev);
        EXPECT_TRUE(bev.info.has_pose);
        EXPECT_EQ(bev.info.cameras_used, 3u);
        EXPECT_GT(bev.observedFraction(), 0.05);  // a forest: trunks and undergrowth block the view early
        const Coverage near = coverage(bev, 8.0);
        std::cout << "[ tradr ] within 8 m: " << near.observed << " observed cells, "
                  << 100.0 * near.colouredFraction() << " % coloured\n";
        EXPECT_GT(near.observed, 1500u);
        EXPECT_GT(near.colouredFraction(), 0.5);  // front, left and rear cameras; no right camera
        EXPECT_GT(bev.colouredFraction(), 0.3);
        // A forest: more than half of the cells near the robot hold only undergrowth and trunks, but where the
        // ground is seen it reads as height 0.
        EXPECT_LT(std::fabs(percentileNear(bev.height_min, bev, 6.0, 0.25)), 0.05f);
        EXPECT_GT(percentileNear(bev.height_max, bev, 6.0, 0.75), 1.0f);

        // Each camera alone colours some of the cells; together they colour more.
        std::size_t alone_sum = 0;
        for (const drive::CameraModel &camera : drive.spec().cameras)
        {
            BevPipeline single(drive.spec());
            const drive::Frame &frame = drive.frames()[0];
            const BevImage one = single.process(drive.loadSweep(frame), {{camera.name, drive.loadImage(frame, camera.name)}},
                                                drive.poses().poseAt(frame.stamp), frame.stamp);
            std::cout << "[ tradr ] camera " << camera.name << " alone: " << 100.0 * one.colouredFraction()
                      << " % of the observed cells coloured\n";
            EXPECT_GT(one.colouredFraction(), 0.05) << camera.name;
            alone_sum += one.colouredCells();
        }
        EXPECT_GT(bev.colouredCells(), alone_sum / 2);
    }
}  // namespace trav::bev
