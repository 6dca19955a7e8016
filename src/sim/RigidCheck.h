#pragma once
/// \file
/// \brief Checking that a transform given in options is rigid (private).

#include <Eigen/Geometry>

#include <string>

namespace trav::sim::detail
{
    /// \brief Empty when `T` is finite with an orthonormal rotation (to 1e-9) of determinant +1, else
    /// "<field>: ..." saying what is wrong.
    std::string rigidProblem(const std::string &field, const Eigen::Isometry3d &T);

    /// \brief Empty when `name` is non-empty letters, digits, '_' or '-', else "<field>: ...".
    std::string nameProblem(const std::string &field, const std::string &name);
}  // namespace trav::sim::detail
