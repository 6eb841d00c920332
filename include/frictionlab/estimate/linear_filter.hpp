// SPDX-License-Identifier: MIT
#pragma once
// A Kalman filter over a linear model whose A matrix may switch between a few modes chosen from
// the current estimate (the adaptive Dahl EKBF switches on sgn(ω̂); the KF estimator has one
// mode). The system model (A per mode, B, Qc, H, R) is plain data handed in by the estimator;
// the algorithms are those of kalman.hpp, in one of two forms:
//
//   discrete    continuous-discrete, exact ZOH over the period the loop passes in (Φ, Γ and Qd
//               by Van Loan, for every mode; the mode is frozen at the start of each period).
//               With process_noise = per_step, Qc is read as a per-step covariance (Qd = Qc),
//               the other reading of the paper.
//   continuous  Kalman-Bucy, measurement density Rc = R · T: state and Riccati equation
//               propagated exactly over the period for a mode held (kalman.hpp,
//               `bucy_propagate`: u held, y linear between the two samples). Mode switches
//               inside a period (approximation): the period is first propagated in the mode of
//               its start state x0; where the result x1 has another mode, the period is cut
//               into kSwitchPieces equal pieces, each given the mode of the state linearly
//               interpolated between x0 and x1 at its middle, and propagated again from x0 in
//               runs of equal mode (one exact step per run, from propagators cached for every
//               multiple of T/kSwitchPieces): the switch is placed to within T/(2 kSwitchPieces),
//               as the RK4 route this replaced resolved it to a sub-step, and the rest is exact.
//               `substeps` is not used by this form (kept for the settings' compatibility).
//               Rc is R · T0 of the cached nominal period T0 (a period jittering inside the band
//               below keeps the density of T0: at most kPeriodBand relative, no new exponential).
//               Cost: one (2N+3)-square matrix exponential per mode and piece length when a
//               period leaves the band below (off the loop's steady state), then per period one
//               N×N LU and N + 1 solves, three runs where a switch falls inside the period.
//
// One measurement y = H x with per-sample variance R [y²]. noexcept and allocation-free.
//
// Period rule (discrete form). Real servo threads jitter, and a matrix exponential per call costs
// ~50-100 steps. The exact discretisation is computed for a nominal period T0 (the first period
// passed in) and kept while every period T stays in the band |T − T0| <= kPeriodBand · T0. The
// band (2.5e-3) holds any two periods that jitter by up to kPeriodJitterBound = 1e-3 (1 µs at
// 1 kHz) around one value, whichever of them came first. Inside it, with δ = T − T0, Φ, Γ and Qd
// are the second-order
// Taylor expansions about T0, from derivative matrices cached with the discretisation
// (d/dT Φ = Φ A, d/dT Γ = Φ B, d/dT Qd = Φ Qc Φᵀ):
//   Φ(T)  = Φ0 + δ Φ0 A + δ²/2 Φ0 A²
//   Γ(T)  = Γ0 + δ Φ0 B + δ²/2 Φ0 A B
//   Qd(T) = Qd0 + δ Q1 + δ²/2 (A Q1 + Q1 Aᵀ),   Q1 = Φ0 Qc Φ0ᵀ
// whose error is third order, O((‖A‖ |δ|)³/6) relative (tests/test_estimate_kalman.cpp measures
// it against `discretise` at T); a jittered step costs a few N×N additions more than a steady
// one, and δ = 0 uses Φ0, Γ0, Qd0 themselves. A period outside the band becomes the new T0 (one
// exact discretisation, then cheap again). The continuous form keeps its propagators by the
// same rule (rows E0 + δ M E0 + δ²/2 M² E0, kalman.hpp), so a jittering period costs it 2N×(2N+3)
// multiply-adds per run more than a steady one.
#include <array>
#include <cmath>
#include <string_view>
#include <utility>

#include "frictionlab/core/fields.hpp"
#include "frictionlab/core/status.hpp"
#include "frictionlab/estimate/kalman.hpp"

namespace frictionlab::estimate {

enum class FilterForm { kDiscrete, kContinuous };
enum class ProcessNoise { kDensity, kPerStep };
// At the first sample: `start` (default) only initialises the estimate (x0, P0 from the
// estimator, its measured coordinates from y); `update` also takes the measurement update with
// that first y (Joseph form, both filter forms), as implementations that run predict/update from
// the very first sample do.
enum class FirstSample { kStart, kUpdate };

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
template <>
struct frictionlab::EnumNames<frictionlab::estimate::FirstSample> {
  using F = frictionlab::estimate::FirstSample;
  static constexpr std::array<std::pair<F, std::string_view>, 2> values{{{F::kStart, "start"}, {F::kUpdate, "update"}}};
};

namespace frictionlab::estimate {

struct FilterSettings {
  FilterForm form = FilterForm::kDiscrete;
  ProcessNoise process_noise = ProcessNoise::kDensity;
  double measurement_variance = 3.29e-6;  // R [rad²]: default q²/12 of a 1000-count encoder
  int substeps = 10;                      // not used (the continuous form is exact; see above)
  FirstSample first_sample = FirstSample::kStart;

