// The harness's worker pool: every index once, the first exception rethrown
// as it was, and the lookahead bound on how far ahead a job may start.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <mutex>
#include <stdexcept>
#include <vector>

#include "benchmarks/harness/job_pool.h"

namespace mubench {
namespace {

TEST(JobPool, RunsEveryIndexOnce) {
  std::vector<std::atomic<int>> seen(1000);
  ParallelFor(seen.size(), 4, [&](std::size_t i) { ++seen[i]; });
  for (const auto& s : seen) EXPECT_EQ(s.load(), 1);
  std::atomic<int> none{0};
  ParallelFor(0, 2, [&](std::size_t) { ++none; });
  EXPECT_EQ(none.load(), 0);
}

TEST(JobPool, RethrowsTheFirstExceptionAsItWas) {
  EXPECT_THROW(ParallelFor(50, 2, [](std::size_t i) {
                 if (i == 7) throw std::runtime_error("seven");
               }),
               std::runtime_error);
  EXPECT_THROW(ParallelFor(5, 2, [](std::size_t i) {
                 if (i == 3) throw 42;  // not a std::exception: still carried, not std::terminate
               }),
               int);
}

TEST(JobPool, NoJobStartsMoreThanTheLookaheadPastTheOldestUnfinished) {
  // Job 0 holds until the others have had every chance to run ahead (all of
  // them allowed have started, or a second has passed); with lookahead 3 no
  // index beyond 2 may have started meanwhile.
  std::mutex mu;
  std::condition_variable cv;
  std::vector<int> started;
  bool beyond = false;
  ParallelFor(
      20, 3,
      [&](std::size_t i) {
        std::unique_lock<std::mutex> lock(mu);
        started.push_back(static_cast<int>(i));
        cv.notify_all();
        if (i == 0) {
          cv.wait_for(lock, std::chrono::seconds(1), [&] { return started.size() >= 3; });
          cv.wait_for(lock, std::chrono::milliseconds(50));  // a moment for anyone wrongly ahead
          for (int s : started) beyond = beyond || s > 2;
        }
      },
      3);
  EXPECT_FALSE(beyond);
  EXPECT_EQ(started.size(), 20u);
}

}  // namespace
}  // namespace mubench
