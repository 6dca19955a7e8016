// The BEV grid is exactly the standard BEV of trav-drive/1; the options validate.
#include "trav/bev/BevGeometry.h"
#include "trav/bev/BevOptions.h"
#include "trav/drive/DriveSpec.h"

#include "BevTestSupport.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace trav::bev
{
    namespace
    {
        using test::expectInputError;
    }

    TEST(BevGeometry, DefaultIsTheStandardBev)
    {
        const BevGeometry standard = BevGeometry::standard();
        EXPECT_EQ(standard, BevGeometry());
        EXPECT_EQ(standard, BevOptions().geometry());
        EXPECT_EQ(standard.rows(), drive::kBevCells);
        EXPECT_EQ(standard.cols(), drive::kBevCells);
        EXPECT_EQ(standard.resolution(), drive::kBevResolution);
        EXPECT_EQ(standard.cellCount(), 90000u);
        EXPECT_DOUBLE_EQ(standard.halfExtentX(), 30.0);
        EXPECT_DOUBLE_EQ(standard.halfExtentY(), 30.0);
    }

    TEST(BevGeometry, CellCentresAreExactlyTheSpecFormula)
    {
        // drive-format.md: the centre of cell (r, c) is at x = (150 - r - 0.5) * 0.2, y = (150 - c - 0.5) * 0.2.
        const BevGeometry bev = BevGeometry::standard();
        for (int r : {0, 1, 37, 148, 149, 150, 151, 298, 299})
            for (int c : {0, 2, 99, 149, 150, 200, 299})
            {
                const BevPoint centre = bev.cellCenter(r, c);
                EXPECT_EQ(centre.x, (150 - r - 0.5) * 0.2) << r << ", " << c;
                EXPECT_EQ(centre.y, (150 - c - 0.5) * 0.2) << r << ", " << c;
                EXPECT_EQ(bev.cellOf(centre.x, centre.y), (BevCell{r, c})) << r << ", " << c;
            }
    }

    TEST(BevGeometry, OrientationIsImageUpForwardAndRightIsVehicleRight)
    {
        const BevGeometry bev = BevGeometry::standard();
        // The vehicle's origin is the corner shared by cells (149, 149), (149, 150), (150, 149), (150, 150).
        EXPECT_EQ(bev.cellOf(0.05, 0.05), (BevCell{149, 149}));   // ahead, to the left
        EXPECT_EQ(bev.cellOf(0.05, -0.05), (BevCell{149, 150}));  // ahead, to the right
        EXPECT_EQ(bev.cellOf(-0.05, 0.05), (BevCell{150, 149}));  // behind, to the left
        EXPECT_EQ(bev.cellOf(29.99, 29.99), (BevCell{0, 0}));     // far ahead left = top left
        EXPECT_EQ(bev.cellOf(-29.99, -29.99), (BevCell{299, 299}));
        EXPECT_EQ(bev.cellOf(10.0, 0.1).col, 149);
        EXPECT_LT(bev.cellOf(10.0, 0.0).row, bev.cellOf(-10.0, 0.0).row);  // forward is up
    }

    TEST(BevGeometry, PointsOffTheGridAndNonFinitePointsHaveNoCell)
    {
        const BevGeometry bev = BevGeometry::standard();
        for (const BevPoint p : {BevPoint{30.01, 0.0}, BevPoint{-30.01, 0.0}, BevPoint{0.0, 30.01},
                                 BevPoint{0.0, -30.0}, BevPoint{std::nan(""), 0.0},
                                 BevPoint{0.0, std::numeric_limits<double>::infinity()}})
            EXPECT_FALSE(bev.contains(bev.cellOf(p.x, p.y))) << p.x << ", " << p.y;
        EXPECT_TRUE(bev.contains(bev.cellOf(30.0, 0.0)));  // the upper edge belongs to row 0
    }

    TEST(BevGeometry, OtherSizesKeepTheVehicleAtTheCentre)
    {
        const BevGeometry odd(5, 4, 0.5);
        EXPECT_EQ(odd.cellCenter(2, 0).x, 0.0);  // the middle row of 5 is centred on x = 0
        EXPECT_EQ(odd.cellCenter(2, 0).y, 0.75);
        EXPECT_EQ(odd.cellOf(0.0, 0.0), (BevCell{2, 2}));
        EXPECT_EQ(odd.linearIndex({2, 3}), 11u);
        expectInputError([] { BevGeometry(0, 4, 0.5); }, {"rows and cols", "0 x 4"});
        expectInputError([] { BevGeometry(4, 4, -0.5); }, {"resolution"});
        expectInputError([] { BevGeometry(4, 4, std::nan("")); }, {"resolution"});
    }

    TEST(BevOptions, DefaultsAreValidAndProblemsNameTheField)
    {
        EXPECT_EQ(BevOptions().validate(), "");
        const auto problem = [](auto change)
        {
            BevOptions options;
            change(options);
            return options.validate();
        };
        EXPECT_NE(problem([](BevOptions &o) { o.rows = 0; }).find("rows"), std::string::npos);
        EXPECT_NE(problem([](BevOptions &o) { o.resolution = 0.0; }).find("resolution"), std::string::npos);
        EXPECT_NE(problem([](BevOptions &o) { o.depth_cell_deg = -1.0; }).find("depth_cell_deg"), std::string::npos);
        EXPECT_NE(problem([](BevOptions &o) { o.depth_dilation_cells = -1; }).find("depth_dilation_cells"),
                  std::string::npos);
        EXPECT_NE(problem([](BevOptions &o) { o.depth_tolerance_m = std::nan(""); }).find("depth_tolerance_m"),
                  std::string::npos);
        EXPECT_NE(problem([](BevOptions &o) { o.voxel_size = 0.0; }).find("voxel_size"), std::string::npos);
        EXPECT_NE(problem([](BevOptions &o) { o.crop_radius = 20.0; }).find("half diagonal"), std::string::npos);
        EXPECT_NE(problem([](BevOptions &o) { o.max_age_sweeps = -1; }).find("max_age_sweeps"), std::string::npos);
        EXPECT_NE(problem([](BevOptions &o) { o.max_age_s = -1.0; }).find("max_age_s"), std::string::npos);
        EXPECT_NE(problem([](BevOptions &o) { o.max_voxels = 0; }).find("max_voxels"), std::string::npos);
        EXPECT_NE(problem([](BevOptions &o) { o.ground_window = 0.0; }).find("ground_window"), std::string::npos);
        EXPECT_NE(problem([](BevOptions &o) { o.ground_band = 0.0; }).find("ground_band"), std::string::npos);
    }
}  // namespace trav::bev
