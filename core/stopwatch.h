#pragma once
// The clocks of the harness's timings (docs/metrics.md, "Timing"): the wall
// clock (steady_clock) and the calling thread's CPU clock
// (CLOCK_THREAD_CPUTIME_ID), which does not advance while the thread waits
// for a core, so a busy machine's preemptions do not count as the code's time.
//
// Reading the thread's CPU clock is a system call (about 1.5 us on a KVM
// guest, 0.1-0.3 us on bare metal), against 20-50 ns for the wall clock. Blocks
// of updates read it twice per block; solves read it only when sampled
// (SolveTimer), so that the clock's own cost stays a few per cent of what it
// times even for an estimator that solves at every sample.
#include <chrono>

namespace mubench {

/// The calling thread's CPU time (ns since it started).
double ThreadCpuNs();
/// The wall clock (ns, steady_clock; an arbitrary origin).
inline double WallNs() { return std::chrono::duration<double, std::nano>(std::chrono::steady_clock::now().time_since_epoch()).count(); }

/// What one thread-CPU clock read costs on this machine (ns, the median of a
/// few reads, measured once per process).
double ThreadCpuClockCostNs();

/// Wall and thread CPU time of one stretch of code, from construction.
class Stopwatch {
 public:
  // The clock's cost is measured (once per process) before the clocks start.
  Stopwatch() : cpu0_((ThreadCpuClockCostNs(), ThreadCpuNs())), wall0_(mubench::WallNs()) {}
  double WallNs() const { return mubench::WallNs() - wall0_; }
  /// Less one clock read's cost (ThreadCpuClockCostNs), the part of the two
  /// reads that falls between them; never negative.
  double CpuNs() const;

 private:
  double cpu0_, wall0_;
};

/// Times one solve (MuEstimate::solve_ns, solve_cpu_ns): always on the wall
/// clock; on the thread's CPU clock when sampled, which is when at least
/// kSolveCpuGap clock costs of wall time passed on this thread since the
/// previous sampled solve ended. The choice is made before the solve starts,
/// so it does not depend on the solve's length: the sampled solves are an
/// unbiased subset. Window estimators (a solve every few hundred samples)
/// have half to all of their solves sampled; one that solves at every sample
/// (exact_incremental, 1-2 us a solve), about one in thirteen.
class SolveTimer {
 public:
  /// `may_sample` false: a stretch that may turn out not to be a solve is
  /// never CPU-timed (the wall clock still runs).
  explicit SolveTimer(bool may_sample = true);
  /// Wall time since construction (ns) and the CPU time (less one clock
  /// read's cost, as Stopwatch), or NaN when this solve was not sampled.
  void Stop(double* wall_ns, double* cpu_ns);

  static constexpr double kSolveCpuGap = 50;

 private:
  double wall0_, cpu0_;
  bool sampled_;
};

}  // namespace mubench
