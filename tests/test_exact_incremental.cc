// exact_incremental against exact: the same minimum on every step of a
// sliding window (simulated data, truth and measured forces), on random
// windows with degenerate terms, whatever the order of adds and drops, over
// a long run (no drift), and the estimator's statuses and intervals against
// the sliding-window adapter around ExactSolver with step 1.
#include <algorithm>
#include <cmath>
#include <deque>
#include <iostream>
#include <random>

#include <fmt/format.h>
#include <gtest/gtest.h>

#include "core/error.h"
#include "core/force_source.h"
#include "datasets/simulator.h"
#include "estimators/exact.h"
#include "estimators/exact_incremental.h"
#include "estimators/registry.h"
#include "estimators/sliding_window.h"
#include "tests/estimator_data.h"

namespace mubench {
namespace {

// The tolerance of "the same minimum". The two solvers sum the same quartic
// coefficients in different orders (a sweep against a tree), so a piece's
// polynomial differs in its last bits, and so do the roots found by
// bisection: 1e-9 relative in mu is far above that on a well-conditioned
// minimum. Two candidates whose costs are equal to rounding (a tie: the
// cost differs by less than 1e-10 relative where the other solver's mu
// lies) may be chosen differently; such windows are counted as ties.
constexpr double kMuTol = 1e-9, kTieTol = 1e-10;

struct Comparison {
  int windows = 0, ties = 0;
};

double Scale(const DugoffWindow& w) {
  double s = 0;
  for (const auto& t : w.terms()) s += t.y * t.y + (t.lin - t.y) * (t.lin - t.y);
  return s;
}

// Checks one window: the incremental minimum against ExactSolver's.
void ExpectSame(const IncrementalDugoffCost::Minimum& m, const DugoffWindow& w, const ExactOptions& eo, Comparison* c,
                const std::string& where) {
  const WindowFit f = ExactSolver(eo).Fit(w);
  ASSERT_TRUE(std::isfinite(m.mu)) << where;
  ++c->windows;
  const double scale = Scale(w);
  // The cost the tree gives is the cost at its mu (rounding of the sums only).
  EXPECT_NEAR(m.cost, w.Cost(m.mu), 1e-12 * scale + 1e-12) << where;
  if (std::abs(m.mu - f.mu) <= kMuTol * std::max(1.0, std::abs(f.mu))) {
    EXPECT_NEAR(m.cost, f.cost, 1e-9 * f.cost + 1e-12 * scale + 1e-12) << where;
    return;
  }
  // Different mu: only a tie is acceptable.
  const double ci = w.Cost(m.mu), ce = w.Cost(f.mu);
  EXPECT_NEAR(ci, ce, kTieTol * ce + 1e-13 * scale + 1e-12) << where << ": mu " << m.mu << " against exact " << f.mu;
  ++c->ties;
}

DugoffWindow WindowOf(const std::deque<std::pair<std::uint32_t, DugoffTerm>>& items) {
  DugoffWindow w;
  for (const auto& [id, t] : items) w.AddTerm(t);
  return w;
}

// Slides a window of `window` samples over `samples` and compares every step.
Comparison SlideAndCompare(const std::vector<TireSample>& samples, int window, const std::string& name) {
  IncrementalDugoffCost cost(static_cast<std::size_t>(window));
  std::deque<std::pair<std::uint32_t, DugoffTerm>> items;  // usable samples in the window, oldest first
  std::vector<char> usable(static_cast<std::size_t>(window), 0);
  ExactOptions eo;
  Comparison c;
  for (std::size_t i = 0; i < samples.size(); ++i) {
    const std::uint32_t slot = static_cast<std::uint32_t>(i % static_cast<std::size_t>(window));
    if (usable[slot]) {
      cost.Erase(slot);
      EXPECT_EQ(items.front().first, slot);
      items.pop_front();
    }
    usable[slot] = IsUsable(samples[i], 1e-3);
    if (usable[slot]) {
      const DugoffTerm t = DugoffWindow::TermOf(samples[i]);
      cost.Insert(slot, t);
      items.push_back({slot, t});
    }
    if (items.empty()) continue;
    const auto m = cost.Minimise(eo.mu_min, eo.mu_max);
    ExpectSame(m, WindowOf(items), eo, &c, fmt::format("{} sample {}", name, i));
    if (::testing::Test::HasFailure()) return c;
  }
  return c;
}

std::vector<TireSample> Simulated(const std::string& scenario, const std::string& road, const std::string& forces, int wheel) {
  SimulationConfig cfg;
  cfg.scenario = scenario;
  cfg.roads = {ParseRoadState(road, "test")};
  if (scenario == "circle") cfg.scenario_params["duration_s"] = 30.0;
  return TireSamplesFromColumns(Simulate(cfg), forces, wheel);
}

TEST(ExactIncremental, EqualsExactOnEveryStepOfSimulatedWindows) {
  int windows = 0, ties = 0;
  for (const auto& [scenario, road] : {std::pair<std::string, std::string>{"chicane", "wet"}, {"circle", "wet"}})
    for (const std::string forces : {"true_", ""}) {
      const auto samples = Simulated(scenario, road, forces, kFL);
      ASSERT_GT(samples.size(), 2000u);
      const Comparison c = SlideAndCompare(samples, 2000, scenario + "-" + road + (forces.empty() ? "-measured" : "-truth"));
      ASSERT_FALSE(HasFailure());
      EXPECT_GT(c.windows, static_cast<int>(0.95 * static_cast<double>(samples.size())));  // all but the first, unusable ones
      windows += c.windows;
      ties += c.ties;
    }
  std::cout << fmt::format("[ exact_incremental ] simulated: {} windows equal to exact, {} of them ties\n", windows, ties);
  EXPECT_LE(ties, windows / 1000);
}

// Random terms, including degenerate ones: duplicated samples, forces equal
// to the linear tire's (e = 0), samples that never depend on mu in the range
// (breakpoint below mu_min) or always do (above mu_max), zero and negative
// forces, and windows of one sample.
TEST(ExactIncremental, EqualsExactOnRandomAndDegenerateWindows) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  auto random_term = [&](double mu_true) {
    const double fz = 1000 + 7000 * u(rng), c = 20000 + 100000 * u(rng);
    const int kind = static_cast<int>(u(rng) * 6);
    double alpha;
    if (kind == 0) alpha = 1e-3 + 1e-3 * u(rng);             // tiny slip: breakpoint below mu_min
    else if (kind == 1) alpha = 0.6 + 0.9 * u(rng);          // huge slip: breakpoint above mu_max
    else alpha = std::atan(mu_true * fz / c * 2.0 * u(rng));  // around the truth's breakpoint
    if (u(rng) < 0.5) alpha = -alpha;
    TireSample s{0, DugoffLateralForce(c, std::tan(alpha), fz, mu_true), fz, alpha, c};
    if (kind == 2) s.fy_n = -c * std::tan(alpha);           // exactly the linear tire's force
    else if (kind == 3) s.fy_n += 300 * (u(rng) - 0.5);     // noise
    else if (kind == 4) s.fy_n = u(rng) < 0.5 ? 0.0 : -s.fy_n;  // no force, or the wrong sign
    return s;
  };
  Comparison c;
  for (int trial = 0; trial < 400; ++trial) {
    const double mu_true = 0.05 + 1.5 * u(rng);
    ExactOptions eo;
    if (trial % 4 == 1) eo.mu_min = 0.3, eo.mu_max = 0.7;  // a narrow range, the minimum often outside
    if (trial % 4 == 2) eo.mu_max = 5.0;
    const int capacity = 1 + static_cast<int>(u(rng) * 60);
    IncrementalDugoffCost cost(static_cast<std::size_t>(capacity), static_cast<std::uint64_t>(trial) + 1);
    std::deque<std::pair<std::uint32_t, DugoffTerm>> items;
    std::vector<std::uint32_t> free_ids;
    for (int id = 0; id < capacity; ++id) free_ids.push_back(static_cast<std::uint32_t>(id));
    std::vector<DugoffTerm> pool;  // earlier terms, to duplicate
    for (int step = 0; step < 120; ++step) {
      // Drop the oldest when full or at random, then add (a duplicate at times).
      if (!items.empty() && (free_ids.empty() || u(rng) < 0.3)) {
        cost.Erase(items.front().first);
        free_ids.push_back(items.front().first);
        items.pop_front();
      }
      if (!free_ids.empty()) {
        const DugoffTerm t = !pool.empty() && u(rng) < 0.25 ? pool[static_cast<std::size_t>(u(rng) * pool.size())]
                                                            : DugoffWindow::TermOf(random_term(mu_true));
        pool.push_back(t);
        const std::uint32_t id = free_ids.back();
        free_ids.pop_back();
        cost.Insert(id, t);
        items.push_back({id, t});
      }
      if (items.empty()) continue;
      ExpectSame(cost.Minimise(eo.mu_min, eo.mu_max), WindowOf(items), eo, &c,
                 fmt::format("trial {} step {}", trial, step));
      if (HasFailure()) return;
    }
  }
  std::cout << fmt::format("[ exact_incremental ] random: {} windows equal to exact, {} of them ties\n", c.windows, c.ties);
  EXPECT_GT(c.windows, 40000);
  EXPECT_LE(c.ties, c.windows / 100);
}

// The same terms, added and dropped in different orders, give the same
// minimum, and every stored subtree sum equals the sum recomputed over the
// current tree (no stale aggregate), with the treap's order and heap intact.
TEST(ExactIncremental, OrderOfAddsAndDropsDoesNotMatter) {
  const auto samples = testing::DugoffSweep({.mu = 0.6, .samples = 500, .alpha_amp_rad = 0.12, .fy_noise_n = 40, .seed = 5});
  std::vector<DugoffTerm> terms;
  for (const auto& s : samples)
    if (IsUsable(s, 1e-3)) terms.push_back(DugoffWindow::TermOf(s));
  ASSERT_GT(terms.size(), 400u);
  const std::size_t n = terms.size();
  // Reference: inserted in order.
  IncrementalDugoffCost a(n);
  for (std::size_t i = 0; i < n; ++i) a.Insert(static_cast<std::uint32_t>(i), terms[i]);
  const auto ma = a.Minimise(0.01, 2.0);
  // Shuffled, with half of them dropped and re-added on the way.
  std::mt19937 rng(3);
  std::vector<std::uint32_t> order(n);
  for (std::size_t i = 0; i < n; ++i) order[i] = static_cast<std::uint32_t>(i);
  std::shuffle(order.begin(), order.end(), rng);
  IncrementalDugoffCost b(n, 99);
  for (std::size_t i = 0; i < n; ++i) {
    b.Insert(order[i], terms[order[i]]);
    if (i % 2 == 1) {
      const std::uint32_t back = order[i / 2];
      b.Erase(back);
      bool ordered = false;
      EXPECT_EQ(b.AggregateDeviation(&ordered), 0.0);
      EXPECT_TRUE(ordered);
      b.Insert(back, terms[back]);
    }
  }
  EXPECT_EQ(b.size(), n);
  bool ordered = false;
  EXPECT_EQ(b.AggregateDeviation(&ordered), 0.0);
  EXPECT_TRUE(ordered);
  const auto mb = b.Minimise(0.01, 2.0);
  EXPECT_NEAR(mb.mu, ma.mu, kMuTol * ma.mu);
  EXPECT_NEAR(mb.cost, ma.cost, 1e-9 * ma.cost);
  for (double mu : {0.005, 0.1, 0.3, 0.59, 0.6, 0.61, 1.0, 3.0}) EXPECT_NEAR(b.Cost(mu), a.Cost(mu), 1e-9 * a.Cost(mu)) << mu;
  // Dropping everything leaves an empty tree; re-adding gives the reference again.
  for (std::size_t i = 0; i < n; ++i) b.Erase(static_cast<std::uint32_t>(i));
  EXPECT_TRUE(b.empty());
  for (std::size_t i = n; i-- > 0;) b.Insert(static_cast<std::uint32_t>(i), terms[i]);
  EXPECT_NEAR(b.Minimise(0.01, 2.0).mu, ma.mu, kMuTol * ma.mu);
  EXPECT_LE(b.Height(), 60);  // a treap of ~500 nodes: expected height ~20
}

// A long run: 1e6 samples through a 2000-sample window. The stored sums never
// subtract (each is recomputed from its children), so nothing drifts: at
// checkpoints they equal a recomputation over the tree bit for bit, and the
// minimum equals that of a freshly built tree and exact's.
TEST(ExactIncremental, NoDriftOverAMillionSamples) {
  constexpr int kWindow = 2000;
  constexpr long kSamples = 1000000;
  IncrementalDugoffCost cost(kWindow);
  std::vector<DugoffTerm> ring(kWindow);
  std::vector<TireSample> block;
  Rng rng(11);
  Comparison c;
  for (long i = 0; i < kSamples; ++i) {
    if (i % 4000 == 0)  // a new stretch of road every 4000 samples
      block = testing::DugoffSweep({.mu = 0.1 + 0.9 * rng.Uniform(), .samples = 4000, .alpha_amp_rad = 0.03 + 0.15 * rng.Uniform(),
                                    .fy_noise_n = 60 * rng.Uniform(), .seed = static_cast<unsigned>(i / 4000 + 1)});
    const std::uint32_t slot = static_cast<std::uint32_t>(i % kWindow);
    if (i >= kWindow) cost.Erase(slot);
    ring[slot] = DugoffWindow::TermOf(block[static_cast<std::size_t>(i % 4000)]);
    cost.Insert(slot, ring[slot]);
    const auto m = cost.Minimise(0.01, 2.0);
    if ((i + 1) % 50000 == 0) {
      bool ordered = false;
      ASSERT_EQ(cost.AggregateDeviation(&ordered), 0.0) << i;
      ASSERT_TRUE(ordered);
      DugoffWindow w;
      IncrementalDugoffCost fresh(kWindow, 1234);
      for (long k = i + 1 - kWindow; k <= i; ++k) {
        const std::uint32_t s = static_cast<std::uint32_t>(k % kWindow);
        w.AddTerm(ring[s]);
        fresh.Insert(s, ring[s]);
      }
      const auto mf = fresh.Minimise(0.01, 2.0);
      ASSERT_NEAR(m.mu, mf.mu, kMuTol * mf.mu) << i;
      ASSERT_NEAR(m.cost, mf.cost, 1e-9 * mf.cost + 1e-12 * Scale(w)) << i;
      ExpectSame(m, w, ExactOptions{}, &c, fmt::format("sample {}", i));
    }
  }
  EXPECT_EQ(c.windows, 20);
}

// ---- the estimator ----

std::unique_ptr<SlidingWindowEstimator> AdapterStepOne(const ExactOptions& eo) {
  ExactOptions o = eo;
  o.window.step = 1;
  return std::make_unique<SlidingWindowEstimator>(std::make_unique<ExactSolver>(o), o.window, o.excitation);
}

void ExpectSameEstimate(const MuEstimate& a, const MuEstimate& b, const std::string& where) {
  ASSERT_EQ(ToString(a.status), ToString(b.status)) << where;
  EXPECT_EQ(a.fresh, b.fresh) << where;
  EXPECT_EQ(a.samples_used, b.samples_used) << where;
  EXPECT_EQ(a.samples_skipped, b.samples_skipped) << where;
  auto same = [&](const std::optional<double>& x, const std::optional<double>& y, const char* field) {
    ASSERT_EQ(x.has_value(), y.has_value()) << where << " " << field;
    if (x) {
      EXPECT_NEAR(*x, *y, kMuTol * std::max(1.0, std::abs(*y))) << where << " " << field;
    }
  };
  same(a.mu, b.mu, "mu");
  same(a.mu_lower, b.mu_lower, "mu_lower");
  same(a.mu_upper, b.mu_upper, "mu_upper");
  ASSERT_EQ(a.mean_force_error_n.has_value(), b.mean_force_error_n.has_value()) << where;
  if (a.mean_force_error_n) {
    EXPECT_NEAR(*a.mean_force_error_n, *b.mean_force_error_n, 1e-6) << where;
  }
  EXPECT_NEAR(a.final_cost, b.final_cost, 1e-9 * b.final_cost + 1e-3) << where;
}

// With the test run on every update, the estimator is the adapter around
// exact with step 1: every status, number and interval. A discontinuity in
// the middle restarts both windows.
TEST(ExactIncremental, EstimatorEqualsTheAdapterWithStepOne) {
  for (const std::string forces : {"", "true_"}) {
    auto samples = Simulated("circle", "wet", forces, kFL);
    constexpr std::size_t kRestart = 4100;
    samples[kRestart].discontinuity = true;
    // Straight on after the restart (slip below alpha_min_rad): windows with too few usable samples.
    for (std::size_t i = kRestart; i < kRestart + 2500; ++i) samples[i].alpha_rad = 0.0;
    ExactIncrementalOptions io;
    io.assess_every = 1;
    ExactIncrementalEstimator inc(io);
    auto ref = AdapterStepOne(ExactOptions{});
    int counts[4] = {0, 0, 0, 0};
    for (std::size_t i = 0; i < samples.size(); ++i) {
      const MuEstimate a = inc.Update(samples[i]);
      const MuEstimate b = ref->Update(samples[i]);
      ExpectSameEstimate(a, b, fmt::format("{} sample {}", forces, i));
      if (HasFailure()) return;
      if (b.fresh) ++counts[static_cast<int>(b.status)];
      // Every update of a full window is fresh; it solved unless the window had too few usable samples.
      const bool full = (i >= 1999 && i < kRestart) || i >= kRestart + 1999;
      EXPECT_EQ(a.fresh, full || b.fresh) << i;
      EXPECT_EQ(a.solved, full && a.status != MuStatus::kNoData) << i;
      if (full) {
        EXPECT_GT(a.solve_ns, 0.0);
        EXPECT_GE(a.solve_ns, a.fit_ns);
      }
    }
    std::cout << fmt::format("[ exact_incremental ] circle{}: {} updates equal to the adapter's: {} converged, {} lower_bound, {} no_data\n",
                             forces.empty() ? "" : " (truth)", samples.size(), counts[0], counts[1], counts[2]);
    // Both statuses occur, so the comparison covers both (the circle ramps to the limit).
    EXPECT_GT(counts[static_cast<int>(MuStatus::kConverged)], 100) << forces;
    EXPECT_GT(counts[static_cast<int>(MuStatus::kLowerBound)], 100) << forces;
    EXPECT_GT(counts[static_cast<int>(MuStatus::kNoData)], 100) << forces;
  }
}

// With the default assess_every, the test runs on the first full window and
// every 426 updates after it: there the estimate is the adapter's; in between
// the verdict holds, the fresh minimum is clamped into its interval.
TEST(ExactIncremental, VerdictHoldsBetweenAssessments) {
  auto samples = Simulated("circle", "wet", "", kFL);
  ExactIncrementalOptions io;
  ASSERT_EQ(io.assess_every, 426);
  ExactIncrementalEstimator inc(io);
  auto ref = AdapterStepOne(ExactOptions{});
  int assessed = 0, converged_between = 0;
  for (std::size_t i = 0; i < samples.size(); ++i) {
    const MuEstimate a = inc.Update(samples[i]);
    const MuEstimate b = ref->Update(samples[i]);
    if (i < 1999) continue;
    const bool due = (i - 1999) % 426 == 0;
    ASSERT_EQ(inc.assessed(), due) << i;
    if (due) {
      ++assessed;
      ExpectSameEstimate(a, b, fmt::format("sample {}", i));
      if (HasFailure()) return;
    } else if (a.status == MuStatus::kConverged) {
      ++converged_between;
      const double raw = inc.last_minimum().mu;
      EXPECT_DOUBLE_EQ(*a.mu, inc.verdict().Clamp(raw)) << i;
      EXPECT_EQ(*a.mu_lower, inc.verdict().mu_lower);
      EXPECT_EQ(*a.mu_upper, inc.verdict().mu_upper);
      EXPECT_TRUE(inc.verdict().determined);
    }
    // The raw minimum is exact's on every update.
    EXPECT_NEAR(inc.last_minimum().mu, ref->last_fit().mu, kMuTol * ref->last_fit().mu) << i;
  }
  EXPECT_GT(assessed, 20);
  std::cout << fmt::format("[ exact_incremental ] assess_every 426: {} assessments equal to the adapter, {} converged updates between\n",
                           assessed, converged_between);
  EXPECT_GT(converged_between, 300);
}

TEST(ExactIncremental, OptionsAreCheckedAndRegistered) {
  ASSERT_NE(FindEstimator("exact_incremental"), nullptr);
  EXPECT_EQ(FindEstimator("exact_incremental")->kind, "window");
  EXPECT_NO_THROW(CreateEstimator("exact_incremental", {{"window", "500"}, {"assess_every", "1"}}));
  EXPECT_THROW(CreateEstimator("exact_incremental", {{"window", "0"}}), InputError);
  EXPECT_THROW(CreateEstimator("exact_incremental", {{"assess_every", "0"}}), InputError);
  EXPECT_THROW(CreateEstimator("exact_incremental", {{"mu_min", "1"}, {"mu_max", "0.5"}}), InputError);
  EXPECT_THROW(CreateEstimator("exact_incremental", {{"step", "1"}}), InputError);  // no step: every sample is a fit
}

}  // namespace
}  // namespace mubench
