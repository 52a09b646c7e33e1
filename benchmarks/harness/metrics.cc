#include "benchmarks/harness/metrics.h"

#include <algorithm>
#include <cmath>

#include "core/friction_range.h"

namespace mubench {

namespace {

using C = ScoreConstants;

bool WithinBand(double mu, double truth) { return std::abs(mu - truth) <= std::max(0.05, 0.1 * truth); }

std::optional<double> Share(double num, double den) {
  if (!(den > 0)) return std::nullopt;
  return num / den;
}

std::optional<double> Finite(const std::optional<double>& v) { return v && std::isfinite(*v) ? v : std::nullopt; }

}  // namespace

PredictiveInterval IntervalOf(MuStatus status, const std::optional<double>& mu_in, const std::optional<double>& lower_in,
                              const std::optional<double>& upper_in) {
  const auto mu = Finite(mu_in), lower = Finite(lower_in), upper = Finite(upper_in);
  double l = kMuMin, u = kMuMax;
  if (status == MuStatus::kConverged && mu) {
    // The claimed interval, widened to hold the point.
    l = std::min(lower.value_or(*mu), *mu);
    u = std::max(upper.value_or(*mu), *mu);
  } else if (status == MuStatus::kLowerBound) {
    l = lower.value_or(kMuMin);
    u = upper.value_or(kMuMax);
    if (u < l) u = kMuMax;  // an upper end below the bound contradicts it: only the bound is claimed
  }
  l = ClipToFrictionRange(l);
  u = ClipToFrictionRange(u);
  if (u < l) u = l;
  return {l, u};
}

PredictiveInterval IntervalOf(const SampleRecord& x) { return IntervalOf(x.status, x.mu, x.mu_lower, x.mu_upper); }

IntervalScoreParts IntervalScoreOf(double lower, double upper, double truth, double alpha) {
  IntervalScoreParts p;
  p.width = upper - lower;
  if (truth < lower) p.below = 2.0 / alpha * (lower - truth);
  if (truth > upper) p.above = 2.0 / alpha * (truth - upper);
  return p;
}

double IntervalScore(double lower, double upper, double truth, double alpha) { return IntervalScoreOf(lower, upper, truth, alpha).total(); }

std::vector<double> SampleDurations(const std::vector<SampleRecord>& s) {
  std::vector<double> w(s.size(), 1.0);
  if (s.size() < 2) return w;
  // A gap longer than 2 x kMaxHalfGap is a pause of the log, not a sample's
  // duration: each side counts at most kMaxHalfGap of it.
  auto half = [](double gap) { return std::isfinite(gap) ? std::clamp(0.5 * gap, 0.0, ScoreConstants::kMaxHalfGapS) : 0.0; };
  for (std::size_t i = 0; i < s.size(); ++i) {
    const double before = i > 0 ? s[i].t - s[i - 1].t : 0.0, after = i + 1 < s.size() ? s[i + 1].t - s[i].t : 0.0;
    w[i] = half(before) + half(after);
  }
  return w;
}

double PinballLoss(double q, double y, double tau) { return y >= q ? tau * (y - q) : (1.0 - tau) * (q - y); }

std::array<double, kRoadClasses> ClassProbabilities(double lower, double upper) {
  std::array<double, kRoadClasses> p{};
  if (!(upper > lower)) {
    p[static_cast<std::size_t>(RoadClassIndex(lower))] = 1.0;
    return p;
  }
  for (std::size_t k = 0; k < p.size(); ++k) {
    const double a = std::max(lower, kRoadClassLower[k]), b = std::min(upper, kRoadClassUpper[k]);
    p[k] = std::max(0.0, b - a) / (upper - lower);
  }
  return p;
}

double RankedProbabilityScore(const std::array<double, kRoadClasses>& p, int true_class) {
  // Cumulative over the classes in friction order: ice, snow, wet, dry
  // (indices 3, 2, 1, 0 of the road_p order).
  double cum = 0, obs = 0, sum = 0;
  for (int k = kRoadClasses - 1; k > 0; --k) {
    cum += p[static_cast<std::size_t>(k)];
    obs += k == true_class ? 1.0 : 0.0;
    sum += (cum - obs) * (cum - obs);
  }
  return sum / (kRoadClasses - 1);
}

void ScoreTally::Add(const ScoreTally& o) {
  samples += o.samples;
  converged += o.converged;
  weight += o.weight;
  weight_converged += o.weight_converged;
  weight_failed += o.weight_failed;
  is_sum += o.is_sum;
  prior_sum += o.prior_sum;
  width_sum += o.width_sum;
  below_sum += o.below_sum;
  above_sum += o.above_sum;
  above_truth += o.above_truth;
  pinball_sum += o.pinball_sum;
  rps_sum += o.rps_sum;
  err_abs += o.err_abs;
  err_sq += o.err_sq;
  err_sum += o.err_sum;
  conv_width_sum += o.conv_width_sum;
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

std::pair<double, double> WilsonInterval(std::size_t k, std::size_t n, double z) {
  if (n == 0) return {0.0, 1.0};
  const double nn = static_cast<double>(n), p = static_cast<double>(k) / nn, z2 = z * z;
  const double centre = (p + z2 / (2 * nn)) / (1 + z2 / nn);
  const double half = z / (1 + z2 / nn) * std::sqrt(p * (1 - p) / nn + z2 / (4 * nn * nn));
  return {std::max(0.0, centre - half), std::min(1.0, centre + half)};
}

namespace {

void Fill(const ScoreTally& t, ScoreSummary& out) {
  out.samples = t.samples;
  out.converged = t.converged;
  out.windows = t.windows;
  out.availability = t.weight > 0 ? t.weight_converged / t.weight : 0;
  out.failed = t.weight > 0 ? t.weight_failed / t.weight : 0;
  out.interval_score = Share(t.is_sum, t.weight);
  out.is_width = Share(t.width_sum, t.weight);
  out.is_below = Share(t.below_sum, t.weight);
  out.is_above = Share(t.above_sum, t.weight);
  out.bound_above_truth = Share(t.above_truth, t.weight);
  out.pinball_lower = Share(t.pinball_sum, t.weight);
  out.road_class_rps = Share(t.rps_sum, t.weight);
  out.coverage = Share(static_cast<double>(t.covered), static_cast<double>(t.windows));
  out.interval_width = Share(t.conv_width_sum, static_cast<double>(t.converged));
  out.force_error_n = Share(t.force_error, static_cast<double>(t.force_errors));
  // Nothing scored (no sample with a known truth): no score, not 100.
  out.score = t.prior_sum > 0 ? 100.0 * (1.0 - t.is_sum / t.prior_sum) : NAN;
}

}  // namespace

JobMetrics Score(const JobResult& r) {
  JobMetrics m;
  m.dataset = r.dataset;
  m.force = r.force;
  m.estimator = r.estimator;
  m.wheel = r.wheel;
  std::vector<Segment> segs = r.segments;
  if (segs.empty() && !r.samples.empty()) segs.push_back({r.samples.front().t, r.samples.back().t, "all", r.samples.front().true_mu});
  const std::vector<double> dur = SampleDurations(r.samples);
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
    const PredictiveInterval iv = IntervalOf(r.samples[static_cast<std::size_t>(last_in_window)]);
    ScoreTally& t = tally[last_window_seg];
    ++t.windows;
    if (last_truth >= iv.lower - 1e-9 && last_truth <= iv.upper + 1e-9) ++t.covered;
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
    if (k == segs.size()) {
      // Between segments (a sample at the seam of two runs): a known truth
      // still counts, in the segment begun last before it.
      if (std::isnan(x.true_mu)) continue;
      k = 0;
      for (std::size_t q = 0; q < segs.size(); ++q)
        if (segs[q].start_s <= x.t) k = q;
    }
    if (x.fresh && x.force_error_n) {
      // Force errors belong to the segment of the fit (whether or not the truth is known).
      tally[k].force_error += *x.force_error_n;
      ++tally[k].force_errors;
    }
    const double truth = std::isnan(x.true_mu) ? segs[k].mu : x.true_mu;
    if (std::isnan(truth)) continue;
    ScoreTally& t = tally[k];
    const double w = dur[i];
    ++t.samples;
    t.weight += w;
    // The one rule: the interval score of the predictive interval, against the prior's.
    const PredictiveInterval iv = IntervalOf(x);
    const IntervalScoreParts is = IntervalScoreOf(iv.lower, iv.upper, truth);
    t.is_sum += w * is.total();
    t.width_sum += w * is.width;
    t.below_sum += w * is.below;
    t.above_sum += w * is.above;
    t.prior_sum += w * IntervalScore(kMuMin, kMuMax, truth);
    // Diagnostics.
    if (iv.lower > truth + 1e-9) t.above_truth += w;
    t.pinball_sum += w * PinballLoss(iv.lower, truth);
    std::array<double, kRoadClasses> p{};
    if (x.has_p)
      for (std::size_t c = 0; c < p.size(); ++c) p[c] = x.p[c];
    else
      p = ClassProbabilities(iv.lower, iv.upper);
    t.rps_sum += w * RankedProbabilityScore(p, RoadClassIndex(truth));
    const bool converged = x.status == MuStatus::kConverged && x.mu && std::isfinite(*x.mu);
    if (converged) {
      ++t.converged;
      t.weight_converged += w;
      const double e = *x.mu - truth;
      t.err_abs += std::abs(e);
      t.err_sq += e * e;
      t.err_sum += e;
      t.conv_width_sum += iv.upper - iv.lower;
      if (!std::isnan(x.utilisation) && x.utilisation < C::kObservable) {
        ++t.low_answers;
        t.low_wrong += std::abs(e) > 0.15;
        t.low_uncovered += truth < iv.lower - 1e-9 || truth > iv.upper + 1e-9;
      }
      if (!std::isnan(x.near_limit) && x.near_limit >= 0.2) ++t.near_answers, t.near_err += std::abs(e);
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
    } else {
      // Not converged: a stretch of converged answers inside the band has ended.
      extra[k].entered.reset();
      if (x.status != MuStatus::kLowerBound) t.weight_failed += w;
    }
  }
  close_window();

  ScoreTally all;
  std::size_t n_ct = 0;
  double conv_time = 0;
  for (std::size_t k = 0; k < segs.size(); ++k) {
    const ScoreTally& t = tally[k];
    SegmentMetrics s;
    s.road = segs[k].road;
    s.true_mu = segs[k].mu;
    Fill(t, s);
    if (t.converged) {
      s.final_estimate = extra[k].last;
      s.abs_error = t.err_abs / static_cast<double>(t.converged);
      s.rmse = std::sqrt(t.err_sq / static_cast<double>(t.converged));
      s.bias = t.err_sum / static_cast<double>(t.converged);
    }
    if (extra[k].n2) s.mean_second_half = extra[k].sum2 / static_cast<double>(extra[k].n2);
    s.convergence_time_s = extra[k].entered;
    if (s.convergence_time_s) conv_time += *s.convergence_time_s, ++n_ct;
    all.Add(t);
    m.segments.push_back(s);
  }
  Fill(all, m);
  if (all.converged) {
    m.mae = all.err_abs / static_cast<double>(all.converged);
    m.rmse = std::sqrt(all.err_sq / static_cast<double>(all.converged));
  }
  if (n_ct) m.convergence_time_s = conv_time / static_cast<double>(n_ct);
  m.conformance.low_answers = all.low_answers;
  m.conformance.low_wrong = all.low_wrong;
  m.conformance.low_uncovered = all.low_uncovered;
  m.conformance.near_answers = all.near_answers;
  m.conformance.near_mae = Share(all.near_err, static_cast<double>(all.near_answers));
  if (all.windows) {
    const auto [lo, hi] = WilsonInterval(all.covered, all.windows);
    m.coverage_low = lo;
    m.coverage_high = hi;
  }
  m.road = ScoreRoad(r);
  // Claims against their evidence, over every sample.
  double total = 0, claimed = 0, raised = 0, below = 0, wide = 0, car_w = 0, car_below = 0, truth_w = 0, wrong_w = 0;
  for (std::size_t i = 0; i < r.samples.size(); ++i) {
    const SampleRecord& x = r.samples[i];
    const double w = dur[i];
    total += w;
    claimed += x.status == MuStatus::kConverged ? w : 0.0;
    raised += x.claim_check == ClaimCheck::kPointBelowBound ? w : 0.0;
    below += x.claim_check == ClaimCheck::kBelowBound ? w : 0.0;
    wide += x.claim_check == ClaimCheck::kTooWide ? w : 0.0;
    if (std::isfinite(x.true_mu)) {
      truth_w += w;
      if (x.status == MuStatus::kConverged && x.mu && std::abs(*x.mu - x.true_mu) > kWrongClaimError) {
        wrong_w += w;
        ++m.wrong_claim_samples;
      }
    }
    if (std::isfinite(x.car_bound)) {
      car_w += w;
      car_below += IntervalOf(x).upper < x.car_bound ? w : 0.0;
    }
  }
  if (total > 0) {
    m.claimed_share = claimed / total;
    m.claim_point_below = raised / total;
    m.claim_below_bound = below / total;
    m.claim_too_wide = wide / total;
  }
  if (car_w > 0) m.below_car_bound = car_below / car_w;
  if (truth_w > 0) m.wrong_claims = wrong_w / truth_w;
  return m;
}

}  // namespace mubench
