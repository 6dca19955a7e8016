#pragma once
/// \file
/// \brief Reading rigid transforms from files: rotations that are slightly off orthonormal (sources with
/// three decimals exist) are re-orthonormalised, others are rejected.

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <optional>
#include <string>
#include <vector>

namespace trav::drive
{
    /// \brief A rotation is accepted when max_ij |(R^T R - I)_ij| (the max-abs norm) is below this.
    constexpr double kRotationTolerance = 1e-2;

    /// \brief max_ij |(R^T R - I)_ij|: 0 for an exact rotation.
    double orthonormalityError(const Eigen::Matrix3d &R);

    /// \brief A transform that trav is given already built (an extrinsic, a pose), not read from numbers, is
    /// rigid when its rotation's orthonormalityError() is at most this.
    constexpr double kRigidTolerance = 1e-6;

    /// \brief True when `T` is finite and its rotation orthonormal to kRigidTolerance.
    bool isRigid(const Eigen::Isometry3d &T);

    /// \brief The rotation nearest to `R` in the Frobenius norm (the polar factor U V^T of R's SVD) when
    /// orthonormalityError(R) < kRotationTolerance and det(R) > 0; `R` itself when it is orthonormal to
    /// 1e-12 already; std::nullopt otherwise (too far off, a reflection, or not finite).
    std::optional<Eigen::Matrix3d> reorthonormalised(const Eigen::Matrix3d &R);

    /// \brief The rigid transform of 12 numbers (the top three rows, row-major) or 16 numbers (all four
    /// rows; the last must be 0 0 0 1), its rotation re-orthonormalised.
    /// \param where prefix of error messages, e.g. "drive.yaml: lidar.T_vehicle_lidar"
    /// \throws InputError "<where>: <why>" for a wrong count, a non-finite number, a last row other than
    /// 0 0 0 1, or a rotation that reorthonormalised() refuses (the message gives its error).
    Eigen::Isometry3d rigidTransformFromRowMajor(const std::vector<double> &values, const std::string &where);

    /// \brief The 16 numbers of `T`'s 4x4 matrix, row-major (what rigidTransformFromRowMajor() reads).
    std::vector<double> rowMajor(const Eigen::Isometry3d &T);
}  // namespace trav::drive
