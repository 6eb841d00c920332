// SPDX-License-Identifier: MIT
#pragma once
// Counts heap allocations made by the current thread while a guard is alive.
//
//   { AllocationGuard g; controller.step(...); EXPECT_EQ(g.count(), 0); }
//
// Global operator new is replaced in alloc_guard.cpp for every test executable, so any
// allocation inside a real-time call is seen, whether from our code, Eigen or the standard
// library. (With EIGEN_RUNTIME_NO_MALLOC defined, Eigen also asserts on its own.)
#include <cstddef>

namespace frictionlab::test {

class AllocationGuard {
 public:
  AllocationGuard() noexcept;
  ~AllocationGuard();
  AllocationGuard(const AllocationGuard&) = delete;
  AllocationGuard& operator=(const AllocationGuard&) = delete;
  std::size_t count() const noexcept;

 private:
  std::size_t start_;
};

// Total allocations by this thread since it started.
std::size_t thread_allocations() noexcept;

}  // namespace frictionlab::test
