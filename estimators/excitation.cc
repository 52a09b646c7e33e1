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
  b.Add("errors_in_variables", &errors_in_variables, "correct the plateau slope for the source's slip-angle variance (regression dilution) and require min_slip_reliability");
  b.Add("min_slip_reliability", &min_slip_reliability, "with errors_in_variables: least share of the top samples' spread in slip demand that is not the source's slip-angle uncertainty");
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
  if (!(min_slip_reliability >= 0 && min_slip_reliability < 1)) return fail("min_slip_reliability must be in [0, 1)");
  if (online_memory < 1) return fail("online_memory must be at least 1");
  if (online_assess_every < 1) return fail("online_assess_every must be at least 1");
  return true;
}

bool ExcitationVerdict::Disagrees(double mu) const {
  return std::isfinite(mu) && std::isfinite(mu_upper) && mu > mu_upper * (1.0 + kDisagreeTolerance);
}

double ExcitationVerdict::Clamp(double mu) const {
  if (!std::isfinite(mu)) return mu;
  double m = std::max(mu, mu_lower);
  if (std::isfinite(mu_upper)) m = std::min(m, mu_upper);
  return m;
}

double FitNoise(double fit_cost, std::size_t n) {
  const double rms = n == 0 ? 0.0 : std::sqrt(2.0 * fit_cost / static_cast<double>(n));
  return std::isfinite(rms) ? rms : 0.0;
}

double LowerBoundOf(const DugoffTerm* terms, std::size_t n, double q, double noise_n, ExcitationWorkspace& ws) {
  if (n == 0) return 0.0;
  ws.quantile.Start(n, q);
  const double noise2 = 2.0 * noise_n;
  for (std::size_t i = 0; i < n; ++i) ws.quantile.Push((terms[i].f - noise2) / terms[i].a);
  return std::max(0.0, ws.quantile.Value());
}

double WindowLowerBound(const DugoffWindow& w, double q, double noise_n) {
  ExcitationWorkspace ws;
  return LowerBoundOf(w.terms().data(), w.size(), q, noise_n, ws);
}

ExcitationVerdict AssessWindow(const DugoffWindow& w, double k_hat, double fit_cost, const ExcitationOptions& o) {
  ExcitationWorkspace ws;
  const double mu_lower = LowerBoundOf(w.terms().data(), w.size(), o.bound_quantile, FitNoise(fit_cost, w.size()), ws);
  return AssessTerms(w.terms().data(), w.size(), k_hat, mu_lower, o, ws);
}

