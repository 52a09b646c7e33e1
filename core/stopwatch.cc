#include "core/stopwatch.h"

#include <time.h>

#include <algorithm>
#include <array>
#include <cmath>

namespace mubench {

double ThreadCpuNs() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) * 1e9 + static_cast<double>(ts.tv_nsec);
}

double ThreadCpuClockCostNs() {
  static const double cost = [] {
    std::array<double, 9> t{};
    for (double& x : t) {
      const double w0 = WallNs();
      for (int k = 0; k < 8; ++k) ThreadCpuNs();
      x = (WallNs() - w0) / 8;
    }
    std::nth_element(t.begin(), t.begin() + 4, t.end());
    return t[4];
  }();
  return cost;
}

double Stopwatch::CpuNs() const { return std::max(0.0, ThreadCpuNs() - cpu0_ - ThreadCpuClockCostNs()); }

namespace {
// Per thread: the wall time before which no solve is CPU-timed.
thread_local double next_sampled_wall = 0;
}  // namespace

SolveTimer::SolveTimer(bool may_sample) : wall0_(mubench::WallNs()), cpu0_(NAN), sampled_(may_sample && wall0_ >= next_sampled_wall) {
  if (sampled_) {
    ThreadCpuClockCostNs();  // measured once, before the clocks start
    cpu0_ = ThreadCpuNs();
    wall0_ = mubench::WallNs();  // the wall time leaves the CPU clock's read out
  }
}

void SolveTimer::Stop(double* wall_ns, double* cpu_ns) {
  const double wall1 = mubench::WallNs();
  *wall_ns = wall1 - wall0_;
  if (!sampled_) {
    *cpu_ns = NAN;
    return;
  }
  *cpu_ns = std::max(0.0, ThreadCpuNs() - cpu0_ - ThreadCpuClockCostNs());
  next_sampled_wall = mubench::WallNs() + kSolveCpuGap * ThreadCpuClockCostNs();
}

}  // namespace mubench
