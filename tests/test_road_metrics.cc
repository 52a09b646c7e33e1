// Road-state, road-change and grip-warning metrics (benchmarks/harness/road_metrics.h)
// on synthetic jobs whose answers are known.
#include <gtest/gtest.h>

#include <cmath>

#include "benchmarks/harness/road_metrics.h"

namespace mubench {
namespace {

constexpr double kRate = 100.0;  // samples per second in these jobs

// A job over `n` samples at 100 Hz: truth mu `truth(i)`, true utilisation
// `use(i)` (also the trailing peak), 10 m/s.
JobResult Job(std::size_t n, const std::function<double(std::size_t)>& truth, const std::function<double(std::size_t)>& use) {
  JobResult r;
  r.samples.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    SampleRecord& x = r.samples[i];
    x.t = static_cast<double>(i) / kRate;
    x.status = MuStatus::kLowerBound;
    x.true_mu = truth(i);
    x.utilisation = use(i);
    x.true_use = static_cast<float>(use(i));
    x.speed_mps = 10.0f;
    x.mu_used = 0.3f;
    x.fresh = false;
  }
  return r;
}

void Answer(SampleRecord& x, double mu) {
  x.status = MuStatus::kConverged;
  x.mu = mu;
  x.road_state = static_cast<signed char>(RoadClassIndex(mu));
}

TEST(RoadMetrics, DelayHoldOverAndEstimateOfOneChange) {
  // Wet for 10 s, ice for 10 s; the ice is seen (utilisation 0.9) from 11 s.
  auto job = Job(2000, [](std::size_t i) { return i < 1000 ? 0.6 : 0.05; },
                 [](std::size_t i) { return i < 1100 && i >= 1000 ? 0.3 : 0.9; });
  // The estimator: wet until 11.5 s (hold-over 1.5 s), a change flagged at
  // 11.5 s, ice within 0.05 from 11.8 s.
  for (std::size_t i = 0; i < 2000; ++i) {
    if (i < 1150) Answer(job.samples[i], 0.6);
    else if (i < 1180) job.samples[i].status = MuStatus::kLowerBound;
    else Answer(job.samples[i], 0.07);
  }
  job.samples[1150].road_change = true;
  const RoadMetrics m = ScoreRoad(job);
  EXPECT_EQ(m.changes, 1u);
  EXPECT_EQ(m.observable_changes, 1u);
  EXPECT_EQ(m.long_changes, 1u);
  EXPECT_EQ(m.long_detected, 1u);   // 0.5 s after the onset
  EXPECT_EQ(m.long_estimated, 1u);  // 0.8 s after it
  EXPECT_NEAR(*m.delay_s, 0.5, 1e-9);
  EXPECT_NEAR(*m.delay_m, 5.0, 1e-6);
  EXPECT_NEAR(*m.estimate_s, 0.8, 1e-9);
  EXPECT_NEAR(*m.holdover_s, 1.5, 1e-9);
  EXPECT_EQ(m.false_changes, 0u);
  // Driving counted for false changes: everything but the 5 s after the change.
  EXPECT_NEAR(m.uniform_s, 20.0 - 5.0 - 0.02, 0.02);
  // Road state over the observable samples (10 s to 11 s is not): right on
  // wet (10 s) and on ice from 11.8 s; wrong (wet, then none) from 11 s to 11.8 s.
  EXPECT_EQ(m.state_samples, 1900u);
  EXPECT_EQ(m.state_right, 1000u + 820u);
}

TEST(RoadMetrics, AnEstimatorThatNeverMovesDetectsNothing) {
  auto job = Job(2000, [](std::size_t i) { return i < 1000 ? 0.9 : 0.2; }, [](std::size_t) { return 0.9; });
  for (auto& x : job.samples) Answer(x, 0.9);
  const RoadMetrics m = ScoreRoad(job);
  EXPECT_EQ(m.long_detected, 0u);
  EXPECT_FALSE(m.delay_s);
  EXPECT_NEAR(*m.holdover_s, 9.99, 1e-9);  // held to the end
  EXPECT_NEAR(*m.state_accuracy, 0.5, 1e-12);
}

TEST(RoadMetrics, FalseChangesPerTenMinutes) {
  // A uniform snow road for 60 s with an estimator flapping snow -> ice -> snow once.
  auto job = Job(6000, [](std::size_t) { return 0.2; }, [](std::size_t) { return 0.9; });
  for (std::size_t i = 0; i < 6000; ++i) Answer(job.samples[i], i >= 3000 && i < 3100 ? 0.1 : 0.2);
  const RoadMetrics m = ScoreRoad(job);
  EXPECT_EQ(m.changes, 0u);
  EXPECT_EQ(m.false_changes, 2u);  // into ice and back
  EXPECT_NEAR(*m.false_per_10min, 2 * 600.0 / 59.99, 1e-6);
}

TEST(RoadMetrics, BrierAndStateLeaveOutTruthsNearAClassLimitAndUnobservableSamples) {
  auto job = Job(300, [](std::size_t i) { return i < 100 ? 0.77 : 0.6; }, [](std::size_t i) { return i < 200 ? 0.9 : 0.3; });
  for (auto& x : job.samples) {
    Answer(x, 0.6);
    x.has_p = true;
    x.p = {0.1f, 0.7f, 0.1f, 0.1f};
  }
  const RoadMetrics m = ScoreRoad(job);
  EXPECT_EQ(m.state_samples, 100u);  // 0.77 is near the dry limit; the last 100 are unobservable
  EXPECT_NEAR(*m.state_accuracy, 1.0, 1e-12);
  EXPECT_NEAR(*m.brier, 0.01 + 0.09 + 0.01 + 0.01, 1e-6);
}

TEST(RoadMetrics, GripWarningsAgainstTheTruthsUtilisation) {
  auto job = Job(4, [](std::size_t) { return 0.5; }, [](std::size_t i) { return std::vector<double>{0.9, 0.85, 0.5, 0.7}[i]; });
  job.samples[0].warning = true;   // right
  job.samples[2].warning = true;   // false
  job.samples[3].warning = true;   // neither
  const RoadMetrics m = ScoreRoad(job);
  EXPECT_EQ(m.warnings, 3u);
  EXPECT_NEAR(*m.warn_right_share, 1.0 / 3.0, 1e-12);
  EXPECT_NEAR(*m.warn_false_share, 1.0 / 3.0, 1e-12);
  EXPECT_EQ(m.critical, 2u);
  EXPECT_NEAR(*m.critical_warned_share, 0.5, 1e-12);
  // Without the friction in use (a vehicle-level job) nothing is counted.
  for (auto& x : job.samples) x.mu_used = NAN;
  const RoadMetrics none = ScoreRoad(job);
  EXPECT_EQ(none.warnings, 0u);
  EXPECT_EQ(none.critical, 0u);
  EXPECT_FALSE(none.critical_warned_share);
}

TEST(RoadMetrics, AChangeSeenLateIsNotAlsoAFalseChange) {
  // Wet, then ice from 10 s, seen only from 17 s (a straight first); the
  // estimator detects it at 17.5 s: a delay of 0.5 s and no false change.
  auto job = Job(3000, [](std::size_t i) { return i < 1000 ? 0.6 : 0.05; },
                 [](std::size_t i) { return i >= 1000 && i < 1700 ? 0.1 : 0.9; });
  for (std::size_t i = 0; i < 3000; ++i) Answer(job.samples[i], i < 1750 ? 0.6 : 0.05);
  const RoadMetrics m = ScoreRoad(job);
  EXPECT_NEAR(*m.delay_s, 0.5, 1e-9);
  EXPECT_EQ(m.false_changes, 0u);
}

}  // namespace
}  // namespace mubench
