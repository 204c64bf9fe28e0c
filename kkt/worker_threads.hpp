// A few persistent threads that run one task each, together with the
// caller, and return when all are done: the factorization's subtrees are
// ~1 ms of work each, so a thread started per factorization, or woken from
// sleep (tens of microseconds on a virtual machine), would cost a
// noticeable share of it. So a helper spins a while after each task before
// it sleeps (`spin_seconds`; the next factorization of an Ipopt iteration
// comes a few milliseconds later), and the caller spins while the helpers
// finish. Owned by its user (no pool outlives it).
#pragma once

#include <atomic>
#include <condition_variable>
#include <exception>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace cavopt::kkt {

class WorkerThreads {
 public:
  /// `helpers` threads besides the caller (0: Run calls task(0) only).
  explicit WorkerThreads(int helpers, double spin_seconds = 2e-3);
  ~WorkerThreads();
  WorkerThreads(const WorkerThreads&) = delete;
  WorkerThreads& operator=(const WorkerThreads&) = delete;

  /// task(0) on the calling thread, task(1..helpers) on the helpers; returns
  /// when every call has returned, rethrowing the first exception one threw.
  void Run(const std::function<void(int)>& task);
  int Helpers() const { return static_cast<int>(threads_.size()); }

 private:
  void Loop(int index);
  const double spin_seconds_;
  std::mutex mutex_;
  std::condition_variable start_;
  const std::function<void(int)>* task_ = nullptr;
  std::atomic<long long> generation_{0};
  std::atomic<int> running_{0};
  std::atomic<bool> stop_{false};
  std::exception_ptr error_;  // guarded by mutex_
  std::vector<std::thread> threads_;
};

}  // namespace cavopt::kkt
