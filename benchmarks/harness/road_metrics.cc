#include "benchmarks/harness/road_metrics.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include "core/quantile.h"

namespace mubench {

namespace {

using C = RoadConstants;

bool NearLimit(double mu) {
  for (int i = 0; i < kRoadClasses - 1; ++i)
    if (std::abs(mu - kRoadClassLower[static_cast<std::size_t>(i)]) < C::kLimitMargin) return true;
  return false;
}

std::optional<double> Median(std::vector<double> v) {
  if (v.empty()) return std::nullopt;
  return Quantile(v, 0.5);
}

std::optional<double> Share(std::size_t k, std::size_t n) {
  if (!n) return std::nullopt;
  return static_cast<double>(k) / static_cast<double>(n);
}

}  // namespace

RoadMetrics ScoreRoad(const JobResult& r) {
  RoadMetrics m;
  const auto& x = r.samples;
  const std::size_t n = x.size();
  if (n == 0) return m;
  // Detection events: a confirmed change test, or a move between two classes.
  std::vector<char> event(n, 0);
  int last_state = -1;
  for (std::size_t i = 0; i < n; ++i) {
    const int s = x[i].road_state;
    if (x[i].road_change || (s >= 0 && last_state >= 0 && s != last_state)) event[i] = 1;
    if (s >= 0) last_state = s;
  }
  // True changes of class.
  std::vector<std::size_t> changes;
  for (std::size_t i = 1; i < n; ++i)
    if (std::isfinite(x[i].true_mu) && std::isfinite(x[i - 1].true_mu) && RoadClassIndex(x[i].true_mu) != RoadClassIndex(x[i - 1].true_mu))
      changes.push_back(i);
  std::vector<double> delays_s, delays_m, estimates_s, holdovers;
  std::vector<char> detection(n, 0);  // the events taken as a change's detection
  for (std::size_t k = 0; k < changes.size(); ++k) {
    const std::size_t c = changes[k], end = k + 1 < changes.size() ? changes[k + 1] : n;
    const double old_mu = x[c - 1].true_mu, new_mu = x[c].true_mu;
    const int old_class = RoadClassIndex(old_mu);
    ++m.changes;
    // Hold-over.
    std::size_t h = c;
    while (h < end && x[h].status == MuStatus::kConverged && x[h].mu && std::abs(*x[h].mu - old_mu) < std::abs(*x[h].mu - new_mu)) ++h;
    holdovers.push_back(x[h < end ? h : end - 1].t - x[c].t);
    std::size_t onset = c;
    while (onset < end && !(x[onset].true_use > C::kOnset)) ++onset;
    if (onset == end) continue;
    ++m.observable_changes;
    const bool is_long = x[end - 1].t - x[c].t >= C::kLongS;
    std::size_t d = c;
    while (d < end && !(event[d] && x[d].road_state != old_class)) ++d;
    if (d < end) detection[d] = 1;
    std::size_t e = onset;
    while (e < end && !(x[e].status == MuStatus::kConverged && x[e].mu && std::abs(*x[e].mu - new_mu) <= C::kEstimateTolerance)) ++e;
    if (is_long) {
      ++m.long_changes;
    } else {
      ++m.short_changes;
    }
    if (d < end) {
      const double delay = std::max(0.0, x[d].t - x[onset].t);
      delays_s.push_back(delay);
      double dist = 0;
      for (std::size_t i = onset + 1; i <= d; ++i)
        if (std::isfinite(x[i].speed_mps)) dist += std::abs(x[i].speed_mps) * (x[i].t - x[i - 1].t);
      delays_m.push_back(dist);
      if (is_long && delay <= C::kDetectGoalS) ++m.long_detected;
      if (!is_long) ++m.short_detected;
    }
    if (e < end) {
      estimates_s.push_back(x[e].t - x[onset].t);
      if (is_long && x[e].t - x[onset].t <= C::kEstimateGoalS) ++m.long_estimated;
    }
  }
  m.delay_s = Median(delays_s);
  m.delay_m = Median(delays_m);
  m.estimate_s = Median(estimates_s);
  m.holdover_s = Median(holdovers);
  if (!holdovers.empty()) m.holdover_max_s = *std::max_element(holdovers.begin(), holdovers.end());
  // False changes: events outside the grace time after each true change.
  {
    std::size_t next = 0;
    double last_change_t = -1e300;
    for (std::size_t i = 0; i < n; ++i) {
      while (next < changes.size() && changes[next] <= i) last_change_t = x[changes[next++]].t;
      if (!std::isfinite(x[i].true_mu)) continue;
      if (x[i].t - last_change_t <= C::kGraceS) continue;
      if (i > 0) m.uniform_s += x[i].t - x[i - 1].t;
      if (event[i] && !detection[i]) ++m.false_changes;
    }
    if (m.uniform_s > 0) m.false_per_10min = static_cast<double>(m.false_changes) * 600.0 / m.uniform_s;
  }
  // Road state and the probabilities, over observable samples away from a class limit.
  double brier = 0;
  std::size_t brier_n = 0;
  for (const auto& s : x) {
    if (!std::isfinite(s.true_mu) || NearLimit(s.true_mu)) continue;
    if (!(s.utilisation >= 0.6)) continue;  // the score's observable samples (ScoreConstants::kObservable)
    const int truth = RoadClassIndex(s.true_mu);
    ++m.state_samples;
    if (s.road_state == truth) ++m.state_right;
    if (s.has_p) {
      double b = 0;
      for (int c = 0; c < kRoadClasses; ++c) {
        const double d = static_cast<double>(s.p[static_cast<std::size_t>(c)]) - (c == truth ? 1.0 : 0.0);
        b += d * d;
      }
      brier += b;
      ++brier_n;
    }
  }
  m.state_accuracy = Share(m.state_right, m.state_samples);
  if (brier_n) m.brier = brier / static_cast<double>(brier_n);
  // Grip warnings against the truth's utilisation.
  for (const auto& s : x) {
    // Only where the estimator's input gives the friction in use can it warn.
    if (!std::isfinite(s.true_use) || !std::isfinite(s.mu_used)) continue;
    if (s.true_use >= C::kWarnRight) {
      ++m.critical;
      if (s.warning) ++m.critical_warned;
    }
    if (!s.warning) continue;
    ++m.warnings;
    if (s.true_use >= C::kWarnRight) ++m.warnings_right;
    if (s.true_use < C::kWarnFalse) ++m.warnings_false;
  }
  m.warn_right_share = Share(m.warnings_right, m.warnings);
  m.warn_false_share = Share(m.warnings_false, m.warnings);
  m.critical_warned_share = Share(m.critical_warned, m.critical);
  return m;
}

nlohmann::ordered_json ToJson(const RoadMetrics& m) {
  using J = nlohmann::ordered_json;
  auto opt = [](const std::optional<double>& v) { return v ? J(*v) : J(nullptr); };
  J j;
  j["changes"] = m.changes;
  j["observable_changes"] = m.observable_changes;
  j["long_changes"] = m.long_changes;
  j["long_detected_1s"] = m.long_detected;
  j["long_estimated_2s"] = m.long_estimated;
  j["short_changes"] = m.short_changes;
  j["short_detected"] = m.short_detected;
  j["delay_s"] = opt(m.delay_s);
  j["delay_m"] = opt(m.delay_m);
  j["estimate_s"] = opt(m.estimate_s);
  j["holdover_s"] = opt(m.holdover_s);
  j["holdover_max_s"] = opt(m.holdover_max_s);
  j["false_changes"] = m.false_changes;
  j["uniform_s"] = m.uniform_s;
  j["false_per_10min"] = opt(m.false_per_10min);
  j["state_samples"] = m.state_samples;
  j["state_accuracy"] = opt(m.state_accuracy);
  j["brier"] = opt(m.brier);
  j["warnings"] = m.warnings;
  j["warn_right"] = opt(m.warn_right_share);
  j["warn_false"] = opt(m.warn_false_share);
  j["critical"] = m.critical;
  j["critical_warned"] = opt(m.critical_warned_share);
  return j;
}

}  // namespace mubench
