#include "trav/drive/RigidTransform.h"

#include "Text.h"

#include "trav/core/Error.h"

#include <Eigen/SVD>

#include <cmath>

namespace trav::drive
{
    namespace
    {
        /// Rotations this close to orthonormal are kept as they are (exact round trips of written files).
        constexpr double kAlreadyOrthonormal = 1e-12;

        bool lastRowIsHomogeneous(const std::vector<double> &values)
        {
            return values[12] == 0.0 && values[13] == 0.0 && values[14] == 0.0 && values[15] == 1.0;
        }
    }  // namespace

    bool isRigid(const Eigen::Isometry3d &T)
    {
        return T.matrix().allFinite() && orthonormalityError(T.linear()) <= kRigidTolerance;
    }

    double orthonormalityError(const Eigen::Matrix3d &R)
    {
        return (R.transpose() * R - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff();
    }

    std::optional<Eigen::Matrix3d> reorthonormalised(const Eigen::Matrix3d &R)
    {
        if (!R.allFinite() || R.determinant() <= 0.0)
            return std::nullopt;
        const double error = orthonormalityError(R);
        if (error < kAlreadyOrthonormal)
            return R;
        if (!(error < kRotationTolerance))
            return std::nullopt;
        const Eigen::JacobiSVD<Eigen::Matrix3d> svd(R, Eigen::ComputeFullU | Eigen::ComputeFullV);
        return Eigen::Matrix3d(svd.matrixU() * svd.matrixV().transpose());
    }

    Eigen::Isometry3d rigidTransformFromRowMajor(const std::vector<double> &values, const std::string &where)
    {
        if (values.size() != 12 && values.size() != 16)
            throw InputError(where + ": expected 12 or 16 numbers, got " + std::to_string(values.size()));
        for (std::size_t i = 0; i < values.size(); ++i)
            if (!std::isfinite(values[i]))
                throw InputError(where + ": element " + std::to_string(i) + " is not finite");
        if (values.size() == 16 && !lastRowIsHomogeneous(values))
            throw InputError(where + ": the last row must be 0 0 0 1, got " + detail::formatNumber(values[12]) + " " +
                             detail::formatNumber(values[13]) + " " + detail::formatNumber(values[14]) + " " +
                             detail::formatNumber(values[15]));
        Eigen::Matrix3d R;
        Eigen::Vector3d t;
        for (int row = 0; row < 3; ++row)
        {
            for (int col = 0; col < 3; ++col)
                R(row, col) = values[static_cast<std::size_t>(4 * row + col)];
            t(row) = values[static_cast<std::size_t>(4 * row + 3)];
        }
        const std::optional<Eigen::Matrix3d> rotation = reorthonormalised(R);
        if (!rotation)
            throw InputError(where + ": the rotation is not orthonormal: max |R^T R - I| = " +
                             detail::formatNumber(orthonormalityError(R)) + " (accepted: < " +
                             detail::formatNumber(kRotationTolerance) + "), det(R) = " +
                             detail::formatNumber(R.determinant()) + " (must be > 0)");
        Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
        T.linear() = *rotation;
        T.translation() = t;
        return T;
    }

    std::vector<double> rowMajor(const Eigen::Isometry3d &T)
    {
        std::vector<double> values;
        for (int row = 0; row < 4; ++row)
            for (int col = 0; col < 4; ++col)
                values.push_back(T.matrix()(row, col));
        return values;
    }
}  // namespace trav::drive
