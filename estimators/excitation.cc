#include "estimators/excitation.h"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "core/quantile.h"

namespace mubench {

void ExcitationOptions::Bind(OptionBinder& b) {
  b.Add("excitation", &enabled, "judge excitation from the data; false runs the seed's test only (zero Jacobian)");
  b.Add("min_force_ratio", &min_force_ratio, "median |Fy|/Fz of the top samples needed: a real lateral force, not noise (1)");
  b.Add("min_lateral_share", &min_lateral_share, "median |Fy|/|F| of the top samples needed: the lateral force dominates (1)");
  b.Add("top_fraction", &top_fraction, "share of samples, by slip demand C|tan a|/Fz, that the plateau test looks at");
  b.Add("min_top_samples", &min_top_samples, "at least this many samples in that share");
  b.Add("max_plateau_slope", &max_plateau_slope, "largest local force slope, relative to the initial slope, that counts as the plateau (1)");
  b.Add("min_plateau_slope", &min_plateau_slope, "lowest slope ratio (lower confidence bound) a tire curve can have; below it the slope is a relaxation loop (1)");
  b.Add("confidence_z", &confidence_z, "one-sided normal quantile of the slope's upper confidence bound");
  b.Add("correlation_samples", &correlation_samples, "consecutive samples per independent residual (inflates the slope's standard error)");
  b.Add("bend", &bend, "interval's upper end: utilisation at least 1 - bend sqrt(slope ratio) (Dugoff: 0.5)");
  b.Add("sliding_floor", &sliding_floor, "interval's upper end: utilisation taken as at most this at the plateau (sliding / peak force)");
  b.Add("past_peak_floor", &past_peak_floor, "interval's upper end: utilisation taken as at most this where the slope is significantly negative (past the peak)");
  b.Add("bound_quantile", &bound_quantile, "quantile of |F|/Fz reported as the lower bound");
  b.Add("online_memory", &online_memory, "online estimators: usable samples the excitation test looks back over");
  b.Add("online_assess_every", &online_assess_every, "online estimators: samples between two runs of the excitation test");
}

bool ExcitationOptions::IsValid(std::string* error) const {
  auto fail = [&](const std::string& m) {
    if (error) *error = m;
    return false;
  };
  if (!(min_force_ratio >= 0 && min_force_ratio < 1)) return fail("min_force_ratio must be in [0, 1)");
  if (!(min_lateral_share >= 0 && min_lateral_share <= 1)) return fail("min_lateral_share must be in [0, 1]");
  if (!(top_fraction > 0 && top_fraction <= 1)) return fail(fmt::format("top_fraction must be in (0, 1], found {}", top_fraction));
  if (min_top_samples < 3) return fail("min_top_samples must be at least 3");
  if (!(max_plateau_slope > 0 && max_plateau_slope <= 1)) return fail(fmt::format("max_plateau_slope must be in (0, 1], found {}", max_plateau_slope));
  if (!(confidence_z >= 0 && confidence_z <= 10)) return fail("confidence_z must be in [0, 10]");
  if (!(min_plateau_slope >= -100 && min_plateau_slope <= 0)) return fail("min_plateau_slope must be in [-100, 0]");
  if (!(correlation_samples >= 1 && correlation_samples <= 1e4)) return fail("correlation_samples must be in [1, 10000]");
  if (!(bend >= 0 && bend <= 1)) return fail("bend must be in [0, 1]");
  if (!(sliding_floor > 0 && sliding_floor <= 1)) return fail("sliding_floor must be in (0, 1]");
  if (!(past_peak_floor > 0 && past_peak_floor <= 1)) return fail("past_peak_floor must be in (0, 1]");
  if (!(bound_quantile > 0 && bound_quantile <= 1)) return fail("bound_quantile must be in (0, 1]");
  if (online_memory < 1) return fail("online_memory must be at least 1");
  if (online_assess_every < 1) return fail("online_assess_every must be at least 1");
  return true;
}

double ExcitationVerdict::Clamp(double mu) const {
  if (!std::isfinite(mu)) return mu;
  double m = std::max(mu, mu_lower);
  if (std::isfinite(mu_upper)) m = std::min(m, mu_upper);
  return m;
}

double WindowLowerBound(const DugoffWindow& w, double q, double noise_n) {
  if (w.empty()) return 0.0;
  std::vector<double> u;
  u.reserve(w.size());
  for (const auto& t : w.terms()) u.push_back((std::hypot(t.y, t.fx) - 2.0 * noise_n) / t.a);
  return std::max(0.0, QuantileInPlace(u, q));
}

ExcitationVerdict AssessWindow(const DugoffWindow& w, double k_hat, double fit_cost, const ExcitationOptions& o) {
  ExcitationVerdict v;
  const double rms = w.empty() ? 0.0 : std::sqrt(2.0 * fit_cost / static_cast<double>(w.size()));
  v.mu_lower = WindowLowerBound(w, o.bound_quantile, std::isfinite(rms) ? rms : 0.0);
  const auto& terms = w.terms();
  const std::size_t n = terms.size();
  if (n < static_cast<std::size_t>(o.min_top_samples)) return v;
  // Normalised coordinates: X = lin / Fz (the linear tire's force ratio) and
  // Y = |F| / Fz (combined). The top samples are those of largest X: ranking
  // by Y would select on the response and flatten the slope by itself.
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
    // The combined force: where traction or braking grows, the lateral force
    // alone flattens without the tire being at its limit.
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
  // The force test is lateral: braking on a straight road is no cornering.
  v.force_ratio = QuantileInPlace(lateral, 0.5);
  v.lateral_share = QuantileInPlace(share, 0.5);
  // The tire's own initial slope: median Y/X of the samples whose slip demand
  // X is 5-30 % of the top samples' median force ratio (where a linear tire's
  // force would be that share of the top force: small slip, whatever the top
  // samples' own slip; load, wear and pressure move it off nominal).
  // Selected by X, not by each sample's force (selecting on the response
  // biases the ratio), and clamped to [0.5, 1.1]: softer than nominal is
  // common, much stiffer is not, and a high k would fake a plateau.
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
  // Upper end of the interval from the top combined force ratio: at slope
  // ratio rho a tire uses at least 1 - bend sqrt(rho) of its grip.
  std::vector<double> comb;
  comb.reserve(n);
  for (const auto& t : terms) comb.push_back(std::hypot(t.y, t.fx) / t.a);
  const double f_top = QuantileInPlace(comb, o.bound_quantile);
  const double rho = std::clamp(v.plateau_slope_upper, 0.0, 1.0);
  double u_min = std::min(o.sliding_floor, 1.0 - o.bend * std::sqrt(rho));
  if (v.plateau_slope_upper < 0) u_min = std::min(u_min, o.past_peak_floor);  // past the peak: sliding, maybe well below it
  if (u_min > 0) v.mu_upper = std::max(v.mu_lower, f_top / u_min);
  v.determined = v.force_ratio >= o.min_force_ratio && v.lateral_share >= o.min_lateral_share &&
                 v.plateau_slope_upper <= o.max_plateau_slope && v.plateau_slope_lower >= o.min_plateau_slope &&
                 std::isfinite(v.mu_upper);
  return v;
}

OnlineExcitation::OnlineExcitation(const ExcitationOptions& o) : o_(o), ring_(static_cast<std::size_t>(o.online_memory)) {}

void OnlineExcitation::Reset() {
  next_ = size_ = 0;
  since_ = 0;
  has_verdict_ = false;
  verdict_ = ExcitationVerdict{};
}

void OnlineExcitation::Add(const DugoffTerm& t) {
  ring_[next_] = t;
  next_ = (next_ + 1) % ring_.size();
  size_ = std::min(size_ + 1, ring_.size());
  ++since_;
}

void OnlineExcitation::Assess(double mu_hat, double k_hat) {
  since_ = 0;
  window_.Clear();
  for (std::size_t i = 0; i < size_; ++i) window_.AddTerm(ring_[(next_ + ring_.size() - size_ + i) % ring_.size()]);
  has_verdict_ = true;
  verdict_ = AssessWindow(window_, k_hat, window_.Cost(mu_hat, k_hat), o_);
}

}  // namespace mubench
