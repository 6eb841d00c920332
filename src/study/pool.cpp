// SPDX-License-Identifier: MIT
#include "frictionlab/study/pool.hpp"

#include <algorithm>
#include <atomic>
#include <thread>
#include <vector>

namespace frictionlab::study {

struct TaskPool::Impl {
  std::size_t count;
  std::function<void(std::size_t)> task;
  std::function<bool()> stop;
  std::atomic<std::size_t> next{0};
  std::vector<std::thread> threads;
};

TaskPool::TaskPool(std::size_t count, int jobs, std::function<void(std::size_t)> task, std::function<bool()> stop)
    : impl_(new Impl{count, std::move(task), std::move(stop), {}, {}}) {
  const std::size_t n = std::min(static_cast<std::size_t>(std::max(jobs, 1)), std::max<std::size_t>(count, 1));
  try {
    for (std::size_t t = 0; t < n; ++t)
      impl_->threads.emplace_back([impl = impl_] {
        for (std::size_t i = impl->next++; i < impl->count; i = impl->next++) {
          if (impl->stop && impl->stop()) break;
          impl->task(i);
        }
      });
  } catch (...) {
    join();
    delete impl_;
    throw;
  }
}

void TaskPool::cancel() { impl_->next = impl_->count; }

void TaskPool::join() {
  for (auto& t : impl_->threads)
    if (t.joinable()) t.join();
}

TaskPool::~TaskPool() {
  cancel();
  join();
  delete impl_;
}

}  // namespace frictionlab::study
