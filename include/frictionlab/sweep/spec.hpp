// SPDX-License-Identifier: MIT
#pragma once
// A sweep spec: a base scenario, the keys it varies (a grid and random draws), how many noise
// seeds per point, and what to keep. YAML, validated whole before any case runs; every error
// names the file, the line and the key.
//
//   base:                          # a built-in scenario name or a scenario file (relative to the spec) ...
//     scenario: ekbf_rig           #   ... or  study: ekbf-rig  with  case: loaded_1.0Hz_kf2_trial1
//     set: {loop.duration: 2}      # overrides applied to every case (the --set keys)
//   grid:                          # the Cartesian product, first key slowest
//     compensator.type: [none, kf]
//     loop.sensor.noise_std: {from: 1.0e-4, to: 1.0e-2, count: 3, scale: log}   # scale: lin | log
//   random:                        # drawn per grid point and sample
//     plant.inertia: {dist: uniform, low: 0.005, high: 0.006}     # uniform | log-uniform | normal
//     plant.damping: {dist: normal, mean: 0.0067, std: 0.001, low: 0.004, high: 0.009}
//   samples: 4                     # random draws per grid point (needs random:)
//   seeds: 3                       # noise seeds (loop.seed) per draw
//   seed: 1                        # the root seed
//   metrics: [rms_error_rad]       # kept metrics (default: all the kind declares)
//   keep_traces: false             # store every whole case's trace CSV in the database (streamed: sweep.hpp run_case)
//
// Case numbering: index = (point * samples + sample) * seeds + replicate, point the grid point
// in row-major order (the last grid key fastest). A case's noise seed is case_seed(seed, index)
// and its random values depend only on (seed, point, sample): nothing depends on threads,
// ranks or shards.
#include <cstddef>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "frictionlab/scenario/scenario.hpp"

namespace frictionlab::sweep {

struct Axis {
  std::string key;                  // a scenario field path (the --set key)
  std::vector<std::string> values;  // as YAML scalars, in order
  int line = 0;                     // where the key is in the spec (1-based)
};

struct Distribution {
  enum class Kind { uniform, log_uniform, normal };
  Kind kind = Kind::uniform;
  double low = 0, high = 0;   // bounds (all kinds); normal: truncated to [low, high]
  double mean = 0, std = 0;   // normal only
};

struct RandomKey {
  std::string key;
  Distribution dist;
  int line = 0;
};

struct Spec {
  std::string source;                    // the spec file, as given
  std::string text;                      // its text
  std::string base_source;               // the scenario's file path or "scenarios/<name>.yaml"
  std::string base_text;                 // the scenario's YAML, read once
  scenario::ParsedText base_parsed;      // ... and parsed once (each case loads a copy)
  std::string base_label;                // what `base:` named ("ekbf_rig", "study ekbf-rig case ...")
  std::vector<std::string> base_overrides;  // the study case's overrides, then `set:`
  std::vector<Axis> grid;
  std::vector<RandomKey> random;
  int samples = 1;
  int seeds = 1;
  std::uint64_t seed = 1;
  std::vector<std::string> metrics;      // resolved: the kept metric names, in the kind's order
  bool keep_traces = false;
  std::string kind;                      // the base scenario's kind
  bool has_loop_seed = false;            // the kind has loop.seed (seeds > 1 needs it)
  nlohmann::json canonical;              // everything that determines the cases' results
  std::string hash;                      // 16 hex digits of FNV-1a 64 over canonical.dump()

  std::size_t points() const;            // grid points (1 without a grid)
  std::size_t case_count() const { return points() * static_cast<std::size_t>(samples) * static_cast<std::size_t>(seeds); }
  std::vector<std::string> keys() const; // grid keys then random keys
};

// One case: its index, seed and the values of the swept keys.
struct Case {
  std::size_t index = 0;
  std::size_t point = 0;
  std::uint64_t seed = 0;
  std::vector<std::pair<std::string, std::string>> values;  // key -> YAML scalar, in Spec::keys() order
  nlohmann::json values_json() const;                         // {key: number or string}
};

// Reads and validates a spec file. Every error is an InvalidParameter "file:line: key ...";
// nothing runs and nothing is written before it returns.
Spec load_spec(const std::string& path);
// Same from text already in memory (`source` names it; relative scenario paths resolve against
// `dir`).
Spec load_spec_text(const std::string& text, const std::string& source, const std::string& dir);

// Case `index` (< case_count()).
Case make_case(const Spec& spec, std::size_t index);

// The noise seed of case `index`: SplitMix64 of the root seed and the index, below 2^63.
std::uint64_t case_seed(std::uint64_t root, std::size_t index);

// The scenario overrides of a case: the base's, then the swept values, then loop.seed (when the
// kind has it): what `frictionlab run <base> --set ...` takes to reproduce the case.
std::vector<std::string> case_overrides(const Spec& spec, const Case& c);

}  // namespace frictionlab::sweep
