// SPDX-License-Identifier: MIT
#include "frictionlab/estimate/disturbance_observer.hpp"

#include "frictionlab/core/validate.hpp"
#include "frictionlab/core/within_ranges.hpp"

namespace frictionlab::estimate {

DisturbanceObserver::DisturbanceObserver(const DisturbanceObserverParams& p) : p_(p) {
  validate(p_, "observer");
  build_matrices();
}

Status DisturbanceObserver::retune(const DisturbanceObserverParams& p) noexcept {
  if (!within_ranges(p)) return Status::kInvalidInput;
  p_ = p;
  build_matrices();
  return Status::kOk;
}

void DisturbanceObserver::build_matrices() noexcept {
  const double b = p_.form == ObserverForm::kCorrected ? p_.k_v : -p_.k_v;
  const double kd = p_.k_d_effective();
  a_ << -b, -1.0 / p_.mass, kd, 0.0;
  b_ << 1.0 / p_.mass, b, 0.0, -kd;
  phi_.setIdentity();
  gamma_.setZero();
  cached_period_ = -1.0;
}

// e^{AT} for a 2x2 A by Cayley-Hamilton: e^{AT} = e^{sT} [c I + σ (A − s I)], s = tr A / 2,
// q² = s² − det A, c = cosh(qT) (cos for q² < 0), σ = sinh(qT)/q (sin(|q|T)/|q|; T for q = 0).
void DisturbanceObserver::discretise(double period) noexcept {
  const double s = 0.5 * a_.trace();
  const double det = a_(0, 0) * a_(1, 1) - a_(0, 1) * a_(1, 0);
  const double q2 = s * s - det;
  double c, sigma;
  if (q2 > 0.0) {
    const double q = std::sqrt(q2);
    c = std::cosh(q * period);
    sigma = std::sinh(q * period) / q;
  } else if (q2 < 0.0) {
    const double q = std::sqrt(-q2);
    c = std::cos(q * period);
    sigma = std::sin(q * period) / q;
  } else {
    c = 1.0;
    sigma = period;
  }
  const Eigen::Matrix2d I = Eigen::Matrix2d::Identity();
  phi_ = std::exp(s * period) * (c * I + sigma * (a_ - s * I));
  Eigen::Matrix2d a_adj;  // A⁻¹ = adj(A)/det(A); det = k_d'/m > 0 by validation
  a_adj << a_(1, 1), -a_(0, 1), -a_(1, 0), a_(0, 0);
  gamma_ = (a_adj / det) * (phi_ - I) * b_;
  cached_period_ = period;
}

}  // namespace frictionlab::estimate
