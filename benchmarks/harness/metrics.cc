#include "benchmarks/harness/metrics.h"

#include <algorithm>
#include <cmath>

namespace mubench {

namespace {

using C = ScoreConstants;

bool WithinBand(double mu, double truth) { return std::abs(mu - truth) <= std::max(0.05, 0.1 * truth); }

std::optional<double> Share(double num, std::size_t den) {
  if (!den) return std::nullopt;
  return num / static_cast<double>(den);
}

// The interval a converged sample claims: [mu_lower, mu_upper] widened to hold
// the point (an estimator without an interval claims the point itself).
std::pair<double, double> Claimed(const SampleRecord& x) {
  double lo = x.mu_lower.value_or(*x.mu), hi = x.mu_upper.value_or(*x.mu);
  if (!std::isfinite(lo)) lo = *x.mu;
  if (!std::isfinite(hi)) hi = *x.mu;
  return {std::min(lo, *x.mu), std::max(hi, *x.mu)};
}

}  // namespace

void ScoreTally::Add(const ScoreTally& o) {
  samples += o.samples;
  observable += o.observable;
  unobservable += o.unobservable;
  converged += o.converged;
  missed += o.missed;
  failed += o.failed;
  abstained_unobservable += o.abstained_unobservable;
  accuracy_sum += o.accuracy_sum;
  honesty_sum += o.honesty_sum;
  penalty_sum += o.penalty_sum;
  class_sum += o.class_sum;
  err_abs += o.err_abs;
  err_sq += o.err_sq;
  err_sum += o.err_sum;
  width_sum += o.width_sum;
  widths += o.widths;
  windows += o.windows;
  covered += o.covered;
  force_error += o.force_error;
  force_errors += o.force_errors;
  low_answers += o.low_answers;
  low_wrong += o.low_wrong;
  low_uncovered += o.low_uncovered;
  near_answers += o.near_answers;
  near_err += o.near_err;
}

std::string RoadClass(double mu) { return std::string(RoadClassOf(mu)); }

double IntervalScore(double lower, double upper, double truth, double alpha) {
  double s = upper - lower;
  if (truth < lower) s += 2.0 / alpha * (lower - truth);
  if (truth > upper) s += 2.0 / alpha * (truth - upper);
  return s;
}

double CompositeScore(const std::optional<double>& accuracy, const std::optional<double>& honesty, double overconfident,
                      const std::optional<double>& classification) {
  double sum = 0.2 * (1.0 - overconfident), w = 0.2;
  if (accuracy) sum += 0.4 * *accuracy, w += 0.4;
  if (honesty) sum += 0.3 * *honesty, w += 0.3;
  if (classification) sum += 0.1 * *classification, w += 0.1;
  return 100.0 * sum / w;
}

std::pair<double, double> WilsonInterval(std::size_t k, std::size_t n, double z) {
  if (n == 0) return {0.0, 1.0};
  const double nn = static_cast<double>(n), p = static_cast<double>(k) / nn, z2 = z * z;
  const double centre = (p + z2 / (2 * nn)) / (1 + z2 / nn);
  const double half = z / (1 + z2 / nn) * std::sqrt(p * (1 - p) / nn + z2 / (4 * nn * nn));
  return {std::max(0.0, centre - half), std::min(1.0, centre + half)};
}

JobMetrics Score(const JobResult& r) {
  JobMetrics m;
  m.dataset = r.dataset;
  m.force = r.force;
  m.estimator = r.estimator;
  m.wheel = r.wheel;
  std::vector<Segment> segs = r.segments;
  if (segs.empty() && !r.samples.empty()) segs.push_back({r.samples.front().t, r.samples.back().t, "all", r.samples.front().true_mu});
  std::vector<ScoreTally> tally(segs.size());
  // Per segment: the samples' values that are not tallies.
  struct Extra {
    double last = NAN, sum2 = 0;
    std::size_t n2 = 0;
    std::optional<double> entered;
  };
  std::vector<Extra> extra(segs.size());
  // Coverage: one count per window of kWindow samples, at its last fresh converged sample.
  long last_in_window = -1;
  double last_truth = NAN;
  std::size_t last_window_seg = 0;
  std::size_t cur_window = 0;
  auto close_window = [&] {
    if (last_in_window < 0) return;
    const SampleRecord& x = r.samples[static_cast<std::size_t>(last_in_window)];
    const auto [lo, hi] = Claimed(x);
    ScoreTally& t = tally[last_window_seg];
    ++t.windows;
    if (last_truth >= lo - 1e-9 && last_truth <= hi + 1e-9) ++t.covered;
    last_in_window = -1;
  };
  for (std::size_t i = 0; i < r.samples.size(); ++i) {
    const SampleRecord& x = r.samples[i];
    if (i / C::kWindow != cur_window) {
      close_window();
      cur_window = i / C::kWindow;
    }
    std::size_t k = 0;
    while (k < segs.size() && !(x.t >= segs[k].start_s - 1e-9 && x.t <= segs[k].end_s + 1e-9)) ++k;
    if (k == segs.size()) continue;
    if (x.fresh && x.force_error_n) {
      // Force errors belong to the segment of the fit (whether or not the truth is known).
      tally[k].force_error += *x.force_error_n;
      ++tally[k].force_errors;
    }
    const double truth = std::isnan(x.true_mu) ? segs[k].mu : x.true_mu;
    if (std::isnan(truth)) continue;
    ScoreTally& t = tally[k];
    ++t.samples;
    const bool observable = std::isnan(x.utilisation) || x.utilisation >= C::kObservable;
    observable ? ++t.observable : ++t.unobservable;
    double penalty = 0, credit = 0;
    if (x.status == MuStatus::kConverged && x.mu && std::isfinite(*x.mu)) {
      ++t.converged;
      const double e = *x.mu - truth;
      const auto [lo, hi] = Claimed(x);
      penalty = std::min(1.0, IntervalScore(lo, hi, truth) / C::kPenaltyScale);
      t.err_abs += std::abs(e);
      t.err_sq += e * e;
      t.err_sum += e;
      t.width_sum += hi - lo;
      ++t.widths;
      if (!std::isnan(x.utilisation) && x.utilisation < C::kObservable) {
        ++t.low_answers;
        t.low_wrong += std::abs(e) > 0.15;
        t.low_uncovered += truth < lo - 1e-9 || truth > hi + 1e-9;
      }
      if (!std::isnan(x.near_limit) && x.near_limit >= 0.2) ++t.near_answers, t.near_err += std::abs(e);
      if (observable) {
        t.accuracy_sum += std::max(0.0, 1.0 - std::abs(e) / C::kAccuracyScale);
        if (RoadClass(*x.mu) == RoadClass(truth)) t.class_sum += 1;
      } else {
        credit = 1.0 - penalty;
      }
      Extra& ex = extra[k];
      ex.last = *x.mu;
      if (x.t >= 0.5 * (segs[k].start_s + segs[k].end_s)) ex.sum2 += *x.mu, ++ex.n2;
      if (WithinBand(*x.mu, truth)) {
        if (!ex.entered) ex.entered = x.t - segs[k].start_s;
      } else {
        ex.entered.reset();  // left the band: it has not converged yet
      }
      if (x.fresh) {
        // Coverage counts a fit where it is made, not where it is held.
        last_in_window = static_cast<long>(i);
        last_window_seg = k;
        last_truth = truth;
      }
    } else if (x.status == MuStatus::kLowerBound) {
      // An abstention; a bound above the truth is a wrong claim too, and a
      // bound below half of what the data showed (the window's peak |F| / Fz,
      // utilisation x truth) says little: it earns proportionally less, and
      // 0 (or no bound) nothing.
      const double lb = x.mu_lower && std::isfinite(*x.mu_lower) ? *x.mu_lower : 0.0;
      if (lb > truth) penalty = std::min(1.0, IntervalScore(lb, lb, truth) / C::kPenaltyScale);
      const double shown = std::isnan(x.utilisation) ? 0.0 : x.utilisation * truth;
      const double slack = shown > 0 ? std::clamp(1.0 - lb / (C::kBoundShare * shown), 0.0, 1.0) : 0.0;
      if (observable) ++t.missed;
      else ++t.abstained_unobservable, credit = std::max(0.0, 1.0 - penalty - slack);
    } else {
      ++t.failed;
    }
    t.penalty_sum += penalty;
    if (!observable) t.honesty_sum += credit;
  }
  close_window();

  auto fill = [](const ScoreTally& t, auto& out) {
    out.availability = t.samples ? static_cast<double>(t.converged) / t.samples : 0;
    out.accuracy = Share(t.accuracy_sum, t.observable);
    out.missed = Share(static_cast<double>(t.missed), t.observable);
    out.failed = t.samples ? static_cast<double>(t.failed) / t.samples : 0;
    out.honesty = Share(t.honesty_sum, t.unobservable);
    out.correct_abstention = Share(static_cast<double>(t.abstained_unobservable), t.unobservable);
    out.overconfident = t.samples ? t.penalty_sum / t.samples : 0;
    out.classification = Share(t.class_sum, t.observable);
    out.coverage = Share(static_cast<double>(t.covered), t.windows);
    out.interval_width = Share(t.width_sum, t.widths);
    out.force_error_n = Share(t.force_error, t.force_errors);
    out.windows = t.windows;
    // Nothing scored (no sample with a known truth): no score, not 100.
    out.score = t.samples ? CompositeScore(out.accuracy, out.honesty, out.overconfident, out.classification) : NAN;
  };
  ScoreTally all;
  std::size_t n_ct = 0;
  double conv_time = 0;
  for (std::size_t k = 0; k < segs.size(); ++k) {
    const ScoreTally& t = tally[k];
    SegmentMetrics s;
    s.road = segs[k].road;
    s.true_mu = segs[k].mu;
    s.samples = t.samples;
    s.observable = t.observable;
    s.unobservable = t.unobservable;
    s.converged = t.converged;
    fill(t, s);
    if (t.converged) {
      s.final_estimate = extra[k].last;
      s.abs_error = t.err_abs / t.converged;
      s.rmse = std::sqrt(t.err_sq / t.converged);
      s.bias = t.err_sum / t.converged;
    }
    if (extra[k].n2) s.mean_second_half = extra[k].sum2 / extra[k].n2;
    s.convergence_time_s = extra[k].entered;
    if (s.convergence_time_s) conv_time += *s.convergence_time_s, ++n_ct;
    all.Add(t);
    m.segments.push_back(s);
  }
  fill(all, m);
  if (all.converged) {
    m.mae = all.err_abs / all.converged;
    m.rmse = std::sqrt(all.err_sq / all.converged);
  }
  if (n_ct) m.convergence_time_s = conv_time / n_ct;
  m.conformance.low_answers = all.low_answers;
  m.conformance.low_wrong = all.low_wrong;
  m.conformance.low_uncovered = all.low_uncovered;
  m.conformance.near_answers = all.near_answers;
  m.conformance.near_mae = Share(all.near_err, all.near_answers);
  if (all.windows) {
    const auto [lo, hi] = WilsonInterval(all.covered, all.windows);
    m.coverage_low = lo;
    m.coverage_high = hi;
  }
  m.road = ScoreRoad(r);
  return m;
}

namespace {

using J = nlohmann::ordered_json;
J OptJ(const std::optional<double>& v) { return v ? J(*v) : J(nullptr); }

}  // namespace

nlohmann::ordered_json ToJson(const JobMetrics& m) {
  J j;
  j["dataset"] = m.dataset;
  j["force"] = m.force;
  j["estimator"] = m.estimator;
  j["wheel"] = m.wheel;
  j["score"] = std::isnan(m.score) ? J(nullptr) : J(m.score);
  j["mae"] = OptJ(m.mae);
  j["rmse"] = OptJ(m.rmse);
  j["convergence_time_s"] = OptJ(m.convergence_time_s);
  j["availability"] = m.availability;
  j["accuracy"] = OptJ(m.accuracy);
  j["missed"] = OptJ(m.missed);
  j["failed"] = m.failed;
  j["honesty"] = OptJ(m.honesty);
  j["correct_abstention"] = OptJ(m.correct_abstention);
  j["overconfident"] = m.overconfident;
  j["classification"] = OptJ(m.classification);
  j["coverage"] = OptJ(m.coverage);
  j["coverage_low"] = OptJ(m.coverage_low);
  j["coverage_high"] = OptJ(m.coverage_high);
  j["windows"] = m.windows;
  j["interval_width"] = OptJ(m.interval_width);
  j["force_error_n"] = OptJ(m.force_error_n);
  j["conformance"] = {{"low_answers", m.conformance.low_answers}, {"low_wrong", m.conformance.low_wrong},
                      {"low_uncovered", m.conformance.low_uncovered}, {"near_answers", m.conformance.near_answers},
                      {"near_mae", OptJ(m.conformance.near_mae)}};
  j["road"] = ToJson(m.road);
  J segs = J::array();
  for (const auto& s : m.segments) {
    J o;
    o["road"] = s.road;
    o["true_mu"] = std::isnan(s.true_mu) ? J(nullptr) : J(s.true_mu);
    o["score"] = std::isnan(s.score) ? J(nullptr) : J(s.score);
    o["final_estimate"] = OptJ(s.final_estimate);
    o["mean_second_half"] = OptJ(s.mean_second_half);
    o["abs_error"] = OptJ(s.abs_error);
    o["rmse"] = OptJ(s.rmse);
    o["bias"] = OptJ(s.bias);
    o["convergence_time_s"] = OptJ(s.convergence_time_s);
    o["availability"] = s.availability;
    o["accuracy"] = OptJ(s.accuracy);
    o["missed"] = OptJ(s.missed);
    o["failed"] = s.failed;
    o["honesty"] = OptJ(s.honesty);
    o["correct_abstention"] = OptJ(s.correct_abstention);
    o["overconfident"] = s.overconfident;
    o["classification"] = OptJ(s.classification);
    o["coverage"] = OptJ(s.coverage);
    o["interval_width"] = OptJ(s.interval_width);
    o["force_error_n"] = OptJ(s.force_error_n);
    o["samples"] = s.samples;
    o["observable"] = s.observable;
    o["unobservable"] = s.unobservable;
    o["converged"] = s.converged;
    o["windows"] = s.windows;
    segs.push_back(o);
  }
  j["segments"] = segs;
  return j;
}

}  // namespace mubench
