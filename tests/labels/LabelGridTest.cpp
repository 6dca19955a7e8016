// The label grid is the standard BEV of trav-drive/1: cell centres, the inverse mapping, image checks.
#include "trav/core/Error.h"
#include "trav/labels/LabelGrid.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace trav::labels
{
    namespace
    {
        TEST(LabelGrid, DefaultIsTheStandardBev)
        {
            const LabelGrid grid;
            EXPECT_EQ(grid.cells(), 300);
            EXPECT_DOUBLE_EQ(grid.resolution(), 0.2);
            EXPECT_DOUBLE_EQ(grid.halfExtent(), 30.0);
        }

        TEST(LabelGrid, CellCentresFollowTheSpec)
        {
            const LabelGrid grid;
            for (const BevCell cell : {BevCell{0, 0}, BevCell{149, 150}, BevCell{299, 299}, BevCell{17, 230}})
            {
                const Eigen::Vector2d centre = grid.cellCentre(cell);
                EXPECT_NEAR(centre.x(), (150 - cell.row - 0.5) * 0.2, 1e-12);
                EXPECT_NEAR(centre.y(), (150 - cell.col - 0.5) * 0.2, 1e-12);
                const std::optional<BevCell> back = grid.cellOf(centre.x(), centre.y());
                ASSERT_TRUE(back.has_value());
                EXPECT_EQ(back->row, cell.row);
                EXPECT_EQ(back->col, cell.col);
            }
        }

        TEST(LabelGrid, ForwardIsUpAndLeftIsLeft)
        {
            const LabelGrid grid;
            const BevCell ahead_left = *grid.cellOf(10.0, 5.0);  // 10 m ahead, 5 m to the left
            EXPECT_LT(ahead_left.row, 150);
            EXPECT_LT(ahead_left.col, 150);
            const BevCell behind_right = *grid.cellOf(-10.0, -5.0);
            EXPECT_GE(behind_right.row, 150);
            EXPECT_GE(behind_right.col, 150);
        }

        TEST(LabelGrid, PointsOffTheGridOrNotFiniteHaveNoCell)
        {
            const LabelGrid grid;
            EXPECT_FALSE(grid.cellOf(30.01, 0.0));
            EXPECT_FALSE(grid.cellOf(0.0, -30.0));
            EXPECT_TRUE(grid.cellOf(30.0, 0.0));  // the upper edge belongs to row 0
            EXPECT_FALSE(grid.cellOf(std::numeric_limits<double>::quiet_NaN(), 0.0));
            EXPECT_FALSE(grid.cellOf(0.0, std::numeric_limits<double>::infinity()));
        }

        TEST(LabelGrid, ChecksImages)
        {
            const LabelGrid grid;
            EXPECT_EQ(grid.checkImage(grid.makeImage(128), "mask"), "");
            EXPECT_EQ(grid.checkImage(cv::Mat(200, 300, CV_8UC1), "observed mask"),
                      "observed mask: must be 300 x 300 CV_8UC1, got 200 x 300 (rows x cols) of type CV_8UC1");
            EXPECT_NE(grid.checkImage(cv::Mat(300, 300, CV_8UC3), "m").find("CV_8UC3"), std::string::npos);
            EXPECT_NE(grid.checkImage(cv::Mat(), "m").find("an empty image"), std::string::npos);
            EXPECT_THROW(grid.requireImage(cv::Mat(1, 1, CV_8UC1), "m"), InputError);
        }

        TEST(LabelGrid, RejectsBadGeometry)
        {
            EXPECT_THROW(LabelGrid(0, 0.2), InputError);
            EXPECT_THROW(LabelGrid(10, -1.0), InputError);
            EXPECT_THROW(LabelGrid(10, std::nan("")), InputError);
            const LabelGrid small(10, 1.0);
            EXPECT_NEAR(small.cellCentre({0, 0}).x(), 4.5, 1e-12);
        }
    }  // namespace
}  // namespace trav::labels