  template <class Self, class V>
  static void fields(Self& s, V& v) {
    v("form", s.form, "discrete (exact ZOH, Joseph update) | continuous (Kalman-Bucy, Riccati integrated)");
    v("process_noise", s.process_noise, "density (Qd from Qc by Van Loan) | per_step (Qd = Qc)");
    v("measurement_variance", s.measurement_variance, Range::positive(), "rad^2",
      "R per sample; the continuous form uses the density R·T");
    v("substeps", s.substeps, Range::closed(1, 100000), "-",
      "not used: the continuous form propagates each period exactly (kept so that settings parse)");
    v("first_sample", s.first_sample, "start (initialise only) | update (also a measurement update at the first sample)");
  }
};

inline constexpr double kPeriodJitterBound = 1e-3;  // relative jitter served without a matrix exponential
inline constexpr double kPeriodBand = 2.5e-3;       // |T − T0| / T0 kept on the cached discretisation
inline constexpr int kSwitchPieces = 4;             // continuous form: grid that places a mode switch

template <int N, int Modes>
struct SwitchedLinearModel {
  std::array<Matrix<N, N>, Modes> a{};
  Matrix<N, 1> b = Matrix<N, 1>::Zero();
  Matrix<N, N> qc = Matrix<N, N>::Zero();
  Matrix<1, N> h = Matrix<1, N>::Zero();
};

// The period rule's expansion (header comment): the exact discretisation at T0 and the Taylor
// coefficients that give it at T0 + δ.
template <int N>
struct NominalDiscretisation {
  Discretisation<N, 1> nominal;
  Matrix<N, N> phi1 = Matrix<N, N>::Zero(), phi2 = Matrix<N, N>::Zero();        // Φ0 A, Φ0 A²/2
  Matrix<N, 1> gamma1 = Matrix<N, 1>::Zero(), gamma2 = Matrix<N, 1>::Zero();    // Φ0 B, Φ0 A B/2
  Matrix<N, N> q1 = Matrix<N, N>::Zero(), q2 = Matrix<N, N>::Zero();  // Φ0 Qc Φ0ᵀ, (A Q1 + Q1 Aᵀ)/2
  // (q1 = q2 = 0 for per-step noise: Qd = Qc at any T)

  static NominalDiscretisation make(const Matrix<N, N>& a, const Matrix<N, 1>& b, const Matrix<N, N>& qc,
                                    double period, ProcessNoise noise) noexcept {
    NominalDiscretisation d;
    d.nominal = discretise<N, 1>(a, b, qc, period);
    d.phi1 = d.nominal.phi * a;
    d.phi2 = 0.5 * d.phi1 * a;
    d.gamma1 = d.nominal.phi * b;
    d.gamma2 = 0.5 * d.phi1 * b;
    if (noise == ProcessNoise::kPerStep) {
      d.nominal.qd = qc;
      d.q1.setZero();
      d.q2.setZero();
    } else {
      d.q1 = d.nominal.phi * qc * d.nominal.phi.transpose();
      d.q2 = 0.5 * (a * d.q1 + d.q1 * a.transpose());
    }
    return d;
  }
  // Φ, Γ, Qd at T0 + δ, second order in δ.
  Discretisation<N, 1> at(double delta) const noexcept {
    Discretisation<N, 1> j;
    j.phi = nominal.phi + delta * (phi1 + delta * phi2);
    j.gamma = nominal.gamma + delta * (gamma1 + delta * gamma2);
    j.qd = nominal.qd + delta * (q1 + delta * q2);
    return j;
  }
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
    nominal_period_ = 0.0;  // the next step discretises exactly at its period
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
  // start(x0, p0) fills in (called only then), with a measurement update when first_sample is
  // update; every later one is step(u, y, period).
  template <class Start>
  Status start_or_step(double u, double y, double period, Start start) noexcept {
    if (started_) return step(u, y, period);
    Vector<N> x0;
    Matrix<N, N> p0;
    start(x0, p0);
    reset(x0, p0, y);
    if (settings_.first_sample == FirstSample::kUpdate)
      return update_joseph<N, 1>(model_.h, Matrix<1, 1>(settings_.measurement_variance), Vector<1>(y), x_, p_);
    return Status::kOk;
  }

  // Propagates over the period just ended with input u held, then takes the measurement y.
  Status step(double u, double y, double period) noexcept {
    if (!(period > 0.0) || !std::isfinite(u) || !std::isfinite(y)) return Status::kInvalidInput;
    const Vector<1> uv(u), yv(y);
    Status st;
    if (settings_.form == FilterForm::kDiscrete) {
      if (!(std::fabs(period - nominal_period_) <= kPeriodBand * nominal_period_)) rediscretise(period);
      const double delta = period - nominal_period_;
      const auto mode = static_cast<std::size_t>(mode_of_(x_));
      st = delta == 0.0 ? predict<N, 1>(discrete_[mode].nominal, uv, x_, p_)
                        : predict<N, 1>(discrete_[mode].at(delta), uv, x_, p_);
      if (ok(st)) st = update_joseph<N, 1>(model_.h, Matrix<1, 1>(settings_.measurement_variance), yv, x_, p_);
    } else {
      st = continuous_step(u, y, period);
    }
    previous_y_ = y;
    return st;
  }

