#include "RigidCheck.h"

#include <cctype>

namespace trav::sim::detail
{
    std::string rigidProblem(const std::string &field, const Eigen::Isometry3d &T)
    {
        if (!T.matrix().allFinite())
            return field + ": must be finite";
        const Eigen::Matrix3d R = T.linear();
        const double error = (R.transpose() * R - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff();
        if (error > 1e-9 || R.determinant() < 0.0)
            return field + ": the rotation must be orthonormal with determinant +1";
        return "";
    }

    std::string nameProblem(const std::string &field, const std::string &name)
    {
        if (name.empty())
            return field + ": must not be empty";
        for (const char c : name)
            if (!std::isalnum(static_cast<unsigned char>(c)) && c != '_' && c != '-')
                return field + ": '" + name + "' may hold only letters, digits, '_' and '-'";
        return "";
    }
}  // namespace trav::sim::detail
