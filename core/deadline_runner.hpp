// Runs work that can be asked to stop on a thread of its own and waits for it
// only until a deadline: the guidance loop's hard re-solve budget. A check
// made between Ipopt iterations cannot keep a deadline (one iteration's
// inertia correction alone overran a 1 s budget by 0.33 s); a caller that
// stops waiting can.
//
//   DeadlineRunner runner;                      // one thread, reused
//   DeadlineRun<CaseResult> r = runner.Run(deadline, [&](std::stop_token stop) {
//     options.ipopt.stop = stop;
//     return SolveCase(options, params, nodes, &seed);
//   });
//   if (!r.in_time) ...  // the result came too late to be used
#pragma once

#include <chrono>
#include <condition_variable>
#include <exception>
#include <functional>
#include <future>
#include <memory>
#include <mutex>
#include <stop_token>
#include <thread>
#include <type_traits>
#include <utility>

namespace cavopt {

template <class T>
struct DeadlineRun {
  T value;                       // the work's result, also when it came too late
  bool in_time = false;          // it was ready by the deadline
  double waited_seconds = 0.0;   // until the result or the deadline: what the caller waited
  double stopped_seconds = 0.0;  // until the work had ended (>= waited_seconds)
};

/// One worker thread, kept for the runner's lifetime, so that a flight's ~70
/// re-solves reuse one thread (its BLAS buffers, its heap arena) rather than
/// start one each.
class DeadlineRunner {
 public:
  DeadlineRunner() : thread_([this](std::stop_token st) { Loop(st); }) {}
  DeadlineRunner(const DeadlineRunner&) = delete;
  DeadlineRunner& operator=(const DeadlineRunner&) = delete;
  ~DeadlineRunner() = default;  // the jthread asks the loop to end and joins it

  /// Runs work(stop_token) on the worker thread and waits until it returns
  /// or the deadline passes (one caller at a time). At the deadline a stop is requested and the
  /// call waits for the work to end (it never outlives the call), but the
  /// result is marked late. An exception thrown by the work is rethrown here.
  template <class F>
  auto Run(std::chrono::steady_clock::time_point deadline, F&& work)
      -> DeadlineRun<std::invoke_result_t<F&, std::stop_token>> {
    using T = std::invoke_result_t<F&, std::stop_token>;
    using Clock = std::chrono::steady_clock;
    const Clock::time_point start = Clock::now();
    std::stop_source stop;
    // Shared with the job: the worker may still be inside set_value when
    // this call, woken by it, returns.
    auto promise = std::make_shared<std::promise<T>>();
    std::future<T> future = promise->get_future();
    Post([promise, &work, token = stop.get_token()] {
      try {
        promise->set_value(work(token));
      } catch (...) {
        promise->set_exception(std::current_exception());
      }
    });
    DeadlineRun<T> run{};
    run.in_time = future.wait_until(deadline) == std::future_status::ready;
    run.waited_seconds = std::chrono::duration<double>(Clock::now() - start).count();
    if (!run.in_time) {
      stop.request_stop();
      future.wait();
    }
    run.stopped_seconds = std::chrono::duration<double>(Clock::now() - start).count();
    run.value = future.get();
    return run;
  }

 private:
  void Post(std::function<void()> job) {
    {
      std::lock_guard lock(mutex_);
      job_ = std::move(job);
    }
    wake_.notify_one();
  }
  void Loop(std::stop_token st) {
    std::unique_lock lock(mutex_);
    while (wake_.wait(lock, st, [this] { return static_cast<bool>(job_); })) {
      std::function<void()> job = std::exchange(job_, nullptr);
      lock.unlock();
      job();
      job = nullptr;  // its captures are released outside the lock
      lock.lock();
    }
  }

  std::mutex mutex_;
  std::condition_variable_any wake_;
  std::function<void()> job_;
  std::jthread thread_;  // last: it starts once the members above exist
};

}  // namespace cavopt
