// The excitation test (estimators/excitation.h, docs/estimators.md): decided
// on the force plateau, which every tire shares, with its interval; checked on
// windows whose answer is known.
#include <algorithm>
#include <cmath>
#include <iostream>
#include <vector>

#include <fmt/format.h>
#include <gtest/gtest.h>

#include "core/brush.h"
#include "core/force_source.h"
#include "core/magic_formula.h"
#include "core/quantile.h"
#include "core/rng.h"
#include "datasets/road.h"
#include "datasets/simulator.h"
#include "estimators/excitation.h"
#include "estimators/lm.h"
#include "estimators/sliding_window.h"

namespace mubench {
namespace {

constexpr double kC = 60000, kFz = 4000;

// A window sweeping the slip angle up to alpha_max (rad) and back, twice, on
// tire model `tire` at friction mu; `fx_n` is a longitudinal force held throughout.
DugoffWindow Sweep(const TireModel& tire, double mu, double alpha_max, double fx_n = 0.0, int n = 2000) {
  DugoffWindow w;
  for (int i = 0; i < n; ++i) {
    const double phase = std::fmod(2.0 * i / n, 1.0);
    const double a = alpha_max * (phase < 0.5 ? 2 * phase : 2 - 2 * phase) + 1e-3;
    TireSample s{0, tire.Forces(kFz, 0, a, mu).fy_n, kFz, a, kC, false, fx_n};
    w.Add(s);
  }
  return w;
}

TireParams Params() {
  TireParams p;
  p.cornering_stiffness_n_per_rad = kC;
  p.nominal_load_n = kFz;
  p.load_sensitivity_p = 0;
  return p;
}

TEST(Excitation, TireAtItsLimitIsDeterminedAndItsIntervalHoldsTheTruth) {
  ExcitationOptions o;
  for (double mu : {0.2, 0.6, 0.9}) {
    const BrushTire brush(Params());
    const MagicFormulaTire mf(Params());
    for (const TireModel* t : {static_cast<const TireModel*>(&brush), static_cast<const TireModel*>(&mf)}) {
      // Up to about twice the slip of the peak: the plateau is in the window.
      const double alpha = std::atan(2.5 * mu * kFz / kC);
      const ExcitationVerdict v = AssessWindow(Sweep(*t, mu, alpha), 1.0, 0.0, o);
      EXPECT_TRUE(v.determined) << t->name() << " mu " << mu << " slope " << v.plateau_slope_upper;
      EXPECT_LE(v.mu_lower, mu + 1e-9) << t->name();
      EXPECT_GE(v.mu_upper, mu - 1e-9) << t->name();
      EXPECT_LT(v.mu_upper - v.mu_lower, 0.35 * mu) << t->name();
    }
  }
}

TEST(Excitation, TireAtHalfItsGripIsNotDetermined) {
  // The case the seed's test missed: a fit always finds a number, the data does not.
  ExcitationOptions o;
  const MagicFormulaTire mf(Params());
  const double mu = 0.9;
  // Slip for half the grip: the linear force C tan(alpha) = 0.5 mu Fz.
  const ExcitationVerdict v = AssessWindow(Sweep(mf, mu, std::atan(0.5 * mu * kFz / kC)), 1.0, 0.0, o);
  EXPECT_FALSE(v.determined) << "slope ratio " << v.plateau_slope_upper;
  EXPECT_GT(v.plateau_slope_upper, 0.5);
  EXPECT_LE(v.mu_lower, 0.5 * mu);
}

TEST(Excitation, BrakingDoesNotFakeAPlateau) {
  // Straight braking at 0.5 g on a dry road: tiny slip angles, a large
  // longitudinal force; the combined force does not grow with the lateral
  // slip, yet the tire is far from its limit (0.9).
  ExcitationOptions o;
  const MagicFormulaTire mf(Params());
  const ExcitationVerdict v = AssessWindow(Sweep(mf, 0.9, 0.01, 0.5 * kFz), 1.0, 0.0, o);
  EXPECT_LT(v.lateral_share, o.min_lateral_share);
  EXPECT_FALSE(v.determined);
}

TEST(Excitation, ARelaxationLoopIsNotAPlateau) {
  // The force keeps rising while the slip reverses within a narrow band (the
  // tire's relaxation lag): a steep negative slope, no tire's curve.
  ExcitationOptions o;
  DugoffWindow w;
  for (int i = 0; i < 2000; ++i) {
    const double x = 0.33 + 0.005 * std::sin(i * 0.01);  // slip demand C tan(a) / Fz
    const double y = 0.25 - 0.06 * std::sin(i * 0.01) + 0.01 * std::cos(i * 0.01);
    const double a = std::atan(x * kFz / kC);
    w.Add(TireSample{0, -y * kFz, kFz, a, kC});
  }
  const ExcitationVerdict v = AssessWindow(w, 1.0, 0.0, o);
  EXPECT_LT(v.plateau_slope_lower, o.min_plateau_slope);
  EXPECT_FALSE(v.determined);
}

TEST(Excitation, LowerBoundIsTheCombinedForce) {
  ExcitationOptions o;
  DugoffWindow w;
  for (int i = 0; i < 100; ++i) w.Add(TireSample{0, -0.3 * kFz, kFz, 0.05, kC, false, 0.4 * kFz});
  EXPECT_NEAR(WindowLowerBound(w, o.bound_quantile), 0.5, 1e-12);  // hypot(0.3, 0.4)
}

// The test as first written (a hypot per sample and per use, sorting by
// selection on fresh vectors, the bound computed inside): the reference the
// buffered one must equal.
double ReferenceLowerBound(const DugoffWindow& w, double q, double noise_n = 0.0) {
  if (w.empty()) return 0.0;
  std::vector<double> u;
  for (const auto& t : w.terms()) u.push_back((std::hypot(t.y, t.fx) - 2.0 * noise_n) / t.a);
  return std::max(0.0, QuantileInPlace(u, q));
}

ExcitationVerdict ReferenceAssess(const DugoffWindow& w, double k_hat, double fit_cost, const ExcitationOptions& o) {
  ExcitationVerdict v;
  const double rms = w.empty() ? 0.0 : std::sqrt(2.0 * fit_cost / static_cast<double>(w.size()));
  v.mu_lower = ReferenceLowerBound(w, o.bound_quantile, std::isfinite(rms) ? rms : 0.0);
  const auto& terms = w.terms();
  const std::size_t n = terms.size();
  if (n < static_cast<std::size_t>(o.min_top_samples)) return v;
  std::vector<std::pair<double, std::size_t>> by_x(n);
  for (std::size_t i = 0; i < n; ++i) by_x[i] = {terms[i].lin / terms[i].a, i};
  std::size_t n_top = std::max<std::size_t>(static_cast<std::size_t>(o.min_top_samples),
                                            static_cast<std::size_t>(std::ceil(o.top_fraction * static_cast<double>(n))));
  n_top = std::min(n_top, n);
  std::nth_element(by_x.begin(), by_x.begin() + static_cast<long>(n_top - 1), by_x.end(),
                   [](const auto& x, const auto& y) { return x.first > y.first; });
  std::vector<double> ys(n_top), lateral(n_top), share(n_top);
  double mx = 0, my = 0;
  for (std::size_t j = 0; j < n_top; ++j) {
    const DugoffTerm& t = terms[by_x[j].second];
    const double f = std::hypot(t.y, t.fx);
    ys[j] = f / t.a;
    lateral[j] = t.y / t.a;
    share[j] = f > 0 ? t.y / f : 0.0;
    mx += by_x[j].first;
    my += ys[j];
  }
  mx /= static_cast<double>(n_top);
  my /= static_cast<double>(n_top);
  double sxx = 0, sxy = 0;
  for (std::size_t j = 0; j < n_top; ++j) {
    sxx += (by_x[j].first - mx) * (by_x[j].first - mx);
    sxy += (by_x[j].first - mx) * (ys[j] - my);
  }
  v.force_ratio = QuantileInPlace(lateral, 0.5);
  v.lateral_share = QuantileInPlace(share, 0.5);
  const double y_top = v.force_ratio;
  std::vector<double> low;
  for (const auto& t : terms) {
    const double x = t.lin / t.a;
    if (t.lin > 0 && x >= 0.05 * y_top && x <= 0.3 * y_top) low.push_back(t.y / t.lin);
  }
  const double k = std::clamp(low.size() >= 20 ? QuantileInPlace(low, 0.5) : k_hat, kMinInitialSlope, kMaxInitialSlope);
  v.stiffness_seen = k;
  if (!(sxx > 0) || !(k > 0)) return v;
  const double slope = sxy / sxx;
  double sse = 0;
  for (std::size_t j = 0; j < n_top; ++j) {
    const double r = ys[j] - my - slope * (by_x[j].first - mx);
    sse += r * r;
  }
  const double dof = std::max(1.0, static_cast<double>(n_top) - 2.0);
  const double se = std::sqrt(sse / dof / sxx * o.correlation_samples);
  v.plateau_slope = slope / k;
  v.plateau_slope_upper = (slope + o.confidence_z * se) / k;
  v.plateau_slope_lower = (slope - o.confidence_z * se) / k;
  std::vector<double> comb;
  for (const auto& t : terms) comb.push_back(std::hypot(t.y, t.fx) / t.a);
  const double f_top = QuantileInPlace(comb, o.bound_quantile);
  const double rho = std::clamp(v.plateau_slope_upper, 0.0, 1.0);
  double u_min = std::min(o.sliding_floor, 1.0 - o.bend * std::sqrt(rho));
  if (v.plateau_slope_upper < 0) u_min = std::min(u_min, o.past_peak_floor);
  if (u_min > 0) v.mu_upper = std::max(v.mu_lower, f_top / u_min);
  v.determined = v.force_ratio >= o.min_force_ratio && v.lateral_share >= o.min_lateral_share &&
                 v.plateau_slope_upper <= o.max_plateau_slope && v.plateau_slope_lower >= o.min_plateau_slope &&
                 std::isfinite(v.mu_upper);
  return v;
}

void ExpectSameVerdict(const ExcitationVerdict& a, const ExcitationVerdict& b, const std::string& where) {
  auto same = [](double x, double y) { return (std::isnan(x) && std::isnan(y)) || std::abs(x - y) <= 1e-12 * std::abs(y); };
  EXPECT_EQ(a.determined, b.determined) << where;
  EXPECT_TRUE(same(a.mu_lower, b.mu_lower)) << where << ": " << a.mu_lower << " " << b.mu_lower;
  EXPECT_TRUE(same(a.mu_upper, b.mu_upper)) << where << ": " << a.mu_upper << " " << b.mu_upper;
  EXPECT_TRUE(same(a.plateau_slope_upper, b.plateau_slope_upper)) << where;
  EXPECT_TRUE(same(a.plateau_slope_lower, b.plateau_slope_lower)) << where;
  EXPECT_TRUE(same(a.force_ratio, b.force_ratio)) << where;
  EXPECT_TRUE(same(a.lateral_share, b.lateral_share)) << where;
  EXPECT_TRUE(same(a.stiffness_seen, b.stiffness_seen)) << where;
}

TEST(Excitation, StreamQuantileIsTheQuantile) {
  Rng rng(3);
  StreamQuantile sq;
  for (std::size_t n : {1, 2, 3, 7, 20, 100, 1886, 2000})
    for (double q : {0.0, 0.02, 0.1, 0.5, 0.9, 0.98, 1.0}) {
      std::vector<double> v(n);
      for (auto& x : v) x = std::round(rng.Gaussian() * 20) / 10;  // ties too
      sq.Start(n, q);
      for (double x : v) sq.Push(x);
      EXPECT_EQ(sq.Value(), Quantile(v, q)) << n << " " << q;
    }
}

TEST(Excitation, BufferedTestIsTheReferenceOnSimulatedWindows) {
  // Windows of simulated runs (MF truth, hub forces with noise and without,
  // with braking and traction forces), at several fit costs.
  const ExcitationOptions o;
  ExcitationWorkspace ws;
  int windows = 0, determined = 0;
  for (const char* scenario : {"chicane", "slalom", "double_lane_change"})
    for (const char* road : {"dry", "wet", "snow", "ice"}) {
      SimulationConfig cfg;
      cfg.scenario = scenario;
      cfg.roads = {ParseRoadState(road, "test")};
      const Dataset ds = Simulate(cfg);
      for (const char* forces : {"", "true_"})
        for (int wheel : {kFL, kRR}) {
          const auto s = TireSamplesFromColumns(ds, forces, wheel);
          for (std::size_t start = 0; start + 2000 <= s.size(); start += 250) {
            DugoffWindow w;
            for (std::size_t i = start; i < start + 2000; ++i)
              if (IsUsable(s[i], 1e-3)) w.Add(s[i]);
            for (double cost : {0.0, 1e6 * static_cast<double>(w.size())}) {
              const ExcitationVerdict ref = ReferenceAssess(w, 0.9, cost, o);
              ExpectSameVerdict(AssessWindow(w, 0.9, cost, o), ref, fmt::format("{} {} window at {}", scenario, road, start));
              const double bound = LowerBoundOf(w.terms().data(), w.size(), o.bound_quantile, FitNoise(cost, w.size()), ws);
              ExpectSameVerdict(AssessTerms(w.terms().data(), w.size(), 0.9, bound, o, ws), ref, "buffered");
              EXPECT_EQ(WindowLowerBound(w, o.bound_quantile, 30.0), ReferenceLowerBound(w, o.bound_quantile, 30.0));
              determined += ref.determined;
              ++windows;
            }
          }
        }
    }
  std::cout << fmt::format("[ excitation ] {} windows, {} determined: verdicts equal the reference\n", windows, determined);
  EXPECT_GT(windows, 300);
  EXPECT_GT(determined, 10);
}

TEST(Excitation, SlidingWindowVerdictsAreTheReference) {
  // Through the estimator (window 2000, step 100): each fit's bound and
  // verdict equal the reference test on the same window at the same fit.
  const ExcitationOptions o;
  int fits = 0, assessed = 0;
  for (const char* road : {"wet", "snow", "ice"}) {
    SimulationConfig cfg;
    cfg.roads = {ParseRoadState(road, "test")};
    const auto s = TireSamplesFromColumns(Simulate(cfg), "", kFL);
    LmOptions lo;
    lo.window.step = 100;
    SlidingWindowEstimator est(std::make_unique<LmSolver>(lo), lo.window, o);
    for (std::size_t i = 0; i < s.size(); ++i) {
      const MuEstimate e = est.Update(s[i]);
      if (!e.solved || i < 1999) continue;
      DugoffWindow w;
      for (std::size_t j = i - 1999; j <= i; ++j)
        if (IsUsable(s[j], 1e-3)) w.Add(s[j]);
      const WindowFit& fit = est.last_fit();
      const ExcitationVerdict ref = ReferenceAssess(w, fit.stiffness_scale, fit.cost, o);
      EXPECT_EQ(*e.mu_lower, ref.mu_lower) << road << " " << i;
      ++fits;
      if (e.status == MuStatus::kConverged || (e.status == MuStatus::kLowerBound && est.last_verdict().mu_lower == ref.mu_lower &&
                                               !est.last_verdict().determined && std::isfinite(est.last_verdict().plateau_slope))) {
        ExpectSameVerdict(est.last_verdict(), ref, fmt::format("{} at {}", road, i));
        ++assessed;
      }
    }
  }
  std::cout << fmt::format("[ excitation ] sliding window: {} fits, {} verdicts compared\n", fits, assessed);
  EXPECT_GT(fits, 50);
  EXPECT_GT(assessed, 10);
}

TEST(Excitation, OnlineTestIsTheReferenceOverItsMemory) {
  // The mirrored ring holds the last online_memory terms in time order: the
  // verdict equals the reference on a window of those terms.
  ExcitationOptions o;
  o.online_memory = 500;
  OnlineExcitation ex(o);
  SimulationConfig cfg;
  cfg.roads = {ParseRoadState("snow", "test")};
  const auto s = TireSamplesFromColumns(Simulate(cfg), "", kFL);
  std::vector<DugoffTerm> all;
  int compared = 0;
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (!IsUsable(s[i], 1e-3)) continue;
    all.push_back(DugoffWindow::TermOf(s[i]));
    ex.Add(all.back());
    if (all.size() % 97 != 0) continue;
    ex.Assess(0.25, 1.0);
    DugoffWindow w;
    for (std::size_t j = all.size() > 500 ? all.size() - 500 : 0; j < all.size(); ++j) w.AddTerm(all[j]);
    ExpectSameVerdict(ex.verdict(), ReferenceAssess(w, 1.0, w.Cost(0.25), o), fmt::format("at {}", i));
    ++compared;
  }
  EXPECT_GT(compared, 20);
}

}  // namespace
}  // namespace mubench
