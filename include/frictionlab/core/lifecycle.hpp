// SPDX-License-Identifier: MIT
#pragma once
// The lifecycle every stateful real-time class shares (the contract behind each model's
// `static_assert`):
//
//   T obj(params);          configure: validates the parameters, may allocate and throw
//   obj.reset();            back to the initial state (noexcept)
//   obj.state();            the state worth logging, a plain struct (noexcept)
//   obj.step(..., period);  one period: noexcept, allocation-free, no clock; returns a Status
//
// The step's inputs differ from class to class, so `step` is part of the concepts of each role
// (plant/plant.hpp, estimate/sample.hpp, control/sampled_controller.hpp).
//
// The period rule. `period` is the time T [s] the step covers, passed in every call because a
// real servo thread's period jitters. A step's cost never depends on T growing or shrinking by a
// small amount: a period within a relative 1e-3 of the last one (1 µs at 1 kHz) costs at most a
// few times a steady step. Most classes use T only in closed-form expressions (cost independent
// of T); the discrete Kalman filters cache an exact discretisation and correct it to second order
// inside that band (estimate/linear_filter.hpp). Each header says which applies ("Period: ...");
// tests/test_estimate_kalman.cpp (PeriodRule.*) and the `/jitter` benchmarks check it.
#include <concepts>

namespace frictionlab {

template <class T>
concept Stateful = requires(T& t, const T& c) {
  { t.reset() } noexcept;
  { c.state() } noexcept;
};

}  // namespace frictionlab
