// Rasterisation: heights above a robust local ground (a box on a slope), colour means, density, the
// observed mask, points off the grid, and the network input's layout.
#include "trav/bev/BevRasteriser.h"

#include "BevTestSupport.h"

#include <gtest/gtest.h>

#include <cmath>

namespace trav::bev
{
    namespace
    {
        using test::expectInputError;

        /// The slope z = 0.1 x + 0.05 y - 1 [m] of the tests.
        float slope(float x, float y)
        {
            return 0.1f * x + 0.05f * y - 1.0f;
        }

        /// The box of the tests: footprint [3.61, 4.59] x [-2.59, -1.61], top 0.8 m above the slope at its centre.
        struct Box
        {
            float x0 = 3.61f, x1 = 4.59f, y0 = -2.59f, y1 = -1.61f;
            float top() const
            {
                return slope(0.5f * (x0 + x1), 0.5f * (y0 + y1)) + 0.8f;
            }
            bool covers(float x, float y) const
            {
                return x >= x0 && x <= x1 && y >= y0 && y <= y1;
            }
        };

        void add(ColouredCloud &cloud, float x, float y, float z, PointColour colour = {})
        {
            cloud.xyz.emplace_back(x, y, z);
            cloud.colour.push_back(colour);
        }

        /// Slope points every 0.1 m over |x|, |y| <= 12 m (none under the box), the box's top every 0.05 m and
        /// its four sides every 0.05 m from the slope up to the top.
        ColouredCloud slopeWithBox(const Box &box)
        {
            ColouredCloud cloud;
            for (int i = -120; i <= 120; ++i)
                for (int j = -120; j <= 120; ++j)
                {
                    const float x = 0.1f * static_cast<float>(i) + 0.001f;
                    const float y = 0.1f * static_cast<float>(j) + 0.001f;
                    if (!box.covers(x, y))
                        add(cloud, x, y, slope(x, y));
                }
            for (float x = box.x0; x <= box.x1; x += 0.05f)
                for (float y = box.y0; y <= box.y1; y += 0.05f)
                    add(cloud, x, y, box.top());
            for (float t = 0.0f; t <= 1.0f; t += 0.05f)
            {
                const float x = box.x0 + t * (box.x1 - box.x0);
                const float y = box.y0 + t * (box.y1 - box.y0);
                const std::pair<float, float> sides[] = {{x, box.y0}, {x, box.y1}, {box.x0, y}, {box.x1, y}};
                for (const auto &[sx, sy] : sides)
                    for (float z = slope(sx, sy); z <= box.top(); z += 0.05f)
                        add(cloud, sx, sy, z);
            }
            return cloud;
        }

        float at(const cv::Mat &layer, int row, int col)
        {
            return layer.at<float>(row, col);
        }
    }  // namespace

    TEST(BevRasteriser, RecoversABoxOnASlopeAndReadsTheSlopeAsGround)
    {
        const Box box;
        BevRasteriser rasteriser;
        const BevImage bev = rasteriser.rasterise(slopeWithBox(box));
        ASSERT_EQ(bev.validate(), "");
        const BevGeometry &g = bev.geometry;

        // The box covers rows 127..131 (x in 3.6..4.6) and columns 158..162 (y in -1.6..-2.6).
        ASSERT_EQ(g.cellOf(4.1, -2.1), (BevCell{129, 160}));
        EXPECT_NEAR(at(bev.height_max, 129, 160), 0.8f, 0.02f);
        EXPECT_NEAR(at(bev.height_min, 129, 160), 0.8f, 0.02f);  // only the top inside
        for (int r = 127; r <= 131; ++r)
            for (int c = 158; c <= 162; ++c)
                EXPECT_NEAR(at(bev.height_max, r, c), 0.8f, 0.1f) << r << ", " << c;  // the slope: +-0.06 m
        EXPECT_NEAR(at(bev.height_min, 127, 158), 0.0f, 0.06f);  // a corner cell holds the sides down to the slope

        // Slope cells at least a window (3 m) from the box and from the edge of the data read ~0.
        int checked = 0;
        for (int r = 0; r < g.rows(); ++r)
            for (int c = 0; c < g.cols(); ++c)
            {
                const BevPoint p = g.cellCenter(r, c);
                const bool inside_data = std::fabs(p.x) < 10.0 && std::fabs(p.y) < 10.0;
                const bool near_box = p.x > box.x0 - 3.0 && p.x < box.x1 + 3.0 && p.y > box.y0 - 3.0 && p.y < box.y1 + 3.0;
                if (!inside_data || near_box)
                    continue;
                ++checked;
                ASSERT_NEAR(at(bev.height_max, r, c), 0.0f, 0.03f) << r << ", " << c;
                ASSERT_NEAR(at(bev.height_mean, r, c), 0.0f, 0.02f) << r << ", " << c;
                ASSERT_NEAR(at(bev.height_min, r, c), 0.0f, 0.03f) << r << ", " << c;
            }
        EXPECT_GT(checked, 8000);
        // Next to the box, the slope still reads ~0 (the box is not ground).
        EXPECT_NEAR(at(bev.height_max, 129, 165), 0.0f, 0.03f);
        EXPECT_NEAR(at(bev.height_max, 124, 160), 0.0f, 0.03f);
    }

