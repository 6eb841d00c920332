// SPDX-License-Identifier: MIT
#include "support/matrix_checks.hpp"

#include <algorithm>

#include <Eigen/Eigenvalues>
#include <fmt/format.h>

namespace frictionlab::test {

std::string symmetric_psd_failure(const Eigen::MatrixXd& p) {
  if (!p.allFinite()) return "not finite";
  const double asymmetry = (p - p.transpose()).cwiseAbs().maxCoeff();
  if (asymmetry != 0.0) return fmt::format("not symmetric: max |P - Pᵀ| = {:.3e}", asymmetry);
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(p, Eigen::EigenvaluesOnly);
  const double lowest = es.eigenvalues().minCoeff();
  const double bound = -1e-9 * std::max(1e-300, es.eigenvalues().cwiseAbs().maxCoeff());
  if (lowest < bound) return fmt::format("smallest eigenvalue {:.6e} below {:.6e}", lowest, bound);
  return {};
}

}  // namespace frictionlab::test
