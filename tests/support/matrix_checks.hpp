// SPDX-License-Identifier: MIT
#pragma once
// Checks on covariance matrices shared by the estimator tests. Compiled once (Eigen's
// eigensolver costs seconds per matrix size in every file that instantiates it).
#include <string>

#include <Eigen/Core>

namespace frictionlab::test {

// Empty when P is finite, exactly symmetric and positive semi-definite (smallest eigenvalue at
// least −1e-9 times the largest magnitude); otherwise what is wrong, with the numbers.
std::string symmetric_psd_failure(const Eigen::MatrixXd& p);

}  // namespace frictionlab::test
