// SPDX-License-Identifier: MIT
// frictionlab.identify: the Eq. 4 fit of identify/stribeck_fit.hpp (the command line's
// `identify`) on arrays.
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <span>
#include <string>

#include <fmt/format.h>

#include "arrays.hpp"
#include "bindings.hpp"
#include "frictionlab/core/error.hpp"
#include "frictionlab/identify/stribeck_fit.hpp"
#include "yaml_from_python.hpp"

namespace frictionlab::python {
namespace {

namespace py = pybind11;
using identify::FitResult;

const char* reason_name(FitResult::Reason r) {
  switch (r) {
    case FitResult::Reason::kNone: return "identifiable";
    case FitResult::Reason::kTooFewPoints: return "too_few_points";
    case FitResult::Reason::kOnBound: return "on_bound";
    case FitResult::Reason::kSingular: return "singular";
    case FitResult::Reason::kDropNotResolved: return "drop_not_resolved";
    case FitResult::Reason::kUncertain: return "uncertain";
  }
  return "unknown";
}

py::dict fit_dict(const FitResult& f) {
  static constexpr const char* names[5] = {"beta1", "beta2", "beta3", "gamma", "v_o"};
  const double values[5] = {f.set.beta1, f.set.beta2, f.set.beta3, f.set.gamma, f.set.v_o};
  py::dict params, std_error;
  for (int i = 0; i < 5; ++i) {
    params[names[i]] = values[i];
    std_error[names[i]] = f.std_error[static_cast<std::size_t>(i)];
  }
  py::array_t<double> cov = new_array({5, 5});
  for (int r = 0; r < 5; ++r)
    for (int c = 0; c < 5; ++c) cov.mutable_at(r, c) = f.covariance(r, c);
  py::dict d;
  d["params"] = params;
  d["std_error"] = std_error;
  d["covariance"] = cov;
  d["identifiable"] = f.stribeck_identifiable;
  d["reason"] = reason_name(f.reason);
  d["note"] = f.note;
  d["z_stribeck"] = f.z_stribeck;
  d["residual_rms"] = f.residual_rms;
  d["points"] = f.points;
  return d;
}

py::dict fit(py::handle v_in, py::handle f_in, py::handle options, const std::string& source) {
  const DoubleArray v = as_vector(v_in, "v");
  const DoubleArray f = as_vector(f_in, "f");
  if (v.size() != f.size())
    throw InvalidParameter(fmt::format("v and f must have the same length, got {} and {}", v.size(), f.size()));
  const auto opts = read_fields<identify::FitOptions>(options, "frictionlab.identify.fit_stribeck");
  identify::DirectionalFit result;
  std::string yaml, summary;
  {
    py::gil_scoped_release nogil;
    const std::span<const double> vs(v.data(), static_cast<std::size_t>(v.size()));
    const std::span<const double> fs(f.data(), static_cast<std::size_t>(f.size()));
    result = identify::fit_friction(vs, fs, opts, source);
    yaml = identify::yaml_snippet(result, source);
    summary = identify::summary_text(result);
  }
  py::dict d;
  d["positive"] = fit_dict(result.positive);
  d["negative"] = fit_dict(result.negative);
  d["directional"] = result.directional;
  d["yaml"] = yaml;
  d["summary"] = summary;
  return d;
}

}  // namespace

void bind_identify(py::module_& m) {
  m.def("_fit_stribeck", &fit, py::arg("v"), py::arg("f"), py::arg("options"), py::arg("source"));
}

}  // namespace frictionlab::python
