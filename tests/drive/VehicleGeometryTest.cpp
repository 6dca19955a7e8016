#include "trav/drive/VehicleGeometry.h"

#include <gtest/gtest.h>

namespace trav::drive
{
    namespace
    {
        VehicleGeometry smallCar()
        {
            VehicleGeometry vehicle;
            vehicle.wheelbase = 2.0;
            vehicle.track_width = 1.2;
            vehicle.wheel_width = 0.2;
            vehicle.length = 3.0;
            vehicle.width = 1.5;
            vehicle.base_to_ground = 0.3;
            return vehicle;
        }
    }  // namespace

    TEST(VehicleGeometry, WheelContactPointsAreRearLeftRearRightFrontLeftFrontRight)
    {
        const auto points = smallCar().wheelContactPoints();
        EXPECT_EQ(points[0], Eigen::Vector3d(0.0, 0.6, -0.3));
        EXPECT_EQ(points[1], Eigen::Vector3d(0.0, -0.6, -0.3));
        EXPECT_EQ(points[2], Eigen::Vector3d(2.0, 0.6, -0.3));
        EXPECT_EQ(points[3], Eigen::Vector3d(2.0, -0.6, -0.3));
    }

    TEST(VehicleGeometry, RearOverhangDefaultsToHalfTheRemainingLength)
    {
        VehicleGeometry vehicle = smallCar();
        EXPECT_DOUBLE_EQ(vehicle.rearOverhang(), 0.5);
        vehicle.rear_overhang = 0.8;
        EXPECT_DOUBLE_EQ(vehicle.rearOverhang(), 0.8);
    }

    TEST(VehicleGeometry, DefaultIsValidAndBadValuesNameTheirField)
    {
        EXPECT_EQ(VehicleGeometry().validate(), "");
        VehicleGeometry vehicle = smallCar();
        vehicle.track_width = 0.0;
        EXPECT_NE(vehicle.validate().find("track_width"), std::string::npos);
        vehicle = smallCar();
        vehicle.rear_overhang = 3.5;
        EXPECT_NE(vehicle.validate().find("rear_overhang"), std::string::npos);
        vehicle = smallCar();
        vehicle.min_turning_radius = -1.0;
        EXPECT_NE(vehicle.validate().find("min_turning_radius"), std::string::npos);
        vehicle = smallCar();
        vehicle.base_to_ground = -0.1;
        EXPECT_NE(vehicle.validate().find("base_to_ground"), std::string::npos);
    }
}  // namespace trav::drive
