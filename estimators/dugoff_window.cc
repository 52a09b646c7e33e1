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
  return {s.fz_n, s.fz_n * s.fz_n / (4.0 * lin), y, lin, 2.0 * lin / s.fz_n, fx, f, lin / s.fz_n, f / s.fz_n, s.t_s};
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
    sum += r * r;
  }
  return 0.5 * sum;
}

void DugoffWindow::GradientAndCurvature(double mu, double* gradient, double* curvature) const {
  double g = 0.0, c = 0.0;
  for (const auto& t : terms_) {
    if (mu >= t.breakpoint) continue;  // insensitive sample: zero Jacobian entry
    const double j = t.a - 2.0 * t.b * mu;
    const double r = mu * (t.a - t.b * mu) - t.y;
    g += r * j;
    c += j * j;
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
      cost += r * r;
      continue;
    }
    const double j = t.a - 2.0 * t.b * mu;
    const double r = mu * (t.a - t.b * mu) - t.y;
    cost += r * r;
    g += r * j;
    c += j * j;
  }
  *gradient = g;
  *curvature = c;
  return 0.5 * cost;
}

double DugoffWindow::LinearCost(double k) const {
  double sum = 0.0;
  for (const auto& t : terms_) sum += (k * t.lin - t.y) * (k * t.lin - t.y);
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
    lin_sum += (k * t.lin - t.y) * (k * t.lin - t.y);
    m = std::max(m, t.breakpoint);
  }
  s.mean_abs_error = abs_sum / static_cast<double>(terms_.size());
  s.linear_cost = 0.5 * lin_sum;
  s.max_breakpoint = m;
  return s;
}

}  // namespace mubench