    TEST(BevRasteriser, OneStrayLowPointDoesNotSinkTheGround)
    {
        ColouredCloud cloud;
        for (int i = -40; i <= 40; ++i)
            for (int j = -40; j <= 40; ++j)
                add(cloud, 0.1f * static_cast<float>(i) + 0.001f, 0.1f * static_cast<float>(j) + 0.001f, -1.0f);
        add(cloud, 1.05f, 1.05f, -2.0f);  // a reflection 1 m below the ground
        BevRasteriser rasteriser;
        const BevImage bev = rasteriser.rasterise(cloud);
        const BevCell cell = bev.geometry.cellOf(1.05, 1.05);
        EXPECT_NEAR(at(bev.height_min, cell.row, cell.col), -1.0f, 1e-4f);
        EXPECT_NEAR(at(bev.height_max, cell.row, cell.col), 0.0f, 1e-4f);
        EXPECT_NEAR(at(bev.height_max, cell.row + 1, cell.col + 1), 0.0f, 1e-4f);
        EXPECT_NEAR(at(bev.height_max, cell.row - 3, cell.col), 0.0f, 1e-4f);
    }

    TEST(BevRasteriser, CellsHoldMeanColourDensityAndObservedFlags)
    {
        ColouredCloud cloud;
        add(cloud, 0.05f, 0.05f, 0.0f, {0, 0, 255, 0});
        add(cloud, 0.06f, 0.07f, 0.2f, {255, 0, 0, 0});
        add(cloud, 0.07f, 0.06f, 0.1f);  // no colour
        add(cloud, -5.05f, 2.05f, 0.0f);
        add(cloud, 31.0f, 0.0f, 0.0f, {1, 2, 3, 0});  // off the grid
        add(cloud, 0.05f, 0.05f, std::nanf(""), {9, 9, 9, 0});  // not finite: ignored
        BevRasteriser rasteriser;
        const BevImage bev = rasteriser.rasterise(cloud);
        EXPECT_EQ(bev.info.bev_points, 4u);
        const BevCell a = bev.geometry.cellOf(0.05, 0.05);
        EXPECT_EQ(a, (BevCell{149, 149}));
        EXPECT_EQ(bev.rgb.at<cv::Vec3b>(a.row, a.col), cv::Vec3b(128, 0, 128));  // (255 + 0) / 2 = 127.5 -> 128
        EXPECT_EQ(bev.density.at<float>(a.row, a.col), 3.0f);
        EXPECT_EQ(bev.observed.at<std::uint8_t>(a.row, a.col), 255);
        EXPECT_EQ(bev.coloured.at<std::uint8_t>(a.row, a.col), 255);
        const BevCell b = bev.geometry.cellOf(-5.05, 2.05);
        EXPECT_EQ(bev.observed.at<std::uint8_t>(b.row, b.col), 255);
        EXPECT_EQ(bev.coloured.at<std::uint8_t>(b.row, b.col), 0);
        EXPECT_EQ(bev.rgb.at<cv::Vec3b>(b.row, b.col), cv::Vec3b(0, 0, 0));
        EXPECT_EQ(bev.observedCells(), 2u);
        EXPECT_EQ(bev.colouredCells(), 1u);
        EXPECT_DOUBLE_EQ(bev.colouredFraction(), 0.5);
        EXPECT_DOUBLE_EQ(bev.observedFraction(), 2.0 / 90000.0);
        // Unobserved cells are 0 everywhere.
        EXPECT_EQ(bev.density.at<float>(0, 0), 0.0f);
        EXPECT_EQ(bev.height_max.at<float>(0, 0), 0.0f);

        const BevImage empty = rasteriser.rasterise(ColouredCloud{});
        EXPECT_EQ(empty.observedCells(), 0u);
        EXPECT_EQ(empty.validate(), "");
    }