ExcitationVerdict AssessTerms(const DugoffTerm* terms, std::size_t n, double k_hat, double mu_lower, const ExcitationOptions& o,
                              ExcitationWorkspace& ws) {
  ExcitationVerdict v;
  v.mu_lower = mu_lower;
  if (n < static_cast<std::size_t>(o.min_top_samples)) return v;
  // Normalised coordinates: X = lin / Fz (the linear tire's force ratio) and
  // Y = |F| / Fz (combined). The top samples are those of largest X: ranking
  // by Y would select on the response and flatten the slope by itself.
  auto& by_x = ws.by_x;
  by_x.resize(n);
  for (std::size_t i = 0; i < n; ++i) by_x[i] = {terms[i].x, static_cast<std::uint32_t>(i)};
  std::size_t n_top = std::max<std::size_t>(static_cast<std::size_t>(o.min_top_samples),
                                            static_cast<std::size_t>(std::ceil(o.top_fraction * static_cast<double>(n))));
  n_top = std::min(n_top, n);
  std::nth_element(by_x.begin(), by_x.begin() + static_cast<long>(n_top - 1), by_x.end(),
                   [](const auto& x, const auto& y) { return x.first > y.first; });
  auto &ys = ws.ys, &lateral = ws.lateral, &share = ws.share;
  ys.resize(n_top);
  lateral.resize(n_top);
  share.resize(n_top);
  double mx = 0, my = 0, var_x = 0;
  for (std::size_t j = 0; j < n_top; ++j) {
    const DugoffTerm& t = terms[by_x[j].second];
    var_x += t.var_x;
    // The combined force: where traction or braking grows, the lateral force
    // alone flattens without the tire being at its limit.
    ys[j] = t.f_ratio;
    lateral[j] = t.y / t.a;
    share[j] = t.f > 0 ? t.y / t.f : 0.0;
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
  const double x_lo = 0.05 * y_top, x_hi = 0.3 * y_top;
  auto& low = ws.low;
  low.clear();
  for (std::size_t i = 0; i < n; ++i) {
    const DugoffTerm& t = terms[i];
    if (t.lin > 0 && t.x >= x_lo && t.x <= x_hi) low.push_back(t.y / t.lin);
  }
  const double k = std::clamp(low.size() >= 20 ? QuantileInPlace(low, 0.5) : k_hat, kMinInitialSlope, kMaxInitialSlope);
  v.stiffness_seen = k;
  if (!(sxx > 0) || !(k > 0)) return v;
  // Errors in variables: the source's slip-angle uncertainty is part of the
  // top samples' spread in x, and flattens the least-squares slope by the
  // reliability ratio (regression dilution); a plateau seen only within that
  // uncertainty is no plateau. Without variances (truth, measured) var_x = 0
  // and the reliability is exactly 1.
  // Reported always; applied with errors_in_variables (off by default: the
  // observers' variance is mostly slow error, which moves every top sample
  // alike and flattens nothing; docs/estimators.md has the measurement).
  v.slip_reliability = var_x > 0 ? 1.0 - var_x / sxx : 1.0;
  const double dilution = o.errors_in_variables ? std::max(v.slip_reliability, kMinDilution) : 1.0;
  const double slope = sxy / sxx;
  double sse = 0;
  for (std::size_t j = 0; j < n_top; ++j) {
    const double r = ys[j] - my - slope * (by_x[j].first - mx);
    sse += r * r;
  }
  const double dof = std::max(1.0, static_cast<double>(n_top) - 2.0);
  const double se = std::sqrt(sse / dof / sxx * o.correlation_samples);
  v.plateau_slope = slope / dilution / k;
  v.plateau_slope_upper = (slope + o.confidence_z * se) / dilution / k;
  v.plateau_slope_lower = (slope - o.confidence_z * se) / dilution / k;
  // Upper end of the interval from the top combined force ratio: at slope
  // ratio rho a tire uses at least 1 - bend sqrt(rho) of its grip.
  ws.quantile.Start(n, o.bound_quantile);
  for (std::size_t i = 0; i < n; ++i) ws.quantile.Push(terms[i].f_ratio);
  const double f_top = ws.quantile.Value();
  const double rho = std::clamp(v.plateau_slope_upper, 0.0, 1.0);
  double u_min = std::min(o.sliding_floor, 1.0 - o.bend * std::sqrt(rho));
  if (v.plateau_slope_upper < 0) u_min = std::min(u_min, o.past_peak_floor);  // past the peak: sliding, maybe well below it
  if (u_min > 0) v.mu_upper = std::max(v.mu_lower, f_top / u_min);
  v.determined = v.force_ratio >= o.min_force_ratio && v.lateral_share >= o.min_lateral_share &&
                 v.plateau_slope_upper <= o.max_plateau_slope && v.plateau_slope_lower >= o.min_plateau_slope &&
                 (!o.errors_in_variables || v.slip_reliability >= o.min_slip_reliability) && std::isfinite(v.mu_upper);
  return v;
}

OnlineExcitation::OnlineExcitation(const ExcitationOptions& o)
    : o_(o), memory_(static_cast<std::size_t>(o.online_memory)), ring_(2 * memory_) {}

void OnlineExcitation::Reset() {
  next_ = size_ = 0;
  since_ = 0;
  has_verdict_ = false;
  verdict_ = ExcitationVerdict{};
}

void OnlineExcitation::Assess(double mu_hat, double k_hat) {
  since_ = 0;
  has_verdict_ = true;
  const DugoffTerm* terms = this->terms();
  double cost = 0.0;  // the window's cost at the estimate, summed in time order (DugoffWindow::Cost)
  for (std::size_t i = 0; i < size_; ++i) {
    const double r = DugoffWindow::Model(terms[i], mu_hat, k_hat) - terms[i].y;
    cost += r * r;
  }
  const double mu_lower = LowerBoundOf(terms, size_, o_.bound_quantile, FitNoise(0.5 * cost, size_), ws_);
  verdict_ = AssessTerms(terms, size_, k_hat, mu_lower, o_, ws_);
}

}  // namespace mubench
