// SPDX-License-Identifier: MIT
#pragma once
// The thread pool of `reproduce` and `sweep`: `jobs` threads take tasks 0, 1, 2, ... in order
// from a shared counter until `count` are taken or `stop()` says so. Each task runs on one
// thread; what it writes is its own business (give each task its own slot).
#include <cstddef>
#include <functional>

namespace frictionlab::study {

// Starts the threads and returns at once. join() waits for every task; the destructor cancels
// the tasks not started yet and waits for the running ones (so leaving a scope by an exception
// does not wait for the whole list). A task that throws ends the program (std::terminate):
// tasks catch their own errors.
class TaskPool {
 public:
  TaskPool(std::size_t count, int jobs, std::function<void(std::size_t)> task, std::function<bool()> stop = {});
  ~TaskPool();
  TaskPool(const TaskPool&) = delete;
  TaskPool& operator=(const TaskPool&) = delete;
  void cancel();  // no task starts after this (running ones finish)
  void join();

 private:
  struct Impl;
  Impl* impl_;
};

}  // namespace frictionlab::study
