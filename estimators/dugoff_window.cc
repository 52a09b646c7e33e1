#include "estimators/dugoff_window.h"

#include <algorithm>
#include <cmath>

namespace mubench {

DugoffTerm DugoffWindow::TermOf(const TireSample& s) {
  const double t = std::tan(s.alpha_rad);
  const double lin = s.c_alpha_n_per_rad * std::abs(t);
  const double y = t > 0 ? -s.fy_n : s.fy_n, fx = std::abs(s.fx_n);
  // hypot(y, 0) is |y| exactly; most sources have no Fx, and hypot is slow.
  const double f = fx == 0.0 ? std::abs(y) : std::hypot(y, fx);
  DugoffTerm term{s.fz_n, s.fz_n * s.fz_n / (4.0 * lin), y, lin, 2.0 * lin / s.fz_n, fx, f, lin / s.fz_n, f / s.fz_n, s.t_s};
  // Errors in variables (docs/estimators.md, "The source's uncertainty"):
  // d lin / d alpha = C sec^2 alpha; x = lin / Fz moves with the load too.
  // Against the model, the slip angle's error counts through the curve's
  // slope d y / d lin, which is lambda^2 where the force is below the linear
  // tire's (y / lin = 2 lambda - lambda^2, Dugoff) and 1 on the linear branch.
  const auto var = [](double v) { return std::isfinite(v) && v > 0 ? v : 0.0; };
  const double va = var(s.var_alpha_rad2), vfz = var(s.var_fz_n2), vfy = var(s.var_fy_n2);
  if (va > 0 || vfz > 0 || vfy > 0) {
    const double dlin = s.c_alpha_n_per_rad * (1.0 + t * t);
    const double r = lin > 0 ? std::clamp(y / lin, 0.0, 1.0) : 1.0;
    const double lambda = 1.0 - std::sqrt(1.0 - r);
    const double slope = lambda * lambda * dlin;
    term.var_x = (dlin * dlin * va + term.x * term.x * vfz) / (s.fz_n * s.fz_n);
    term.var_f = vfy + slope * slope * va + term.f_ratio * term.f_ratio * vfz;
  }
  return term;
}

void DugoffWindow::ApplyWeights() {
  if (terms_.empty()) return;
  double inv_sum = 0.0;
  for (const auto& t : terms_) {
    if (!(t.var_f > 0)) {
      for (auto& u : terms_) u.w = 1.0;
      return;
    }
    inv_sum += 1.0 / t.var_f;
  }
  const double v_h = static_cast<double>(terms_.size()) / inv_sum;
  for (auto& t : terms_) t.w = std::clamp(v_h / t.var_f, 1.0 / kMaxWeightRatio, kMaxWeightRatio);
}

void DugoffWindow::Add(const TireSample& s) { terms_.push_back(TermOf(s)); }

double DugoffWindow::Model(const DugoffTerm& t, double mu, double k) {
  if (mu >= k * t.breakpoint) return k * t.lin;
  return mu * (t.a - t.b * mu / k);
}

double DugoffWindow::ModelDmu(const DugoffTerm& t, double mu, double k) {
  if (mu >= k * t.breakpoint) return 0.0;
  return t.a - 2.0 * t.b * mu / k;
}

double DugoffWindow::ModelDk(const DugoffTerm& t, double mu, double k) {
  if (mu >= k * t.breakpoint) return t.lin;
  return t.b * mu * mu / (k * k);
}

double DugoffWindow::Cost(double mu, double k) const {
  double sum = 0.0;
  for (const auto& t : terms_) {
    const double r = Model(t, mu, k) - t.y;
    sum += t.w * r * r;
  }
  return 0.5 * sum;
}

void DugoffWindow::GradientAndCurvature(double mu, double* gradient, double* curvature) const {
  double g = 0.0, c = 0.0;
  for (const auto& t : terms_) {
    if (mu >= t.breakpoint) continue;  // insensitive sample: zero Jacobian entry
    const double j = t.a - 2.0 * t.b * mu;
    const double r = mu * (t.a - t.b * mu) - t.y;
    g += t.w * r * j;
    c += t.w * j * j;
  }
  *gradient = g;
  *curvature = c;
}

double DugoffWindow::CostGradientCurvature(double mu, double* gradient, double* curvature) const {
  // One sequential sum of each: LM's stopping rule (the cost no longer
  // decreases, relative 1e-15) acts at the level of rounding, so summing in
  // another order (partial sums, SIMD lanes) moves where it stops and the
  // solution by up to ~1e-9; the seed's results are kept to the last bit.
  double cost = 0.0, g = 0.0, c = 0.0;
  for (const auto& t : terms_) {
    if (mu >= t.breakpoint) {
      const double r = t.lin - t.y;
      cost += t.w * r * r;
      continue;
    }
    const double j = t.a - 2.0 * t.b * mu;
    const double r = mu * (t.a - t.b * mu) - t.y;
    cost += t.w * r * r;
    g += t.w * r * j;
    c += t.w * j * j;
  }
  *gradient = g;
  *curvature = c;
  return 0.5 * cost;
}

double DugoffWindow::LinearCost(double k) const {
  double sum = 0.0;
  for (const auto& t : terms_) sum += t.w * (k * t.lin - t.y) * (k * t.lin - t.y);
  return 0.5 * sum;
}

double DugoffWindow::MeanAbsError(double mu, double k) const {
  if (terms_.empty()) return 0.0;
  double sum = 0.0;
  for (const auto& t : terms_) sum += std::abs(Model(t, mu, k) - t.y);
  return sum / static_cast<double>(terms_.size());
}

double DugoffWindow::MaxBreakpoint() const {
  double m = 0.0;
  for (const auto& t : terms_) m = std::max(m, t.breakpoint);
  return m;
}

DugoffWindow::FitSummary DugoffWindow::Summarise(double mu, double k) const {
  FitSummary s;
  if (terms_.empty()) return s;
  double abs_sum = 0.0, lin_sum = 0.0, m = 0.0;
  for (const auto& t : terms_) {
    abs_sum += std::abs(Model(t, mu, k) - t.y);
    lin_sum += t.w * (k * t.lin - t.y) * (k * t.lin - t.y);
    m = std::max(m, t.breakpoint);
  }
  s.mean_abs_error = abs_sum / static_cast<double>(terms_.size());
  s.linear_cost = 0.5 * lin_sum;
  s.max_breakpoint = m;
  return s;
}

}  // namespace mubench
