#include "core/deadline_runner.hpp"

#include <gtest/gtest.h>

#include <stdexcept>

namespace cavopt {
namespace {

using Clock = std::chrono::steady_clock;
using std::chrono::milliseconds;

TEST(DeadlineRunner, WorkDoneInTimeIsUsed) {
  DeadlineRunner runner;
  const DeadlineRun<int> r =
      runner.Run(Clock::now() + std::chrono::seconds(60), [](std::stop_token) { return 42; });
  EXPECT_TRUE(r.in_time);
  EXPECT_EQ(r.value, 42);
  EXPECT_LT(r.waited_seconds, 60.0);  // did not wait for the deadline
  EXPECT_GE(r.stopped_seconds, r.waited_seconds);
}

// Work that runs until asked to stop: the caller stops waiting at the
// deadline, asks it to stop, and gets its (late) result once it has ended.
TEST(DeadlineRunner, WorkStillRunningAtTheDeadlineIsStoppedAndMarkedLate) {
  DeadlineRunner runner;
  bool asked = false;
  const DeadlineRun<int> r =
      runner.Run(Clock::now() + milliseconds(20), [&](std::stop_token stop) {
        while (!stop.stop_requested()) std::this_thread::sleep_for(milliseconds(1));
        asked = true;
        return 7;
      });
  EXPECT_FALSE(r.in_time);
  EXPECT_TRUE(asked);
  EXPECT_EQ(r.value, 7);
  EXPECT_GE(r.waited_seconds, 0.02);
}

// Work that ignores the request: the caller's wait still ends at the
// deadline; only reclaiming the thread waits for the work.
TEST(DeadlineRunner, TheWaitEndsAtTheDeadlineEvenIfTheWorkIgnoresTheStop) {
  DeadlineRunner runner;
  const DeadlineRun<int> r = runner.Run(Clock::now() + milliseconds(10), [](std::stop_token) {
    std::this_thread::sleep_for(milliseconds(300));
    return 1;
  });
  EXPECT_FALSE(r.in_time);
  EXPECT_GE(r.stopped_seconds, 0.3);
  EXPECT_LT(r.waited_seconds, 0.2);  // 10 ms, with room for a loaded machine
  EXPECT_EQ(r.value, 1);
}

TEST(DeadlineRunner, AnExceptionOfTheWorkReachesTheCaller) {
  DeadlineRunner runner;
  EXPECT_THROW(runner.Run(Clock::now() + std::chrono::seconds(60),
                             [](std::stop_token) -> int { throw std::runtime_error("boom"); }),
               std::runtime_error);
}

// The same worker thread serves every run, also after a late one and an
// exception, and it is not the caller's.
TEST(DeadlineRunner, OneThreadServesEveryRun) {
  DeadlineRunner runner;
  const auto far = [] { return Clock::now() + std::chrono::seconds(60); };
  const auto id = [](std::stop_token) { return std::this_thread::get_id(); };
  const std::thread::id first = runner.Run(far(), id).value;
  EXPECT_NE(first, std::this_thread::get_id());
  const auto late = runner.Run(Clock::now() + milliseconds(5), [](std::stop_token stop) {
    while (!stop.stop_requested()) std::this_thread::sleep_for(milliseconds(1));
    return std::this_thread::get_id();
  });
  EXPECT_FALSE(late.in_time);
  EXPECT_EQ(late.value, first);
  EXPECT_ANY_THROW(runner.Run(far(), [](std::stop_token) -> int { throw 1; }));
  for (int i = 0; i < 3; ++i) EXPECT_EQ(runner.Run(far(), id).value, first);
}

}  // namespace
}  // namespace cavopt
