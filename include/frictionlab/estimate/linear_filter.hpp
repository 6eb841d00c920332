#pragma once
// A Kalman filter over a linear model whose A matrix may switch between a few modes chosen from
// the current estimate (the adaptive Dahl EKBF switches on sgn(ω̂); the KF estimator has one
// mode). The system model (A per mode, B, Qc, H, R) is plain data handed in by the estimator;
// the algorithms are those of kalman.hpp, in one of two forms:
//
//   discrete    continuous-discrete, exact ZOH over the period the loop passes in: Φ, Γ and Qd
//               (Van Loan) are recomputed only when the period changes, for every mode, and the
//               mode is frozen at the start of each period. With process_noise = per_step, Qc is
//               read as a per-step covariance (Qd = Qc), the other reading of the paper.
//   continuous  Kalman-Bucy: state and Riccati equation integrated by RK4 over the period, the
//               mode re-evaluated at every stage; measurement density Rc = R · T.
//
// One measurement y = H x with per-sample variance R [y²]. noexcept and allocation-free.
#include <array>
#include <string_view>
#include <utility>

#include "frictionlab/core/fields.hpp"
#include "frictionlab/core/status.hpp"
#include "frictionlab/estimate/kalman.hpp"

namespace frictionlab::estimate {

enum class FilterForm { kDiscrete, kContinuous };
enum class ProcessNoise { kDensity, kPerStep };

}  // namespace frictionlab::estimate

template <>
struct frictionlab::EnumNames<frictionlab::estimate::FilterForm> {
  using F = frictionlab::estimate::FilterForm;
  static constexpr std::array<std::pair<F, std::string_view>, 2> values{
      {{F::kDiscrete, "discrete"}, {F::kContinuous, "continuous"}}};
};
template <>
struct frictionlab::EnumNames<frictionlab::estimate::ProcessNoise> {
  using P = frictionlab::estimate::ProcessNoise;
  static constexpr std::array<std::pair<P, std::string_view>, 2> values{
      {{P::kDensity, "density"}, {P::kPerStep, "per_step"}}};
};

namespace frictionlab::estimate {

struct FilterSettings {
  FilterForm form = FilterForm::kDiscrete;
  ProcessNoise process_noise = ProcessNoise::kDensity;
  double measurement_variance = 3.29e-6;  // R [rad²]: default q²/12 of a 1000-count encoder
  int substeps = 10;                      // continuous form: RK4 steps per period

  template <class Self, class V>
  static void fields(Self& s, V& v) {
    v("form", s.form, "discrete (exact ZOH, Joseph update) | continuous (Kalman-Bucy, Riccati integrated)");
    v("process_noise", s.process_noise, "density (Qd from Qc by Van Loan) | per_step (Qd = Qc)");
    v("measurement_variance", s.measurement_variance, Range::positive(), "rad^2",
      "R per sample; the continuous form uses the density R·T");
    v("substeps", s.substeps, Range::closed(1, 100000), "-", "continuous form: RK4 steps per period");
  }
};

template <int N, int Modes>
struct SwitchedLinearModel {
  std::array<Matrix<N, N>, Modes> a{};
  Matrix<N, 1> b = Matrix<N, 1>::Zero();
  Matrix<N, N> qc = Matrix<N, N>::Zero();
  Matrix<1, N> h = Matrix<1, N>::Zero();
};

// ModeOf: int operator()(const Vector<N>&) const noexcept, in [0, Modes).
template <int N, int Modes, class ModeOf>
class SwitchedLinearFilter {
 public:
  using Model = SwitchedLinearModel<N, Modes>;

  SwitchedLinearFilter(const Model& model, const FilterSettings& settings, ModeOf mode_of)
      : model_(model), settings_(settings), mode_of_(mode_of) {}

  // New model and settings (run-time retuning) keeping the estimate x, P: re-discretised on the
  // next step. The caller has checked them (within_ranges); no allocation.
  void retune(const Model& model, const FilterSettings& settings) noexcept {
    model_ = model;
    settings_ = settings;
    discretised_period_ = 0.0;
  }

  // Forget the estimate: the next start_or_step starts the filter again.
  void restart() noexcept { started_ = false; }
  bool started() const noexcept { return started_; }

  void reset(const Vector<N>& x0, const Matrix<N, N>& p0, double y0) noexcept {
    x_ = x0;
    p_ = p0;
    previous_y_ = y0;
    started_ = true;
  }

  // One period of an estimator: the first measurement starts the filter at the x0, P0 that
  // start(x0, p0) fills in (called only then); every later one is step(u, y, period).
  template <class Start>
  Status start_or_step(double u, double y, double period, Start start) noexcept {
    if (started_) return step(u, y, period);
    Vector<N> x0;
    Matrix<N, N> p0;
    start(x0, p0);
    reset(x0, p0, y);
    return Status::kOk;
  }

  // Propagates over the period just ended with input u held, then takes the measurement y.
  Status step(double u, double y, double period) noexcept {
    if (!(period > 0.0) || !std::isfinite(u) || !std::isfinite(y)) return Status::kInvalidInput;
    const Vector<1> uv(u), yv(y);
    Status st;
    if (settings_.form == FilterForm::kDiscrete) {
      if (period != discretised_period_) rediscretise(period);
      st = predict<N, 1>(discrete_[static_cast<std::size_t>(mode_of_(x_))], uv, x_, p_);
      if (ok(st)) st = update_joseph<N, 1>(model_.h, Matrix<1, 1>(settings_.measurement_variance), yv, x_, p_);
    } else {
      const Rates rates{this};
      st = kalman_bucy_step<N, 1, 1>(rates, model_.h, model_.qc, Matrix<1, 1>(settings_.measurement_variance * period),
                                     uv, Vector<1>(previous_y_), yv, period, settings_.substeps, x_, p_);
    }
    previous_y_ = y;
    return st;
  }

  const Vector<N>& x() const noexcept { return x_; }
  const Matrix<N, N>& p() const noexcept { return p_; }
  const Model& model() const noexcept { return model_; }

 private:
  struct Rates {
    const SwitchedLinearFilter* self;
    Vector<N> rate(const Vector<N>& x, const Vector<1>& u) const noexcept {
      return self->model_.a[static_cast<std::size_t>(self->mode_of_(x))] * x + self->model_.b * u;
    }
    const Matrix<N, N>& jacobian(const Vector<N>& x, const Vector<1>&) const noexcept {
      return self->model_.a[static_cast<std::size_t>(self->mode_of_(x))];
    }
  };

  void rediscretise(double period) noexcept {
    for (int m = 0; m < Modes; ++m) {
      auto& d = discrete_[static_cast<std::size_t>(m)];
      d = discretise<N, 1>(model_.a[static_cast<std::size_t>(m)], model_.b, model_.qc, period);
      if (settings_.process_noise == ProcessNoise::kPerStep) d.qd = model_.qc;
    }
    discretised_period_ = period;
  }

  Model model_;
  FilterSettings settings_;
  ModeOf mode_of_;
  Vector<N> x_ = Vector<N>::Zero();
  Matrix<N, N> p_ = Matrix<N, N>::Identity();
  double previous_y_ = 0.0;
  double discretised_period_ = 0.0;
  bool started_ = false;  // reset() has given the filter its initial estimate
  std::array<Discretisation<N, 1>, Modes> discrete_{};
};

}  // namespace frictionlab::estimate
