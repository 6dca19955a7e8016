// The BEV -> odom map resampling: a cell ahead of the vehicle lands ahead of it in the odom frame for any
// heading; unobserved and off-BEV cells stay unknown; lethal follows; bad layers are errors.
#include "trav/core/Error.h"
#include "trav/online/OdomMapProjection.h"

#include <gtest/gtest.h>

#include <cmath>

namespace trav::online
{
    namespace
    {
        Eigen::Isometry3d pose(double x, double y, double yaw)
        {
            Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
            T.translation() = Eigen::Vector3d(x, y, 0.3);
            T.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
            return T;
        }

        TEST(OdomMapProjection, ACellAheadLandsAheadForAnyHeading)
        {
            const bev::BevGeometry bev = bev::BevGeometry::standard();
            cv::Mat traversability(bev.rows(), bev.cols(), CV_32F, cv::Scalar(0.25F));
            cv::Mat observed(bev.rows(), bev.cols(), CV_8UC1, cv::Scalar(255));
            cv::Mat lethal = cv::Mat::zeros(bev.rows(), bev.cols(), CV_8UC1);
            // 3 x 3 blocks: the map's cells are rotated against the BEV's, so the map cell holding a point
            // takes one of the BEV cells around it.
            const bev::BevCell ahead = bev.cellOf(10.1, 0.1);  // 10 m ahead of the vehicle
            traversability(cv::Rect(ahead.col - 1, ahead.row - 1, 3, 3)).setTo(0.75F);
            const bev::BevCell left = bev.cellOf(0.1, 6.1);   // 6 m to its left: lethal
            lethal(cv::Rect(left.col - 1, left.row - 1, 3, 3)).setTo(255);
            for (const double yaw : {0.0, 0.7, M_PI / 2, 2.5, -2.0})
            {
                const TraversabilityMap map = projectToOdom(traversability, observed, lethal, bev, pose(12.3, -4.1, yaw));
                const Eigen::Vector2d at_ahead = Eigen::Vector2d(12.3, -4.1) + 10.1 * Eigen::Vector2d(std::cos(yaw), std::sin(yaw)) +
                                                 0.1 * Eigen::Vector2d(-std::sin(yaw), std::cos(yaw));
                EXPECT_FLOAT_EQ(map.at(at_ahead).probability, 0.75F) << yaw;
                const Eigen::Vector2d at_left = Eigen::Vector2d(12.3, -4.1) + 0.1 * Eigen::Vector2d(std::cos(yaw), std::sin(yaw)) +
                                                6.1 * Eigen::Vector2d(-std::sin(yaw), std::cos(yaw));
                EXPECT_TRUE(map.at(at_left).lethal) << yaw;
                EXPECT_FLOAT_EQ(map.at(Eigen::Vector2d(12.3, -4.1)).probability, 0.25F) << yaw;
                // The map is odom-aligned, 60 m wide, its origin on whole cells.
                EXPECT_EQ(map.geometry().sizeX(), 300);
                EXPECT_NEAR(std::remainder(map.geometry().origin().x(), 0.2), 0.0, 1e-9);
            }
        }

        TEST(OdomMapProjection, UnobservedAndOffBevCellsStayUnknown)
        {
            const bev::BevGeometry bev(10, 10, 0.2);  // a 2 m BEV inside a 60 m map
            cv::Mat traversability(10, 10, CV_32F, cv::Scalar(1.0F));
            cv::Mat observed(10, 10, CV_8UC1, cv::Scalar(255));
            observed.at<std::uint8_t>(0, 0) = 0;  // the front-left corner
            const TraversabilityMap map = projectToOdom(traversability, observed, cv::Mat(), bev, pose(0.0, 0.0, 0.0));
            EXPECT_TRUE(map.at(Eigen::Vector2d(0.1, 0.1)).observed);
            EXPECT_FALSE(map.at(Eigen::Vector2d(0.9, 0.9)).observed);  // cell (0, 0) of the BEV
            EXPECT_FALSE(map.at(Eigen::Vector2d(5.0, 0.0)).observed);  // off the BEV
            std::size_t observed_cells = 0;
            for (int y = 0; y < map.geometry().sizeY(); ++y)
                for (int x = 0; x < map.geometry().sizeX(); ++x)
                    observed_cells += map.observed({x, y}) ? 1 : 0;
            EXPECT_EQ(observed_cells, 99u);
        }

        TEST(OdomMapProjection, RejectsBadLayersAndValues)
        {
            const bev::BevGeometry bev(10, 10, 0.2);
            const cv::Mat observed(10, 10, CV_8UC1, cv::Scalar(255));
            cv::Mat traversability(10, 10, CV_32F, cv::Scalar(0.5F));
            EXPECT_THROW(projectToOdom(cv::Mat(10, 11, CV_32F), observed, cv::Mat(), bev, pose(0, 0, 0)), InputError);
            EXPECT_THROW(projectToOdom(traversability, cv::Mat(10, 10, CV_32F), cv::Mat(), bev, pose(0, 0, 0)), InputError);
            traversability.at<float>(3, 4) = std::nanf("");
            try
            {
                projectToOdom(traversability, observed, cv::Mat(), bev, pose(0, 0, 0));
                ADD_FAILURE() << "NaN accepted";
            }
            catch (const InputError &e)
            {
                EXPECT_NE(std::string(e.what()).find("(3, 4)"), std::string::npos) << e.what();
            }
            OdomMapOptions options;
            options.cells = 0;
            EXPECT_THROW(projectToOdom(cv::Mat(10, 10, CV_32F, cv::Scalar(0.5F)), observed, cv::Mat(), bev, pose(0, 0, 0), options),
                         InputError);
        }
    }  // namespace
}  // namespace trav::online
