#include "kkt/worker_threads.hpp"

#include <chrono>

namespace cavopt::kkt {

namespace {
inline void CpuRelax() {
#if defined(__x86_64__) || defined(__i386__)
  __builtin_ia32_pause();
#endif
}
}  // namespace

WorkerThreads::WorkerThreads(int helpers, double spin_seconds) : spin_seconds_(spin_seconds) {
  threads_.reserve(helpers > 0 ? helpers : 0);
  for (int i = 0; i < helpers; ++i) threads_.emplace_back([this, i] { Loop(i + 1); });
}

WorkerThreads::~WorkerThreads() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
  }
  start_.notify_all();
  for (std::thread& t : threads_) t.join();
}

void WorkerThreads::Loop(int index) {
  using Clock = std::chrono::steady_clock;
  long long seen = 0;
  for (;;) {
    // Spin a while for the next task, then sleep until one comes.
    const auto until = Clock::now() + std::chrono::duration<double>(spin_seconds_);
    for (int i = 0; generation_.load(std::memory_order_acquire) == seen && !stop_; ++i) {
      CpuRelax();
      if ((i & 255) != 255) continue;
      if (Clock::now() > until) break;
      std::this_thread::yield();  // a core shared with other threads: let them run
    }
    if (generation_.load(std::memory_order_acquire) == seen) {
      std::unique_lock<std::mutex> lock(mutex_);
      start_.wait(lock, [&] { return stop_ || generation_.load() != seen; });
    }
    if (stop_) return;
    seen = generation_.load(std::memory_order_acquire);
    try {
      (*task_)(index);
    } catch (...) {
      std::lock_guard<std::mutex> lock(mutex_);
      if (!error_) error_ = std::current_exception();
    }
    running_.fetch_sub(1, std::memory_order_acq_rel);
  }
}

void WorkerThreads::Run(const std::function<void(int)>& task) {
  if (threads_.empty()) {
    task(0);
    return;
  }
  {
    std::lock_guard<std::mutex> lock(mutex_);
    task_ = &task;
    error_ = nullptr;
    running_.store(static_cast<int>(threads_.size()), std::memory_order_relaxed);
    generation_.fetch_add(1, std::memory_order_acq_rel);
  }
  start_.notify_all();
  std::exception_ptr mine;
  try {
    task(0);
  } catch (...) {
    mine = std::current_exception();
  }
  for (int i = 0; running_.load(std::memory_order_acquire) > 0; ++i) {
    CpuRelax();
    if ((i & 255) == 255) std::this_thread::yield();  // more threads than free cores
  }
  if (mine) std::rethrow_exception(mine);
  std::lock_guard<std::mutex> lock(mutex_);
  if (error_) std::rethrow_exception(error_);
}

}  // namespace cavopt::kkt