    TEST(BevRasteriser, StacksTheNetworkInputInChwOrder)
    {
        ColouredCloud cloud;
        add(cloud, 0.05f, 0.05f, 0.0f, {10, 20, 30, 0});
        add(cloud, 0.05f, 0.06f, 0.5f, {10, 20, 30, 0});
        BevRasteriser rasteriser;
        const BevImage bev = rasteriser.rasterise(cloud);
        const BevTensor rgb = toNetworkInput(bev);
        EXPECT_EQ(rgb.channels, 3);
        EXPECT_EQ(rgb.rows, 300);
        EXPECT_EQ(rgb.cols, 300);
        EXPECT_EQ(rgb.values.size(), 3u * 90000u);
        EXPECT_EQ(rgb.names, (std::vector<std::string>{"r", "g", "b"}));
        EXPECT_FLOAT_EQ(rgb.at(0, 149, 149), 30.0f / 255.0f);  // R first
        EXPECT_FLOAT_EQ(rgb.at(2, 149, 149), 10.0f / 255.0f);
        EXPECT_FLOAT_EQ(rgb.values[(1 * 300 + 149) * 300 + 149], 20.0f / 255.0f);
        EXPECT_FLOAT_EQ(rgb.at(0, 0, 0), 0.0f);

        const BevTensor all = toNetworkInput(bev, BevChannels::RgbAndGeometry);
        EXPECT_EQ(all.channels, 9);
        EXPECT_EQ(all.names, channelNames(BevChannels::RgbAndGeometry));
        EXPECT_EQ(all.names[3], "height_max");
        EXPECT_FLOAT_EQ(all.at(3, 149, 149), bev.height_max.at<float>(149, 149));
        EXPECT_FLOAT_EQ(all.at(5, 149, 149), bev.height_mean.at<float>(149, 149));
        EXPECT_FLOAT_EQ(all.at(6, 149, 149), std::log1p(2.0f));
        EXPECT_FLOAT_EQ(all.at(7, 149, 149), 1.0f);
        EXPECT_FLOAT_EQ(all.at(8, 149, 149), 1.0f);
        EXPECT_FLOAT_EQ(all.at(7, 0, 0), 0.0f);

        BevImage broken = bev;
        broken.height_max = cv::Mat();
        expectInputError([&] { toNetworkInput(broken); }, {"height_max"});
    }

    TEST(BevRasteriser, OtherGridSizesWork)
    {
        BevOptions options;
        options.rows = 50;
        options.cols = 40;
        options.resolution = 0.5;
        BevRasteriser rasteriser(options);
        ColouredCloud cloud;
        add(cloud, 12.4f, 9.9f, 1.0f);
        add(cloud, -12.6f, 0.0f, 1.0f);  // off the grid (12.5 m half extent)
        const BevImage bev = rasteriser.rasterise(cloud);
        EXPECT_EQ(bev.rgb.rows, 50);
        EXPECT_EQ(bev.rgb.cols, 40);
        EXPECT_EQ(bev.observedCells(), 1u);
        EXPECT_EQ(bev.observed.at<std::uint8_t>(0, 0), 255);
    }
}  // namespace trav::bev
