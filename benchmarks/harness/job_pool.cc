#include "benchmarks/harness/job_pool.h"

#include <algorithm>
#include <atomic>
#include <condition_variable>
#include <exception>
#include <mutex>
#include <string>
#include <thread>
#include <vector>


namespace mubench {

void ParallelFor(std::size_t count, int threads, const std::function<void(std::size_t)>& fn, std::size_t lookahead) {
  std::atomic<std::size_t> next{0};
  std::atomic<bool> failed{false};
  std::mutex mu;
  std::condition_variable cv;
  std::exception_ptr error;
  std::vector<char> finished(count, 0);
  std::size_t low = 0;  // every index below it has finished
  auto work = [&] {
    for (std::size_t i; !failed && (i = next++) < count;) {
      if (lookahead > 0) {
        // Start no further than `lookahead` past the oldest unfinished index,
        // so that whoever consumes the results in order holds few of them.
        // The oldest unfinished one has started (indices start in order), so this ends.
        std::unique_lock<std::mutex> lock(mu);
        cv.wait(lock, [&] { return failed || i < low + lookahead; });
        if (failed) break;
      }
      try {
        fn(i);
      } catch (...) {
        std::lock_guard<std::mutex> lock(mu);
        if (!failed.exchange(true)) error = std::current_exception();
      }
      {
        std::lock_guard<std::mutex> lock(mu);
        finished[i] = 1;
        while (low < count && finished[low]) ++low;
      }
      cv.notify_all();
    }
  };
  const int n = static_cast<int>(std::min<std::size_t>(static_cast<std::size_t>(std::max(threads, 1)), std::max<std::size_t>(count, 1)));
  if (n == 1) {
    work();
  } else {
    std::vector<std::thread> pool;
    for (int t = 0; t < n; ++t) pool.emplace_back(work);
    for (auto& t : pool) t.join();
  }
  if (failed) std::rethrow_exception(error);
}

}  // namespace mubench