  const Vector<N>& x() const noexcept { return x_; }
  const Matrix<N, N>& p() const noexcept { return p_; }
  const Model& model() const noexcept { return model_; }
  // The discrete form's nominal period T0 [s] (0 before the first step) and how many exact
  // discretisations it has made: one per period that left the jitter band.
  double nominal_period() const noexcept { return nominal_period_; }
  long discretisations() const noexcept { return discretisations_; }

 private:
  // Piece lengths cached for the continuous form: j T0 / kSwitchPieces, j = 1 .. kSwitchPieces
  // (index j − 1); one mode never switches, so only the whole period.
  static constexpr int kPieces = Modes > 1 ? kSwitchPieces : 1;

  // One exact run of `pieces` pieces of the period in `mode`, from piece `first`.
  Status run(int mode, int first, int pieces, double u, double y0, double y1, double period, Vector<N>& x,
             Matrix<N, N>& p) const noexcept {
    const auto& prop = continuous_[static_cast<std::size_t>(mode)][static_cast<std::size_t>(pieces - 1)];
    const double share = static_cast<double>(pieces) / kPieces, s0 = static_cast<double>(first) / kPieces;
    const double delta = (period - nominal_period_) * share, length = period * share;
    const double ya = y0 + s0 * (y1 - y0), yb = y0 + (s0 + share) * (y1 - y0);
    if (delta == 0.0) return bucy_propagate<N>(prop.e0, length, u, ya, yb, x, p);
    return bucy_propagate<N>(prop.at(delta), length, u, ya, yb, x, p);
  }

  Status continuous_step(double u, double y, double period) noexcept {
    if (!(std::fabs(period - nominal_period_) <= kPeriodBand * nominal_period_)) repropagate(period);
    const int m0 = mode_of_(x_);
    Vector<N> x1 = x_;
    Matrix<N, N> p1 = p_;
    Status st = run(m0, 0, kPieces, u, previous_y_, y, period, x1, p1);
    if constexpr (Modes > 1) {
      if (ok(st) && mode_of_(x1) != m0) {
        // A switch inside the period: the mode of each piece from the state interpolated at its
        // middle, then one exact run per stretch of equal mode, from x0 again.
        std::array<int, kPieces> modes{};
        bool all_m0 = true;
        for (int k = 0; k < kPieces; ++k) {
          const double s = (k + 0.5) / kPieces;
          modes[static_cast<std::size_t>(k)] = mode_of_(Vector<N>(x_ + s * (x1 - x_)));
          all_m0 = all_m0 && modes[static_cast<std::size_t>(k)] == m0;
        }
        if (!all_m0) {
          x1 = x_;
          p1 = p_;
          for (int k = 0; k < kPieces && ok(st);) {
            int end = k + 1;
            while (end < kPieces && modes[static_cast<std::size_t>(end)] == modes[static_cast<std::size_t>(k)]) ++end;
            st = run(modes[static_cast<std::size_t>(k)], k, end - k, u, previous_y_, y, period, x1, p1);
            k = end;
          }
        }
      }
    }
    if (ok(st)) {
      x_ = x1;
      p_ = p1;
    }
    return st;
  }

  void repropagate(double period) noexcept {
    const double rc = settings_.measurement_variance * period;
    for (int m = 0; m < Modes; ++m)
      for (int j = 1; j <= kPieces; ++j)
        continuous_[static_cast<std::size_t>(m)][static_cast<std::size_t>(j - 1)] = make_bucy_propagator<N>(
            model_.a[static_cast<std::size_t>(m)], model_.b, model_.qc, model_.h, rc, period * j / kPieces);
    nominal_period_ = period;
    ++discretisations_;
  }

  void rediscretise(double period) noexcept {
    for (int m = 0; m < Modes; ++m)
      discrete_[static_cast<std::size_t>(m)] = NominalDiscretisation<N>::make(
          model_.a[static_cast<std::size_t>(m)], model_.b, model_.qc, period, settings_.process_noise);
    nominal_period_ = period;
    ++discretisations_;
  }

  Model model_;
  FilterSettings settings_;
  ModeOf mode_of_;
  Vector<N> x_ = Vector<N>::Zero();
  Matrix<N, N> p_ = Matrix<N, N>::Identity();
  double previous_y_ = 0.0;
  double nominal_period_ = 0.0;
  long discretisations_ = 0;
  bool started_ = false;  // reset() has given the filter its initial estimate
  std::array<NominalDiscretisation<N>, Modes> discrete_{};
  std::array<std::array<BucyPropagator<N>, kPieces>, Modes> continuous_{};
};

}  // namespace frictionlab::estimate
