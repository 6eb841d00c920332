// SPDX-License-Identifier: MIT
// frictionlab.rt: step objects over the real-time classes. Each has `step(...)` (one sample,
// returns the Status as an int: 0 ok, 1 limited, < 0 error) and `replay(period, **arrays)`, the
// same loop over whole logged arrays in C++ with the GIL released.
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <algorithm>
#include <array>
#include <limits>
#include <cmath>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "arrays.hpp"
#include "bindings.hpp"
#include "frictionlab/control/dahl_compensator.hpp"
#include "frictionlab/control/feed_drive_controller.hpp"
#include "frictionlab/control/pd_observer.hpp"
#include "frictionlab/control/pid.hpp"
#include "frictionlab/control/smc_contouring.hpp"
#include "frictionlab/control/static_compensator.hpp"
#include "frictionlab/core/error.hpp"
#include "frictionlab/estimate/adaptive_dahl.hpp"
#include "frictionlab/estimate/adaptive_lugre.hpp"
#include "frictionlab/estimate/disturbance_observer.hpp"
#include "frictionlab/estimate/friction_kf.hpp"
#include "yaml_from_python.hpp"

namespace frictionlab::python {
namespace {

namespace py = pybind11;

void check_period(double period) {
  if (!(period > 0.0) || !std::isfinite(period))
    throw InvalidParameter(fmt::format("period must be > 0 and finite, got {}", period));
}

// Named 1-D input arrays of one length (absent ones are zeros; `required` must be given).
struct Inputs {
  std::vector<DoubleArray> arrays;
  std::size_t n = 0;
  const double* operator[](std::size_t i) const { return arrays[i].data(); }
};

Inputs gather(const py::kwargs& kw, const std::vector<std::string>& names, const std::vector<std::string>& required,
              const char* what) {
  for (auto item : kw) {
    const auto key = item.first.cast<std::string>();
    bool known = false;
    for (const auto& n : names) known = known || n == key;
    if (!known) {
      std::string allowed;
      for (const auto& n : names) allowed += (allowed.empty() ? "" : ", ") + n;
      throw InvalidParameter(fmt::format("{}.replay: unknown array '{}' (allowed: {})", what, key, allowed));
    }
  }
  for (const auto& r : required)
    if (!kw.contains(r)) throw InvalidParameter(fmt::format("{}.replay needs the array '{}'", what, r));
  Inputs in;
  std::vector<bool> given;
  bool have_n = false;
  for (const auto& n : names) {
    given.push_back(kw.contains(n));
    if (!given.back()) {
      in.arrays.emplace_back();
      continue;
    }
    in.arrays.push_back(as_vector(kw[py::str(n)], n));
    const auto size = static_cast<std::size_t>(in.arrays.back().size());
    if (have_n && size != in.n)
      throw InvalidParameter(fmt::format("{}.replay: array '{}' has {} samples, expected {}", what, n, size, in.n));
    in.n = size;
    have_n = true;
  }
  for (std::size_t i = 0; i < names.size(); ++i) {  // absent arrays are zeros
    if (given[i]) continue;
    py::array_t<double> z = new_array({static_cast<py::ssize_t>(in.n)});
    std::fill(z.mutable_data(), z.mutable_data() + in.n, 0.0);
    in.arrays[i] = DoubleArray(z);
  }
  return in;
}

// Output columns of a replay: one array per name, n samples each.
struct Outputs {
  std::vector<std::string> names;
  std::vector<py::array_t<double>> arrays;
  std::vector<double*> data;
  Outputs(std::vector<std::string> n, std::size_t rows) : names(std::move(n)) {
    for (std::size_t i = 0; i < names.size(); ++i) {
      arrays.push_back(new_array({static_cast<py::ssize_t>(rows)}));
      data.push_back(arrays.back().mutable_data());
    }
  }
  py::dict dict() const {
    py::dict d;
    for (std::size_t i = 0; i < names.size(); ++i) d[py::str(names[i])] = arrays[i];
    return d;
  }
};

// ---- compensators and estimators: Status step(const Sample&, period, estimate&) --------------
const std::vector<std::string> kSampleFields{"t", "angle", "velocity", "error", "ref_velocity", "applied_torque"};

template <class C>
struct Compensator {
  C c;
  double estimate = 0.0;
  int step(double period, double t, double angle, double velocity, double error, double ref_velocity,
           double applied_torque) {
    check_period(period);
    const estimate::Sample s{t, angle, velocity, error, ref_velocity, applied_torque};
    return static_cast<int>(c.step(s, period, estimate));
  }
  py::dict signals() const {
    std::array<double, C::signal_names.size()> v{};
    c.signal_values(v.data());
    py::dict d;
    for (std::size_t i = 0; i < v.size(); ++i) d[py::str(std::string(C::signal_names[i].name))] = v[i];
    return d;
  }
  // Runs over whole arrays; t defaults to k * period. Stops at the first error status (the
  // remaining samples are NaN) and returns every sample's estimate, signals and status.
  py::dict replay(double period, const py::kwargs& kw) {
    check_period(period);
    const Inputs in = gather(kw, kSampleFields, {}, "replay");
    std::vector<std::string> names{"friction_estimate"};
    for (const auto& s : C::signal_names) names.emplace_back(s.name);
    names.emplace_back("status");
    Outputs out(names, in.n);
    const bool has_t = kw.contains("t");
    {
      py::gil_scoped_release nogil;
      std::array<double, C::signal_names.size()> v{};
      bool failed = false;
      for (std::size_t k = 0; k < in.n; ++k) {
        if (failed) {
          for (auto* d : out.data) d[k] = std::numeric_limits<double>::quiet_NaN();
          continue;
        }
        const double t = has_t ? in[0][k] : static_cast<double>(k) * period;
        const estimate::Sample s{t, in[1][k], in[2][k], in[3][k], in[4][k], in[5][k]};
        const Status st = c.step(s, period, estimate);
        c.signal_values(v.data());
        out.data[0][k] = estimate;
        for (std::size_t i = 0; i < v.size(); ++i) out.data[1 + i][k] = v[i];
        out.data[names.size() - 1][k] = static_cast<double>(static_cast<int>(st));
        failed = !ok(st);
      }
    }
    return out.dict();
  }
};

template <class C, class... Extra>
void bind_compensator(py::module_& m, const char* name, const char* doc) {
  using W = Compensator<C>;
  py::class_<W>(m, name, doc)
      .def("step", &W::step, py::arg("period"), py::kw_only(), py::arg("t") = 0.0, py::arg("angle") = 0.0,
           py::arg("velocity") = 0.0, py::arg("error") = 0.0, py::arg("ref_velocity") = 0.0,
           py::arg("applied_torque") = 0.0,
           "One control period: the Sample fields (estimate/sample.hpp) [rad, rad/s, N m]; returns the status.")
      .def("replay", &W::replay, py::arg("period"),
           "Runs over whole arrays named t, angle, velocity, error, ref_velocity, applied_torque (absent: zeros; "
           "t: k * period); returns friction_estimate, the object's signals and status per sample.")
      .def("reset", [](W& w) { w.c.reset(); w.estimate = 0.0; })
      .def_property_readonly("friction_estimate", [](const W& w) { return w.estimate; }, "[N m]")
      .def_property_readonly("signals", &W::signals);
}

estimate::RigidBody rigid_body(double inertia, double damping) {
  if (!(inertia > 0.0) || !std::isfinite(inertia))
    throw InvalidParameter(fmt::format("inertia must be > 0, got {}", inertia));
  if (!(damping >= 0.0) || !std::isfinite(damping))
    throw InvalidParameter(fmt::format("damping must be >= 0, got {}", damping));
  return {inertia, damping};
}

// The gear train of seed 001 Eqs. 10-13: motor and load inertias [kg m^2], dampings [N m s/rad],
// mesh stiffness [N m/rad].
estimate::TwoBody two_body(py::handle d) {
  estimate::TwoBody b;
  double* fields[] = {&b.motor_inertia, &b.load_inertia, &b.motor_damping, &b.mesh_damping, &b.mesh_stiffness};
  const char* names[] = {"motor_inertia", "load_inertia", "motor_damping", "mesh_damping", "mesh_stiffness"};
  const auto dict = py::reinterpret_borrow<py::dict>(d);
  for (auto item : dict) {
    const auto key = py::str(item.first).cast<std::string>();
    bool known = false;
    for (int i = 0; i < 5; ++i) known = known || key == names[i];
    if (!known)
      throw InvalidParameter(fmt::format("body.{}: unknown key (allowed: motor_inertia, load_inertia, motor_damping, "
                                         "mesh_damping, mesh_stiffness)", key));
  }
  for (int i = 0; i < 5; ++i) {
    if (!dict.contains(names[i])) throw InvalidParameter(fmt::format("body.{} is required", names[i]));
    const double x = dict[names[i]].cast<double>();
    const bool positive = i == 0 || i == 1 || i == 4;
    if (!std::isfinite(x) || (positive ? !(x > 0.0) : !(x >= 0.0)))
      throw InvalidParameter(fmt::format("body.{} must be {}, got {}", names[i], positive ? "> 0" : ">= 0", x));
    *fields[i] = x;
  }
  return b;
}

// A KF over a rigid body (inertia, damping) or, when `body` is a dict, over the gear train.
template <class Body, int Order>
Compensator<estimate::FrictionKf<Body, Order>> make_kf_on(const Body& body, py::handle params) {
  auto p = read_fields<estimate::FrictionKfParams>(params, "frictionlab.rt.FrictionKf");
  p.order = Order;
  return {estimate::FrictionKf<Body, Order>(body, p)};
}
template <int Order>
Compensator<estimate::FrictionKf<estimate::RigidBody, Order>> make_kf(double inertia, double damping, py::handle params) {
  return make_kf_on<estimate::RigidBody, Order>(rigid_body(inertia, damping), params);
}
template <int Order>
Compensator<estimate::FrictionKf<estimate::TwoBody, Order>> make_kf_two_body(py::dict body, py::handle params) {
  return make_kf_on<estimate::TwoBody, Order>(two_body(body), params);
}

// ---- the disturbance observer (seed 000 Eq. 3) -------------------------------------------------
struct Observer {
  estimate::DisturbanceObserver o;
  py::dict replay(double period, const py::kwargs& kw) {
    check_period(period);
    const Inputs in = gather(kw, {"force", "velocity"}, {"force", "velocity"}, "DisturbanceObserver");
    Outputs out({"velocity", "disturbance", "status"}, in.n);
    {
      py::gil_scoped_release nogil;
      bool failed = false;
      for (std::size_t k = 0; k < in.n; ++k) {
        const Status st = failed ? Status::kInvalidInput : o.step(in[0][k], in[1][k], period);
        failed = failed || !ok(st);
        out.data[0][k] = failed ? std::numeric_limits<double>::quiet_NaN() : o.state().velocity;
        out.data[1][k] = failed ? std::numeric_limits<double>::quiet_NaN() : o.state().disturbance;
        out.data[2][k] = static_cast<double>(static_cast<int>(st));
      }
    }
    return out.dict();
  }
};

// ---- PID with feedforward ----------------------------------------------------------------------
struct PidObject {
  control::Pid pid;
  double u = 0.0;
  py::dict replay(double period, const py::kwargs& kw) {
    check_period(period);
    const Inputs in = gather(kw, {"error", "feedforward"}, {"error"}, "Pid");
    Outputs out({"u", "status"}, in.n);
    {
      py::gil_scoped_release nogil;
      for (std::size_t k = 0; k < in.n; ++k) {
        const Status st = pid.step(in[0][k], in[1][k], period, u);
        out.data[0][k] = u;
        out.data[1][k] = static_cast<double>(static_cast<int>(st));
      }
    }
    return out.dict();
  }
};

// ---- SMC / ASMC contouring controller (seed 000 Eqs. 13-19) on a path --------------------------
struct Smc {
  control::SmcContouring smc;
  path::PathParams path;
  Eigen::Vector2d force = Eigen::Vector2d::Zero();
  int step(double t, double q_x, double q_y, double v_x, double v_y, double period, bool include_viscous) {
    check_period(period);
    return static_cast<int>(
        smc.step(path, t, Eigen::Vector2d(q_x, q_y), Eigen::Vector2d(v_x, v_y), period, include_viscous, force));
  }
  py::dict state() const {
    const auto& st = smc.state();
    py::dict d;
    d["e_tm"] = st.e(0);
    d["e_nm"] = st.e(1);
    d["e_tr"] = st.e_tr;
    d["e_nr"] = st.e_nr;
    d["S_t"] = st.sliding(0);
    d["S_n"] = st.sliding(1);
    d["K_c_t"] = st.gain(0);
    d["K_c_n"] = st.gain(1);
    d["f_c_x"] = st.force(0);
    d["f_c_y"] = st.force(1);
    d["t_shift"] = st.t_shift;
    return d;
  }
  // Arrays t [s], q_x, q_y [m] (measured), v_x, v_y [m/s]; t defaults to k * period.
  py::dict replay(double period, bool include_viscous, const py::kwargs& kw) {
    check_period(period);
    const Inputs in = gather(kw, {"t", "q_x", "q_y", "v_x", "v_y"}, {"q_x", "q_y", "v_x", "v_y"}, "SmcContouring");
    Outputs out({"f_c_x", "f_c_y", "S_t", "S_n", "K_c_t", "K_c_n", "e_tr", "e_nr", "status"}, in.n);
    const bool has_t = kw.contains("t");
    {
      py::gil_scoped_release nogil;
      bool failed = false;
      for (std::size_t k = 0; k < in.n; ++k) {
        const double t = has_t ? in[0][k] : static_cast<double>(k) * period;
        const Status st = failed ? Status::kInvalidInput
                                 : smc.step(path, t, Eigen::Vector2d(in[1][k], in[2][k]),
                                            Eigen::Vector2d(in[3][k], in[4][k]), period, include_viscous, force);
        failed = failed || !ok(st);
        const auto& s = smc.state();
        const double v[8] = {s.force(0), s.force(1), s.sliding(0), s.sliding(1), s.gain(0), s.gain(1), s.e_tr, s.e_nr};
        for (std::size_t i = 0; i < 8; ++i) out.data[i][k] = failed ? std::numeric_limits<double>::quiet_NaN() : v[i];
        out.data[8][k] = static_cast<double>(static_cast<int>(st));
      }
    }
    return out.dict();
  }
};

// ---- the seed 000 feed-drive controller stack (Eq. 5: f = f_c + f_f + f_d) ----------------------
// Input: the measured positions (what the loop's sensor gave the controller) at time t; output:
// the force command f_x, f_y [N] and the stack's signals (FeedDriveSignals, the trace's columns).
struct FeedDrive {
  control::FeedDriveController c;
  std::array<double, 2> force{0.0, 0.0};
  int step(double t, double q_x, double q_y, double period) {
    check_period(period);
    control::FeedDriveController::InputVector u = control::FeedDriveController::InputVector::Zero();
    const Status st = c.step({q_x, q_y}, t, period, u);
    force = {u(0), u(1)};
    return static_cast<int>(st);
  }
  py::dict signals() const {
    std::array<double, control::FeedDriveController::kSignals.size()> v{};
    c.signal_values(v);
    py::dict d;
    for (std::size_t i = 0; i < v.size(); ++i) d[py::str(std::string(c.kSignals[i].name))] = v[i];
    return d;
  }
  // Arrays t [s] (default k * period), q_x, q_y [m]; returns f_x, f_y and every signal per sample
  // ("status" is the step's own Status, which the stack also logs).
  py::dict replay(double period, const py::kwargs& kw) {
    check_period(period);
    const Inputs in = gather(kw, {"t", "q_x", "q_y"}, {"q_x", "q_y"}, "FeedDriveController");
    constexpr std::size_t ns = control::FeedDriveController::kSignals.size();
    std::vector<std::string> names{"f_x", "f_y"};
    for (const auto& s : control::FeedDriveController::kSignals) names.emplace_back(s.name);
    const std::size_t status_col = names.size() - 1;  // the stack's last signal is its status
    Outputs out(names, in.n);
    const bool has_t = kw.contains("t");
    {
      py::gil_scoped_release nogil;
      std::array<double, ns> v{};
      control::FeedDriveController::InputVector u = control::FeedDriveController::InputVector::Zero();
      bool failed = false;
      for (std::size_t k = 0; k < in.n; ++k) {
        const double t = has_t ? in[0][k] : static_cast<double>(k) * period;
        const Status st = failed ? Status::kInvalidInput : c.step({in[1][k], in[2][k]}, t, period, u);
        failed = failed || !ok(st);
        c.signal_values(v);
        out.data[0][k] = u(0);
        out.data[1][k] = u(1);
        for (std::size_t i = 0; i < ns; ++i) out.data[2 + i][k] = v[i];
        if (failed)
          for (std::size_t i = 0; i < status_col; ++i) out.data[i][k] = std::numeric_limits<double>::quiet_NaN();
        out.data[status_col][k] = static_cast<double>(static_cast<int>(st));
      }
      force = {u(0), u(1)};
    }
    return out.dict();
  }
};

// ---- PD position control + disturbance observer (seed 000 Eq. 2), one axis ---------------------
struct Pd {
  control::PdObserver pd;
  double force = 0.0;
  int step(double q, double r, double period, double r_d1, double r_d2) {
    check_period(period);
    return static_cast<int>(pd.step(q, r, r_d1, r_d2, period, force));
  }
  // Arrays q [m] (measured), r [m], r_d1 [m/s], r_d2 [m/s^2] (absent: zeros); returns force [N],
  // error [m], velocity [m/s], disturbance [N] and status per sample.
  py::dict replay(double period, const py::kwargs& kw) {
    check_period(period);
    const Inputs in = gather(kw, {"q", "r", "r_d1", "r_d2"}, {"q"}, "PdObserver");
    Outputs out({"force", "error", "velocity", "disturbance", "status"}, in.n);
    {
      py::gil_scoped_release nogil;
      bool failed = false;
      for (std::size_t k = 0; k < in.n; ++k) {
        const Status st = failed ? Status::kInvalidInput : pd.step(in[0][k], in[1][k], in[2][k], in[3][k], period, force);
        failed = failed || !ok(st);
        const auto& s = pd.state();
        const double v[4] = {s.force, s.error, s.velocity, pd.observer().disturbance()};
        for (std::size_t i = 0; i < 4; ++i) out.data[i][k] = failed ? std::numeric_limits<double>::quiet_NaN() : v[i];
        out.data[4][k] = static_cast<double>(static_cast<int>(st));
      }
    }
    return out.dict();
  }
};

}  // namespace

void bind_rt(py::module_& m) {
  py::class_<Smc>(m, "SmcContouring",
                  "Seed 000 SMC / ASMC contouring controller (control/smc_contouring.hpp) on a reference path.")
      .def(py::init([](py::handle params, py::handle path) {
             auto p = read_fields<control::SmcParams>(params, "frictionlab.rt.SmcContouring");
             auto q = read_fields<path::PathParams>(path, "frictionlab.rt.SmcContouring.path");
             return Smc{control::SmcContouring(p), q};
           }),
           py::arg("params"), py::arg("path"))
      .def("step", &Smc::step, py::arg("t"), py::arg("q_x"), py::arg("q_y"), py::arg("v_x"), py::arg("v_y"),
           py::arg("period"), py::arg("include_viscous") = true,
           "One period: measured position [m] and velocity [m/s] at time t [s]; returns the status; .force [N].")
      .def("replay", &Smc::replay, py::arg("period"), py::arg("include_viscous") = true,
           "Steps over arrays t, q_x, q_y, v_x, v_y; returns f_c_x, f_c_y [N], S_t, S_n, K_c_t, K_c_n, e_tr, e_nr, "
           "status per sample.")
      .def("reset", [](Smc& w) { w.smc.reset(); w.force.setZero(); })
      .def_property_readonly("force", [](const Smc& w) { return std::make_pair(w.force(0), w.force(1)); }, "f_c [N]")
      .def_property_readonly("state", &Smc::state);

  py::class_<FeedDrive>(m, "FeedDriveController",
                        "Seed 000 Sec. III stack (control/feed_drive_controller.hpp): SMC/ASMC + Eq. 4 + observer.")
      .def(py::init([](py::handle params, py::handle path) {
             auto p = read_fields<control::FeedDriveControllerParams>(params, "frictionlab.rt.FeedDriveController");
             auto q = read_fields<path::PathParams>(path, "frictionlab.rt.FeedDriveController.path");
             return FeedDrive{control::FeedDriveController(p, q)};
           }),
           py::arg("params"), py::arg("path"))
      .def("step", &FeedDrive::step, py::arg("t"), py::arg("q_x"), py::arg("q_y"), py::arg("period"),
           "One period: measured positions q_x, q_y [m] at time t [s]; returns the status; .force [N].")
      .def("replay", &FeedDrive::replay, py::arg("period"),
           "Steps over arrays t [s] (default k * period), q_x, q_y [m]; returns f_x, f_y [N] and the stack's "
           "signals per sample.")
      .def("reset", [](FeedDrive& w) { w.c.reset(); w.force = {0.0, 0.0}; })
      .def_property_readonly("force", [](const FeedDrive& w) { return std::make_pair(w.force[0], w.force[1]); },
                             "f = f_c + f_f + f_d [N]")
      .def_property_readonly("signals", &FeedDrive::signals);

  py::class_<Pd>(m, "PdObserver", "Seed 000 Eq. 2: PD position control + disturbance observer, one axis.")
      .def(py::init([](py::handle params) {
             return Pd{control::PdObserver(read_fields<control::PdObserverParams>(params, "frictionlab.rt.PdObserver"))};
           }),
           py::arg("params"))
      .def("step", &Pd::step, py::arg("q"), py::arg("r"), py::arg("period"), py::kw_only(), py::arg("r_d1") = 0.0,
           py::arg("r_d2") = 0.0,
           "One period: measured position q [m], reference r [m], r_d1 [m/s], r_d2 [m/s^2]; returns the status.")
      .def("replay", &Pd::replay, py::arg("period"),
           "Steps over arrays q [m], r [m], r_d1 [m/s], r_d2 [m/s^2]; returns force, error, velocity, disturbance, "
           "status per sample.")
      .def("reset", [](Pd& w) { w.pd.reset(); w.force = 0.0; })
      .def_property_readonly("force", [](const Pd& w) { return w.force; }, "f [N] of the last step")
      .def_property_readonly("error", [](const Pd& w) { return w.pd.state().error; }, "e = q - r [m]")
      .def_property_readonly("velocity", [](const Pd& w) { return w.pd.state().velocity; }, "backward difference [m/s]")
      .def_property_readonly("disturbance", [](const Pd& w) { return w.pd.observer().disturbance(); }, "d_hat [N]");

  m.def("status_name", [](int s) { return std::string(to_string(static_cast<Status>(s))); }, py::arg("status"));

  py::class_<Observer>(m, "DisturbanceObserver",
                       "Seed 000 Eq. 3 (stable form), sampled exactly under zero-order hold: v_hat [m/s], d_hat [N].")
      .def(py::init([](py::handle params) {
             return Observer{estimate::DisturbanceObserver(
                 read_fields<estimate::DisturbanceObserverParams>(params, "frictionlab.rt.DisturbanceObserver"))};
           }),
           py::arg("params"))
      .def("step", [](Observer& w, double force, double velocity, double period) {
             check_period(period);
             return static_cast<int>(w.o.step(force, velocity, period));
           }, py::arg("force"), py::arg("velocity"), py::arg("period"),
           "One period with the force f [N] that acted over it and the velocity v [m/s]; returns the status.")
      .def("reset", [](Observer& w, double v, double d) { w.o.reset(v, d); }, py::arg("velocity") = 0.0,
           py::arg("disturbance") = 0.0)
      .def("replay", &Observer::replay, py::arg("period"),
           "Steps over arrays force [N] and velocity [m/s]; returns velocity, disturbance, status per sample.")
      .def_property_readonly("velocity", [](const Observer& w) { return w.o.state().velocity; }, "v_hat [m/s]")
      .def_property_readonly("disturbance", [](const Observer& w) { return w.o.state().disturbance; }, "d_hat [N]");

  py::class_<PidObject>(m, "Pid", "PID with feedforward (control/pid.hpp).")
      .def(py::init([](py::handle params) {
             return PidObject{control::Pid(read_fields<control::PidParams>(params, "frictionlab.rt.Pid"))};
           }),
           py::arg("params"))
      .def("step", [](PidObject& w, double error, double feedforward, double period) {
             check_period(period);
             return static_cast<int>(w.pid.step(error, feedforward, period, w.u));
           }, py::arg("error"), py::arg("feedforward"), py::arg("period"))
      .def("reset", [](PidObject& w) { w.pid.reset(); w.u = 0.0; })
      .def("replay", &PidObject::replay, py::arg("period"))
      .def_property_readonly("output", [](const PidObject& w) { return w.u; }, "u of the last step");

  m.def("static_compensation", [](py::handle params, double v_reference, double v_measured) {
          const auto p = read_fields<control::StaticCompensatorParams>(params, "frictionlab.rt.static_compensation");
          return control::static_compensation(p, v_reference, v_measured);
        }, py::arg("params"), py::arg("v_reference"), py::arg("v_measured"),
        "Seed 000 Eq. 4 compensation force [N] for the reference and measured velocities [m/s].");

  bind_compensator<estimate::FrictionKf<estimate::RigidBody, 1>>(m, "_FrictionKf1", "KF estimator, order 1");
  bind_compensator<estimate::FrictionKf<estimate::RigidBody, 2>>(m, "_FrictionKf2", "KF estimator, order 2");
  bind_compensator<estimate::FrictionKf<estimate::RigidBody, 3>>(m, "_FrictionKf3", "KF estimator, order 3");
  m.def("_friction_kf1", &make_kf<1>, py::arg("inertia"), py::arg("damping"), py::arg("params"));
  m.def("_friction_kf2", &make_kf<2>, py::arg("inertia"), py::arg("damping"), py::arg("params"));
  m.def("_friction_kf3", &make_kf<3>, py::arg("inertia"), py::arg("damping"), py::arg("params"));
  bind_compensator<estimate::FrictionKf<estimate::TwoBody, 1>>(m, "_FrictionKfTwoBody1", "KF estimator, gear train, order 1");
  bind_compensator<estimate::FrictionKf<estimate::TwoBody, 2>>(m, "_FrictionKfTwoBody2", "KF estimator, gear train, order 2");
  bind_compensator<estimate::FrictionKf<estimate::TwoBody, 3>>(m, "_FrictionKfTwoBody3", "KF estimator, gear train, order 3");
  m.def("_friction_kf_two_body1", &make_kf_two_body<1>, py::arg("body"), py::arg("params"));
  m.def("_friction_kf_two_body2", &make_kf_two_body<2>, py::arg("body"), py::arg("params"));
  m.def("_friction_kf_two_body3", &make_kf_two_body<3>, py::arg("body"), py::arg("params"));

  using ADahl = estimate::AdaptiveDahl<estimate::RigidBody>;
  bind_compensator<ADahl>(m, "AdaptiveDahl", "Seed 001 adaptive Dahl estimator over a rigid body.");
  m.def("_adaptive_dahl", [](double inertia, double damping, py::handle params) {
    return Compensator<ADahl>{ADahl(rigid_body(inertia, damping),
                                    read_fields<estimate::AdaptiveDahlParams>(params, "frictionlab.rt.AdaptiveDahl"))};
  }, py::arg("inertia"), py::arg("damping"), py::arg("params"));

  bind_compensator<estimate::AdaptiveLuGre>(m, "AdaptiveLuGre", "Seed 001 adaptive LuGre compensator.");
  m.def("_adaptive_lugre", [](py::handle params) {
    return Compensator<estimate::AdaptiveLuGre>{estimate::AdaptiveLuGre(
        read_fields<estimate::AdaptiveLuGreParams>(params, "frictionlab.rt.AdaptiveLuGre"))};
  }, py::arg("params"));

  bind_compensator<control::DahlCompensator>(m, "DahlCompensator", "Dahl model compensator (control/dahl_compensator.hpp).");
  m.def("_dahl_compensator", [](py::handle params) {
    return Compensator<control::DahlCompensator>{control::DahlCompensator(
        read_fields<control::DahlCompensatorParams>(params, "frictionlab.rt.DahlCompensator"))};
  }, py::arg("params"));
}

}  // namespace frictionlab::python
