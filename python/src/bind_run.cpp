// SPDX-License-Identifier: MIT
// run, load, describe, list, reproduce: the command line's verbs.
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "arrays.hpp"
#include "bindings.hpp"
#include "frictionlab/scenario/scenario.hpp"
#include "frictionlab/study/study.hpp"

namespace frictionlab::python {
namespace {

namespace py = pybind11;

// A finished run, heap-owned and shared: the result object and every trace array (through its
// capsule) hold it, so the arrays stay valid after the result is deleted.
struct Run {
  scenario::Scenario scenario;
  scenario::Outcome outcome;
  std::string record;  // run_record, dumped (summary.json without "version")
};

struct RunHandle {
  std::shared_ptr<const Run> run;
};

struct ScenarioHandle {
  std::shared_ptr<const scenario::Scenario> scenario;
};

std::shared_ptr<const Run> execute(std::shared_ptr<const scenario::Scenario> s, bool keep_trace) {
  auto r = std::make_shared<Run>();
  {
    py::gil_scoped_release nogil;
    r->scenario = *s;
    scenario::RunOptions o;
    o.keep_trace = keep_trace;
    r->outcome = scenario::run(r->scenario, o);
    r->record = scenario::run_record(r->scenario, r->outcome).dump();
  }
  return r;
}

std::shared_ptr<const scenario::Scenario> load(const std::string& what, const std::vector<std::string>& sets) {
  py::gil_scoped_release nogil;
  return std::make_shared<const scenario::Scenario>(scenario::load(what, sets));
}

py::dict trace_dict(const std::shared_ptr<const Run>& r) {
  const py::capsule owner = owner_capsule<Run>(r);
  const auto& rec = r->outcome.trace;
  py::dict d;
  for (std::size_t i = 0; i < rec.columns(); ++i)
    d[py::str(rec.names()[i])] = readonly_view(rec.column(static_cast<int>(i)), owner);
  return d;
}

}  // namespace

void bind_run(py::module_& m) {
  py::class_<ScenarioHandle>(m, "Scenario", "A loaded, validated scenario (frictionlab.load).")
      .def_property_readonly("source", [](const ScenarioHandle& h) { return h.scenario->source; },
                             "file path, or scenarios/<name>.yaml for a built-in")
      .def_property_readonly("kind", [](const ScenarioHandle& h) { return h.scenario->kind; })
      .def_property_readonly("overrides", [](const ScenarioHandle& h) { return h.scenario->overrides; },
                             "the --set overrides applied, in order")
      .def_property_readonly("parameters",
                             [](const ScenarioHandle& h) { return json_to_python(h.scenario->parameters.dump()); },
                             "every parameter the run will use (defaults filled in), as a dict")
      .def_property_readonly("metric_names",
                             [](const ScenarioHandle& h) {
                               std::vector<std::string> names;
                               for (const auto& mm : h.scenario->metrics) names.emplace_back(mm.name);
                               return names;
                             })
      .def("_run", [](const ScenarioHandle& h, bool keep_trace) { return RunHandle{execute(h.scenario, keep_trace)}; },
           py::arg("keep_trace") = true);

  py::class_<RunHandle>(m, "_Run")
      .def_property_readonly("ok", [](const RunHandle& h) { return h.run->outcome.run.ok; })
      .def_property_readonly("message", [](const RunHandle& h) { return h.run->outcome.run.message; })
      .def_property_readonly("failure_time", [](const RunHandle& h) { return h.run->outcome.run.failure_time; })
      .def_property_readonly("samples", [](const RunHandle& h) { return h.run->outcome.run.samples; })
      .def_property_readonly("metrics",
                             [](const RunHandle& h) {
                               py::dict d;
                               for (const auto& e : h.run->outcome.metrics.entries())
                                 d[py::str(std::string(e.metric.name))] = e.value;
                               return d;
                             })
      .def_property_readonly("metric_units",
                             [](const RunHandle& h) {
                               py::dict d;
                               for (const auto& mm : h.run->scenario.metrics)
                                 d[py::str(std::string(mm.name))] = std::string(mm.unit);
                               return d;
                             })
      .def_property_readonly("record", [](const RunHandle& h) { return json_to_python(h.run->record); })
      .def_property_readonly("trace", [](const RunHandle& h) { return trace_dict(h.run); })
      .def_property_readonly("units",
                             [](const RunHandle& h) {
                               py::dict d;
                               const auto& rec = h.run->outcome.trace;
                               for (std::size_t i = 0; i < rec.columns(); ++i)
                                 d[py::str(rec.names()[i])] = rec.units()[i];
                               return d;
                             })
      .def("write_csv", [](const RunHandle& h, const std::string& path) { h.run->outcome.trace.write_csv(path); },
           py::arg("path"), "the trace as the command line's trace.csv");

  m.def("_load", [](const std::string& what, const std::vector<std::string>& sets) { return ScenarioHandle{load(what, sets)}; },
        py::arg("scenario"), py::arg("overrides"));
  m.def("describe", &scenario::describe_kind, py::arg("kind"),
        "Every field of a scenario kind: default, unit, allowed values, meaning (as `frictionlab describe`).");
  m.def("_builtin_scenarios", &scenario::builtin_scenarios);
  m.def("_kinds", &scenario::kinds);
  m.def("_studies", [] {
    std::vector<std::pair<std::string, std::string>> out;
    for (const auto& s : study::studies()) out.emplace_back(s.name, s.summary);
    return out;
  });
  m.def(
      "_reproduce",
      [](const std::vector<std::string>& names, bool quick, int jobs, const std::vector<std::string>& sets,
         const std::string& out, bool traces, bool quiet) {
        study::Options o;
        o.out = out;
        o.quick = quick;
        o.jobs = jobs;
        o.overrides = sets;
        o.traces = traces;
        o.quiet = quiet;
        py::gil_scoped_release nogil;
        return study::reproduce(names, o);
      },
      py::arg("studies"), py::arg("quick"), py::arg("jobs"), py::arg("overrides"), py::arg("out"), py::arg("traces"),
      py::arg("quiet"));
}

}  // namespace frictionlab::python
