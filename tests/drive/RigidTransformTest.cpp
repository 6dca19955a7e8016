#include "trav/drive/RigidTransform.h"

#include "DriveTestSupport.h"

#include <gtest/gtest.h>

namespace trav::drive
{
    namespace
    {
        Eigen::Matrix3d someRotation()
        {
            return Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, -0.5).normalized()).toRotationMatrix();
        }

        std::vector<double> rowsOf(const Eigen::Matrix3d &R, const Eigen::Vector3d &t)
        {
            return {R(0, 0), R(0, 1), R(0, 2), t.x(), R(1, 0), R(1, 1), R(1, 2), t.y(),
                    R(2, 0), R(2, 1), R(2, 2), t.z(), 0.0,     0.0,     0.0,     1.0};
        }
    }  // namespace

    TEST(RigidTransform, ReorthonormalisesWithinTheTolerance)
    {
        Eigen::Matrix3d R = someRotation();
        R(0, 1) += 2e-3;
        R(2, 2) -= 1e-3;
        ASSERT_GT(orthonormalityError(R), 1e-4);
        ASSERT_LT(orthonormalityError(R), kRotationTolerance);
        const std::optional<Eigen::Matrix3d> fixed = reorthonormalised(R);
        ASSERT_TRUE(fixed.has_value());
        EXPECT_LT(orthonormalityError(*fixed), 1e-14);
        EXPECT_NEAR(fixed->determinant(), 1.0, 1e-14);
        EXPECT_LT((*fixed - someRotation()).cwiseAbs().maxCoeff(), 3e-3);
    }

    TEST(RigidTransform, ThreeDecimalRotationsOfARealSourceAreAccepted)
    {
        // tradr-offroad's T_vehicle_lidar, as written with three decimals.
        const std::vector<double> values = {-0.704, 0.655,  0.274, 0.227, -0.682, -0.732, -0.001, 0.0,
                                            0.200,  -0.187, 0.962, 0.474, 0.0,    0.0,    0.0,    1.0};
        const Eigen::Isometry3d T = rigidTransformFromRowMajor(values, "test");
        EXPECT_LT(orthonormalityError(T.linear()), 1e-14);
        EXPECT_EQ(T.translation(), Eigen::Vector3d(0.227, 0.0, 0.474));
    }

    TEST(RigidTransform, ExactRotationsAreKeptBitForBit)
    {
        const Eigen::Isometry3d T = rigidTransformFromRowMajor(rowsOf(someRotation(), {1, 2, 3}), "test");
        EXPECT_EQ(T.linear(), someRotation());
        EXPECT_EQ(rowMajor(T), rowsOf(someRotation(), {1, 2, 3}));
    }

    TEST(RigidTransform, RejectsRotationsBeyondTheToleranceAndReflections)
    {
        Eigen::Matrix3d R = someRotation();
        R(1, 0) += 0.02;
        EXPECT_FALSE(reorthonormalised(R).has_value());
        test::expectInputError([&] { rigidTransformFromRowMajor(rowsOf(R, {0, 0, 0}), "cfg.yaml: T_a_b"); },
                               {"cfg.yaml: T_a_b", "not orthonormal"});
        const Eigen::Matrix3d reflection = Eigen::Vector3d(1, 1, -1).asDiagonal();
        EXPECT_FALSE(reorthonormalised(reflection).has_value());
        EXPECT_FALSE(reorthonormalised(2.0 * Eigen::Matrix3d::Identity()).has_value());
    }

    TEST(RigidTransform, RejectsABadLastRowOrCount)
    {
        std::vector<double> values = rowsOf(Eigen::Matrix3d::Identity(), {0, 0, 0});
        values[15] = 2.0;
        test::expectInputError([&] { rigidTransformFromRowMajor(values, "where"); }, {"where", "last row"});
        values.resize(9);
        test::expectInputError([&] { rigidTransformFromRowMajor(values, "where"); }, {"where", "12 or 16"});
    }
}  // namespace trav::drive
