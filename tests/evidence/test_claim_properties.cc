// Claims that respect their own evidence (docs/estimators.md, "Claims and
// their evidence"), checked on every job of the paper, quick, roads,
// tires-quick and families suites: every answer of every estimator the
// registry creates, on every force source and wheel the suite runs.
//
//  - a converged mu is finite, lies inside its own interval, and that
//    interval is at most kMaxConvergedWidth wide;
//  - every answer with a claim names its evidence span, first <= last <= now;
//  - a converged mu is never below the model-free bound of its span
//    (recomputed here by brute force over the span, every 64th sample);
//  - for the car (quick's datasets on all four wheels): at no sample do all
//    four wheels' claims lie wholly below sqrt(ax^2 + ay^2) / g less
//    kCarBoundMargin.
#include <algorithm>
#include <array>
#include <atomic>
#include <cstdlib>
#include <cmath>
#include <map>
#include <mutex>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <gtest/gtest.h>

#include "benchmarks/harness/job_pool.h"
#include "benchmarks/harness/metrics.h"
#include "benchmarks/harness/runner.h"
#include "benchmarks/harness/suite.h"
#include "core/force_source.h"
#include "core/friction_range.h"
#include "core/sensor_sample.h"
#include "estimators/claim_guard.h"
#include "estimators/filter_mu.h"
#include "estimators/observers/observer_registry.h"
#include "estimators/registry.h"

namespace mubench {
namespace {

struct Breaks {
  std::size_t answers = 0, converged = 0;
  std::size_t not_finite = 0, outside = 0, too_wide = 0, no_span = 0, bad_span = 0;
  std::size_t bound_checked = 0, below_bound = 0;
  std::string first;  ///< the first break, in words
  /// Per row (estimator on force source): samples answered, converged, and
  /// converged more than kWrongClaimError off the truth (printed, not asserted).
  std::map<std::string, std::array<std::size_t, 3>> rows;
  void Add(const Breaks& o) {
    answers += o.answers;
    converged += o.converged;
    not_finite += o.not_finite;
    outside += o.outside;
    too_wide += o.too_wide;
    no_span += o.no_span;
    bad_span += o.bad_span;
    bound_checked += o.bound_checked;
    below_bound += o.below_bound;
    if (first.empty()) first = o.first;
    for (const auto& [k, v] : o.rows)
      for (std::size_t i = 0; i < 3; ++i) rows[k][i] += v[i];
  }
  std::size_t total() const { return not_finite + outside + too_wide + no_span + bad_span + below_bound; }
};

// The model-free bound over samples [j0, i] by brute force: the largest use
// less NoiseMaxQuantile(n) times the largest noise. The noise of a sample is
// the source's variance and the spread of the use's second differences so
// far, written out here again (not EvidenceBound's code).
struct Evidence {
  std::vector<double> t, use, sigma;
};

Evidence EvidenceOf(const std::vector<TireSample>& in) {
  Evidence ev;
  double u1 = 0, u2 = 0, mean_abs = 0, sd = 0;
  std::size_t taken = 0, diffs = 0;
  for (const TireSample& s : in) {
    if (s.discontinuity) taken = diffs = 0, mean_abs = sd = u1 = u2 = 0;
    double use = NAN, sigma = NAN;
    if (s.fz_n > 0 && std::isfinite(s.fz_n) && std::isfinite(s.fy_n) && std::isfinite(s.t_s) && std::isfinite(s.alpha_rad) && std::isfinite(s.fx_n)) {
      const double fx = s.fx_n, f = std::hypot(fx, s.fy_n);
      use = f / s.fz_n;
      if (!(use <= kMuMax) || (taken > 0 && !ev.t.empty() && s.t_s < ev.t.back())) use = NAN;
      if (std::isfinite(use)) {
        double var = 0;
        if (std::isfinite(s.var_fy_n2)) var += s.var_fy_n2 * (f > 0 ? s.fy_n * s.fy_n / (f * f) : 1.0);
        if (std::isfinite(s.var_fz_n2)) var += use * use * s.var_fz_n2;
        sigma = std::sqrt(var / (s.fz_n * s.fz_n) + sd * sd);
        if (taken > 1) {
          diffs = std::min<std::size_t>(diffs + 1, 200);
          mean_abs += (std::abs(use - 2 * u1 + u2) - mean_abs) / static_cast<double>(diffs);
          sd = mean_abs * std::sqrt(M_PI / 12.0);
        }
        u2 = u1;
        u1 = use;
        ++taken;
      }
    }
    ev.t.push_back(s.t_s);
    ev.use.push_back(use);
    ev.sigma.push_back(sigma);
  }
  return ev;
}

double BruteBound(const Evidence& ev, const std::vector<TireSample>& in, std::size_t i, double from) {
  double max_use = 0, max_sigma = 0;
  std::size_t n = 0;
  for (std::size_t j = i + 1; j-- > 0 && n < EvidenceBound::kCapacity;) {
    if (!(ev.t[j] >= from)) break;
    if (std::isfinite(ev.use[j])) {
      max_use = std::max(max_use, ev.use[j]);
      max_sigma = std::max(max_sigma, ev.sigma[j]);
      ++n;
    }
    if (in[j].discontinuity) break;
  }
  return n ? std::max(0.0, max_use - NoiseMaxQuantile(n) * max_sigma) : 0.0;
}

void Check(const MuEstimate& e, double now, const std::string& job, std::size_t i, Breaks& b) {
  ++b.answers;
  auto note = [&](const std::string& what) {
    if (b.first.empty()) b.first = fmt::format("{} sample {}: {}", job, i, what);
  };
  const bool claims = e.status == MuStatus::kConverged || e.status == MuStatus::kLowerBound;
  if (claims && (!e.evidence_from_s || !e.evidence_to_s)) ++b.no_span, note("no evidence span");
  if (claims && e.evidence_from_s && e.evidence_to_s &&
      !(*e.evidence_from_s <= *e.evidence_to_s + 1e-9 && *e.evidence_to_s <= now + 1e-9))
    ++b.bad_span, note(fmt::format("span [{}, {}] at t {}", *e.evidence_from_s, *e.evidence_to_s, now));
  if (e.status != MuStatus::kConverged) return;
  ++b.converged;
  if (!e.mu || !std::isfinite(*e.mu) || !e.mu_lower || !e.mu_upper) return void(++b.not_finite), note("converged without mu and interval");
  if (!(*e.mu_lower <= *e.mu + 1e-12 && *e.mu <= *e.mu_upper + 1e-12))
    ++b.outside, note(fmt::format("mu {} outside [{}, {}]", *e.mu, *e.mu_lower, *e.mu_upper));
  if (*e.mu_upper - *e.mu_lower > kMaxConvergedWidth + 1e-12)
    ++b.too_wide, note(fmt::format("converged interval [{}, {}]", *e.mu_lower, *e.mu_upper));
}

// One tire-level job: every answer checked, the bound every 64th sample.
Breaks RunTireJob(const std::string& name, const OptionMap& options, const std::vector<TireSample>& in, const std::string& job,
                  std::vector<double>* upper, const std::vector<double>& truth, const std::string& row) {
  Breaks b;
  // MUBENCH_CLAIM_RAW=1: the estimators' own answers, before the claim guard
  // (what the checks find without it; docs/estimators.md).
  const bool raw = std::getenv("MUBENCH_CLAIM_RAW") != nullptr;
  auto est = raw ? FindEstimator(name)->create(options) : CreateEstimator(name, options);
  const Evidence ev = EvidenceOf(in);
  for (std::size_t i = 0; i < in.size(); ++i) {
    const MuEstimate e = est->Update(in[i]);
    Check(e, in[i].t_s, job, i, b);
    auto& tally = b.rows[row];
    ++tally[0];
    if (e.status == MuStatus::kConverged && e.mu) {
      ++tally[1];
      if (std::isfinite(truth[i]) && std::abs(*e.mu - truth[i]) > kWrongClaimError) ++tally[2];
    }
    if (upper) (*upper)[i] = IntervalOf(e.status, e.mu, e.mu_lower, e.mu_upper).upper;
    if (e.status == MuStatus::kConverged && e.mu && e.evidence_from_s && i % 64 == 0) {
      ++b.bound_checked;
      const double bound = BruteBound(ev, in, i, *e.evidence_from_s);
      if (*e.mu < bound - 1e-9) {
        ++b.below_bound;
        if (b.first.empty()) b.first = fmt::format("{} sample {}: mu {} below the span's bound {}", job, i, *e.mu, bound);
      }
    }
  }
  return b;
}

struct SuiteBreaks {
  Breaks all;
  std::size_t jobs = 0;
  std::size_t car_samples = 0, car_breaks = 0;
  std::string car_first;
};

// Every job of a suite (its datasets, forces, estimators and wheels; with
// `four_wheels` all four, and the car-level check).
SuiteBreaks CheckSuite(const Suite& suite, bool four_wheels) {
  SuiteBreaks out;
  std::mutex mu;
  std::vector<int> wheels;
  if (four_wheels) wheels = {kFL, kFR, kRL, kRR};
  else
    for (const auto& w : suite.wheels) wheels.push_back(*WheelFromName(w));
  ParallelFor(suite.datasets.size(), 2, [&](std::size_t d) {
    const Dataset ds = BuildSuiteDataset(suite.datasets[d]);
    const std::vector<double> car = CarBound(ds);
    SuiteBreaks local;
    for (const auto& force : suite.forces) {
      auto obs = CreateObserver(force);
      const auto states = RunObserver(*obs, ds);
      bool has_fx = false;
      for (const auto& st : states)
        for (const auto& t : st.tires) has_fx = has_fx || std::isfinite(t.fx_n);
      for (const auto& e : suite.estimators) {
        const EstimatorInfo* info = FindEstimator(e.name);
        if (!info->create) continue;  // vehicle-level: below
        std::vector<std::vector<double>> upper(kNumWheels);
        for (int w : wheels) {
          const auto in = TireSamplesFromStates(ds, states, w);
          if (!MissingInputs(*info, in, has_fx, e.options).empty()) continue;
          const std::string job = fmt::format("{} on {}, {} {}", e.label, force, suite.datasets[d].label, kWheelNames[w]);
          if (four_wheels) upper[static_cast<std::size_t>(w)].assign(in.size(), kMuMax);
          local.all.Add(RunTireJob(e.name, e.options, in, job, four_wheels ? &upper[static_cast<std::size_t>(w)] : nullptr, TrueMu(ds, w),
                                   e.label + " on " + force));
          ++local.jobs;
        }
        if (!four_wheels || upper[0].empty() || upper[1].empty() || upper[2].empty() || upper[3].empty()) continue;
        for (std::size_t i = 0; i < car.size(); ++i) {
          if (!std::isfinite(car[i])) continue;
          ++local.car_samples;
          if (std::max({upper[0][i], upper[1][i], upper[2][i], upper[3][i]}) < car[i]) {
            ++local.car_breaks;
            if (local.car_first.empty())
              local.car_first = fmt::format("{} on {}, {} sample {}: every wheel's claim below the car's bound {}", e.label, force,
                                            suite.datasets[d].label, i, car[i]);
          }
        }
      }
    }
    // The vehicle-level estimators: their answers (their tire samples are the filter's own).
    const auto sensors = SensorSamples(ds, true);
    for (const auto& e : suite.estimators) {
      const EstimatorInfo* info = FindEstimator(e.name);
      if (info->create) continue;
      auto est = CreateVehicleEstimator(e.name, e.options);
      est->Reset(ds.meta.vehicle);
      std::vector<std::vector<double>> truth(kNumWheels);
      for (int w : wheels) truth[static_cast<std::size_t>(w)] = TrueMu(ds, w);
      auto& tally = local.all.rows[e.label + " on sensors"];
      for (std::size_t i = 0; i < sensors.size(); ++i) {
        const auto all4 = est->Update(sensors[i]);
        for (int w : wheels) {
          const MuEstimate& x = all4[static_cast<std::size_t>(w)];
          Check(x, sensors[i].t, e.label + " " + suite.datasets[d].label, i, local.all);
          ++tally[0];
          if (x.status == MuStatus::kConverged && x.mu) {
            ++tally[1];
            const double y = truth[static_cast<std::size_t>(w)][i];
            if (std::isfinite(y) && std::abs(*x.mu - y) > kWrongClaimError) ++tally[2];
          }
        }
      }
      local.jobs += wheels.size();
    }
    std::lock_guard<std::mutex> lock(mu);
    out.all.Add(local.all);
    out.jobs += local.jobs;
    out.car_samples += local.car_samples;
    out.car_breaks += local.car_breaks;
    if (out.car_first.empty()) out.car_first = local.car_first;
  });
  return out;
}

void Report(const std::string& suite, const SuiteBreaks& s) {
  const Breaks& b = s.all;
  ::testing::Test::RecordProperty(suite + "_jobs", std::to_string(s.jobs));
  std::printf("%s: %zu jobs, %zu answers, %zu converged; breaks: not finite %zu, outside its interval %zu, wider than %.1f %zu, "
              "no span %zu, bad span %zu, below the span's bound %zu of %zu checked; car: %zu of %zu samples\n",
              suite.c_str(), s.jobs, b.answers, b.converged, b.not_finite, b.outside, kMaxConvergedWidth, b.too_wide, b.no_span,
              b.bad_span, b.below_bound, b.bound_checked, s.car_breaks, s.car_samples);
  if (std::getenv("MUBENCH_CLAIM_ROWS"))
    for (const auto& [row, v] : b.rows)
      std::printf("  %-40s answers %9zu converged %9zu (%5.1f %%) more than %.2f off %8zu\n", row.c_str(), v[0], v[1],
                  v[0] ? 100.0 * static_cast<double>(v[1]) / static_cast<double>(v[0]) : 0.0, kWrongClaimError, v[2]);
  EXPECT_GT(s.jobs, 0u);
  EXPECT_GT(b.converged, 0u) << suite << ": nothing converged, the checks are vacuous";
  EXPECT_GT(b.bound_checked, 0u) << suite;
  EXPECT_EQ(b.total(), 0u) << suite << ": first: " << b.first;
  EXPECT_EQ(s.car_breaks, 0u) << suite << ": first: " << s.car_first;
}

class ClaimProperties : public ::testing::TestWithParam<const char*> {};

TEST_P(ClaimProperties, EveryJobKeepsItsEvidence) { Report(GetParam(), CheckSuite(LoadSuite(GetParam()), false)); }

INSTANTIATE_TEST_SUITE_P(Suites, ClaimProperties, ::testing::Values("paper", "quick", "roads", "tires-quick", "families"));

// The ten-minute biased country drives on four wheels (about 10 minutes on
// two cores): run with --gtest_also_run_disabled_tests.
// MUBENCH_CLAIM_SUITE=FILE runs a suite file instead; MUBENCH_CLAIM_ROWS=1
// prints each row's converged and wrong samples.
TEST(ClaimProperties, DISABLED_BiasedDrivesOnFourWheels) {
  const char* file = std::getenv("MUBENCH_CLAIM_SUITE");
  Report("biased", CheckSuite(LoadSuite(file ? file : "biased"), true));
}

TEST(ClaimProperties, CarLevelOnFourWheels) {
  const SuiteBreaks s = CheckSuite(LoadSuite("quick"), true);
  Report("quick, four wheels", s);
  EXPECT_GT(s.car_samples, 0u);
}

}  // namespace
}  // namespace mubench
