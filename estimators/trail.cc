#include "estimators/trail.h"

#include <algorithm>
#include <chrono>
#include <cmath>

#include <Eigen/Dense>
#include <fmt/format.h>

#include "core/error.h"
#include "core/magic_formula.h"

namespace mubench {

namespace {

constexpr double kRefLoadN = 4000.0;  // the load tau refers to
constexpr double kMaxNoise = 4.0;     // noise sigmas off the largest |F| of a window for its bound

// The brush tire at one sample: value and derivatives in (mu, k, tau).
struct BrushEval {
  double y, m;
  double dy[4], dm[4];
  double util;  // 1 - (1 - min(theta, 1))^3
};

BrushEval EvalLateral(const TrailShape& shape, double fz, double x, double mu, double k, double tau);

// rx = |Fx| / Fz: traction or braking takes that share of the grip first, so
// the lateral tire works with mu_y = sqrt(mu^2 - rx^2) (the friction circle).
BrushEval Eval(const TrailShape& shape, double fz, double x, double mu_total, double k, double tau, double rx) {
  BrushEval e{};
  const double floor = 1e-3 * mu_total;
  const double mu = rx > 0 ? std::sqrt(std::max(mu_total * mu_total - rx * rx, floor * floor)) : mu_total;
  const double dmu = rx > 0 && mu > floor ? mu_total / mu : (rx > 0 ? 0.0 : 1.0);  // d mu_y / d mu
  e = EvalLateral(shape, fz, x, mu, k, tau);
  e.dy[0] *= dmu;
  e.dm[0] *= dmu;
  return e;
}

BrushEval EvalLateral(const TrailShape& shape, double fz, double x, double mu, double k, double tau) {
  BrushEval e{};
  const double t0 = tau * std::sqrt(fz / kRefLoadN);
  const double th = k * x / (3.0 * mu);
  if (!shape.magic_formula && th >= 1.0) {
    e.y = mu * fz;
    e.dy[0] = fz;
    e.util = 1.0;
    return e;  // full sliding: no moment, no dependence on k or tau
  }
  double g, gp, h, hp;
  shape.At(th, &g, &gp, &h, &hp);
  e.y = mu * fz * g;
  e.dy[0] = fz * (g - th * gp);
  e.dy[1] = mu * fz * gp * th / k;
  e.m = 3.0 * t0 * mu * fz * h;
  e.dm[0] = 3.0 * t0 * fz * (h - th * hp);
  e.dm[1] = 3.0 * t0 * mu * fz * hp * th / k;
  e.dm[2] = e.m / tau;
  e.util = shape.magic_formula && th >= shape.theta_peak ? 1.0 : g;
  return e;
}

// Residuals of one term, each divided by its channel's noise scale, with
// their Jacobian rows; calls f(residual, row) for each.
// Parameters: 0 mu, 1 k, 2 tau, 3 the column friction at the axle (N m).
template <class F>
void Residuals(const TrailShape& shape, const TrailTerm& t, const double* p, double sf, double sm, F&& f) {
  const double mu = p[0], k = p[1], tau = p[2];
  const BrushEval a = Eval(shape, t.fz, t.x, mu, k, tau, t.rx);
  double row[4];
  for (int j = 0; j < 4; ++j) row[j] = a.dy[j] / sf;
  f((a.y - t.y) / sf, row, 0);
  if (!t.axle) {
    for (int j = 0; j < 4; ++j) row[j] = a.dm[j] / sm;
    f((a.m - t.m) / sm, row, 1);
    return;
  }
  const BrushEval b = Eval(shape, t.fz_p, t.x_p, mu, k, tau, 0.0);
  for (int j = 0; j < 4; ++j) row[j] = b.dy[j] / sf;
  f((b.y - t.y_p) / sf, row, 0);
  for (int j = 0; j < 3; ++j) row[j] = (t.sign * a.dm[j] + t.sign_p * b.dm[j]) / sm;
  // The column friction opposes the steering: the moment read through the
  // column is the tires' less F tanh(rate / w) (datasets/steering.h inverted).
  row[3] = -t.fric / sm;
  f((t.sign * a.m + t.sign_p * b.m - p[3] * t.fric - t.m) / sm, row, 1);
}

}  // namespace

TrailShape TrailShape::Of(const TrailOptions& o) {
  TrailShape s;
  s.magic_formula = o.shape == "magic_formula";
  s.c = o.mf_c;
  s.e = o.mf_e;
  s.ct = o.mf_trail_c;
  s.et = o.mf_trail_e;
  if (s.magic_formula) {
    // The peak of sin(C atan(w(u))): u_peak, at theta = C u_peak / 3 (B a =
    // 3 theta / C when B C D is the brush's stiffness k C_alpha); the trail's
    // cos(C_t atan(w_t(B_t s))) is 0 at s = mf_trail_zero, s = theta / theta_peak.
    s.theta_peak = s.c * MagicFormulaTire::PeakArgument(s.c, s.e) / 3.0;
    s.bt = MagicFormulaTire::PeakArgument(s.ct, s.et) / o.mf_trail_zero;
  }
  return s;
}

void TrailShape::At(double th, double* g, double* gp, double* h, double* hp) const {
  if (!magic_formula) {
    if (th >= 1.0) {
      *g = 1.0, *gp = 0.0, *h = 0.0, *hp = 0.0;
      return;
    }
    const double q = 1.0 - th, q2 = q * q, q3 = q2 * q;
    *g = 1.0 - q3;
    *gp = 3.0 * q2;
    *h = th * q3;
    *hp = q2 * (1.0 - 4.0 * th);
    return;
  }
  // Force: u = 3 theta / C, w = u - E (u - atan u), g = sin(C atan w).
  const double u = 3.0 * th / c;
  const double w = u - e * (u - std::atan(u));
  const double dw = 1.0 - e * (1.0 - 1.0 / (1.0 + u * u));
  *g = std::sin(c * std::atan(w));
  *gp = std::cos(c * std::atan(w)) * c / (1.0 + w * w) * dw * 3.0 / c;
  // Trail ratio: v = B_t theta / theta_peak, z = v - E_t (v - atan v), T = cos(C_t atan z).
  const double v = bt * th / theta_peak;
  const double z = v - et * (v - std::atan(v));
  const double dz = 1.0 - et * (1.0 - 1.0 / (1.0 + v * v));
  const double tr = std::cos(ct * std::atan(z));
  const double dtr = -std::sin(ct * std::atan(z)) * ct / (1.0 + z * z) * dz * bt / theta_peak;
  // m = t0 T y = 3 t0 mu Fz h: h = g T / 3.
  *h = *g * tr / 3.0;
  *hp = (*gp * tr + *g * dtr) / 3.0;
}

void TrailOptions::Bind(OptionBinder& b) {
  b.Add("moment", &moment, "moment source: tire (the tire's mz), steer_torque (the front axle's moment from the steering column), auto (tire where present)",
        {"auto", "tire", "steer_torque"});
  b.Add("shape", &shape, "the fitted tire: brush (Fiala), or magic_formula with the shape factors mf_* (a tire calibrated beforehand)", {"brush", "magic_formula"});
  b.Add("mf_c", &mf_c, "magic_formula: C of the lateral force, in (1, 2)");
  b.Add("mf_e", &mf_e, "magic_formula: E of the lateral force, in (-10, 1)");
  b.Add("mf_trail_c", &mf_trail_c, "magic_formula: C_t of the pneumatic trail, in (1, 2)");
  b.Add("mf_trail_e", &mf_trail_e, "magic_formula: E_t of the pneumatic trail, in (-10, 1)");
  b.Add("load_sensitivity_p", &load_sensitivity_p, "cornering stiffness at load Fz: C sin(2 atan(Fz / (p Fz0))) / sin(2 atan(1 / p)), Fz0 the wheel's static load; 0: C constant");
  b.Add("mf_trail_zero", &mf_trail_zero, "magic_formula: normalised slip (1 at the force's peak) where the trail crosses zero, in (0, 100)");
  cadence.Bind(b);
  b.Add("alpha_min_rad", &alpha_min_rad, "|alpha| below this is skipped (rad)");
  b.Add("smooth", &smooth, "the fit averages each sample's measurements with this many neighbours on either side (0: none)");
  b.Add("smooth_above_n", &smooth_above_n, "average only where the force's noise (from its second differences) exceeds this (N)");
  b.Add("min_slip_rad", &min_slip_rad, "a tenth of a window's samples must have |alpha| above this for an answer (rad; slip below it can be sensor noise)");
  b.Add("force_sigma_n", &force_sigma_n, "noise scale of the force in the first fit (N)");
  b.Add("moment_sigma_nm", &moment_sigma_nm, "noise scale of a tire's aligning moment in the first fit (N m)");
  b.Add("axle_sigma_nm", &axle_sigma_nm, "noise scale of the front axle's moment from the column torque in the first fit (N m)");
  b.Add("friction_max_nm", &friction_max_nm, "steer_torque: largest column friction, as a moment at the front axle (N m), fitted in [0, this]; 0: not fitted");
  b.Add("friction_rate_rad_s", &friction_rate_rad_s, "steer_torque: road-wheel steering rate at which the friction reaches tanh(1) = 76 % (rad/s)");
  b.Add("mu_init", &mu_init, "start of the iteration");
  b.Add("mu_min", &mu_min, "lower end of the range of mu (an answer there is diverged)");
  b.Add("mu_max", &mu_max, "upper end of the range of mu (an answer there is diverged)");
  b.Add("tau_init", &tau_init, "start of the pneumatic trail at zero slip and 4 kN (m)");
  b.Add("tau_min", &tau_min, "lower end of its range (m)");
  b.Add("tau_max", &tau_max, "upper end of its range (m)");
  b.Add("fit_stiffness", &fit_stiffness, "fit the cornering-stiffness scale k (else the dataset's stiffness)");
  b.Add("k_min", &k_min, "lower end of the range of k");
  b.Add("k_max", &k_max, "upper end of the range of k");
  b.Add("max_iterations", &max_iterations, "Levenberg-Marquardt iterations before giving up (diverged)");
  b.Add("min_utilisation", &min_utilisation, "the fitted tire must use this share of its grip on some sample for an answer, else a bound");
  b.Add("max_relative_error", &max_relative_error, "largest relative standard error of mu for an answer, else a bound");
  b.Add("change_ratio", &change_ratio, "the newest step's RMS error over the last fit's residuals that means another road (the window restarts); 0: never");
  b.Add("max_force_degradation", &max_force_degradation, "largest ratio of the joint fit's RMS force error to the forces' own brush fit's for an answer; 0: no limit");
  b.Add("residual_correlation", &residual_correlation, "widen the standard error of mu by (1 + rho) / (1 - rho), rho the residuals' lag-one autocorrelation (a missed curve shape or a drifting slip leaves fewer independent samples than the window holds)");
  b.Add("channels_agree", &channels_agree, "answer only when the forces' own fit (the same shape), where it has an answer, agrees on mu with the joint fit (within 1.645 times both standard errors, the joint one inflated as its interval, and model_error)");
  b.Add("max_misfit", &max_misfit, "largest RMS moment residual, in units of the nominal moment noise, for an answer, else a bound; 0: no limit");
  b.Add("confirm", &confirm, "answer only when the window before passed every test with a mu inside this window's interval (a window across a road change fits neither road)");
  b.Add("model_error", &model_error, "share of mu added to each side of the interval for the brush model's own error");
  claim.Bind(b);
}

bool TrailOptions::IsValid(std::string* error) const {
  if (!claim.IsValid(error)) return false;
  auto fail = [&](const std::string& m) {
    if (error) *error = m;
    return false;
  };
  if (!cadence.IsValid(error)) return false;
  if (!(mf_c > 1 && mf_c < 2)) return fail("mf_c must be in (1, 2)");
  if (!(mf_trail_c > 1 && mf_trail_c < 2)) return fail("mf_trail_c must be in (1, 2)");
  if (!(mf_e > -10 && mf_e < 1)) return fail("mf_e must be in (-10, 1)");
  if (!(mf_trail_e > -10 && mf_trail_e < 1)) return fail("mf_trail_e must be in (-10, 1)");
  if (!(mf_trail_zero > 0 && mf_trail_zero < 100)) return fail("mf_trail_zero must be in (0, 100)");
  if (!(load_sensitivity_p >= 0 && load_sensitivity_p < 100)) return fail("load_sensitivity_p must be in [0, 100)");
  if (!(alpha_min_rad > 0 && alpha_min_rad < 0.5)) return fail("alpha_min_rad must be in (0, 0.5)");
  if (smooth < 0 || smooth > 1000) return fail("smooth must be in [0, 1000]");
  if (!(smooth_above_n >= 0 && std::isfinite(smooth_above_n))) return fail("smooth_above_n must be >= 0");
  if (!(min_slip_rad >= 0 && min_slip_rad < 0.5)) return fail("min_slip_rad must be in [0, 0.5)");
  if (!(force_sigma_n > 0 && moment_sigma_nm > 0 && axle_sigma_nm > 0 && std::isfinite(force_sigma_n + moment_sigma_nm + axle_sigma_nm)))
    return fail("force_sigma_n, moment_sigma_nm and axle_sigma_nm must be positive");
  if (!(mu_min > 0 && mu_min < mu_init && mu_init < mu_max && mu_max <= 10))
    return fail(fmt::format("expected 0 < mu_min < mu_init < mu_max <= 10, found {}, {}, {}", mu_min, mu_init, mu_max));
  if (!(tau_min > 0 && tau_min <= tau_init && tau_init <= tau_max && tau_max <= 1))
    return fail(fmt::format("expected 0 < tau_min <= tau_init <= tau_max <= 1, found {}, {}, {}", tau_min, tau_init, tau_max));
  if (!(k_min > 0 && k_min <= 1 && 1 <= k_max && k_max <= 10)) return fail("expected 0 < k_min <= 1 <= k_max <= 10");
  if (max_iterations < 1) return fail("max_iterations must be at least 1");
  if (!(friction_max_nm >= 0 && friction_max_nm <= 1000)) return fail("friction_max_nm must be in [0, 1000]");
  if (!(friction_rate_rad_s > 0 && friction_rate_rad_s < 10)) return fail("friction_rate_rad_s must be in (0, 10)");
  if (!(min_utilisation >= 0 && min_utilisation <= 1)) return fail("min_utilisation must be in [0, 1]");
  if (!(max_relative_error > 0)) return fail("max_relative_error must be positive");
  if (!(model_error >= 0 && model_error < 1)) return fail("model_error must be in [0, 1)");
  if (!(max_misfit >= 0 && std::isfinite(max_misfit))) return fail("max_misfit must be >= 0");
  if (!(max_force_degradation == 0 || (max_force_degradation >= 1 && std::isfinite(max_force_degradation))))
    return fail("max_force_degradation must be 0 or at least 1");
  if (!(change_ratio >= 0 && std::isfinite(change_ratio))) return fail("change_ratio must be >= 0");
  return true;
}

void TrailSolver::Brush(double fz, double x, double mu, double k, double tau, double* y, double* m) {
  const BrushEval e = EvalLateral(TrailShape{}, fz, x, mu, k, tau);
  *y = e.y;
  *m = e.m;
}

TrailFit TrailSolver::Fit(const std::vector<TrailTerm>& terms, double sf, double sm, bool moments) const {
  // The fitted parameters among (mu, k, tau, friction): k with fit_stiffness,
  // the friction where a window holds front-axle terms.
  bool axle = false;
  for (const auto& t : terms) axle = axle || t.axle;
  int cols[4], np = 0;
  cols[np++] = 0;
  if (o_.fit_stiffness) cols[np++] = 1;
  // Without the moments the trail and the column friction are not determined:
  // the forces' fit has mu and k alone.
  if (moments) cols[np++] = 2;
  if (moments && axle && o_.friction_max_nm > 0) cols[np++] = 3;
  auto col = [&](int j) { return cols[j]; };
  struct Normal {
    Eigen::Matrix4d h = Eigen::Matrix4d::Zero();
    Eigen::Vector4d g = Eigen::Vector4d::Zero();
    double cost = 0;
  };
  auto evaluate = [&](const double* q) {
    Normal n;
    for (const auto& t : terms)
      Residuals(shape_, t, q, sf, sm, [&](double r, const double* row, int ch) {
        if (ch == 1 && !moments) return;
        double v[4];
        for (int j = 0; j < np; ++j) v[j] = row[col(j)];
        for (int a = 0; a < np; ++a) {
          n.g(a) += v[a] * r;
          for (int b = 0; b < np; ++b) n.h(a, b) += v[a] * v[b];
        }
        n.cost += r * r;
      });
    n.cost *= 0.5;
    return n;
  };
  TrailFit fit;
  double p[4] = {o_.mu_init, 1.0, o_.tau_init, 0.0};  // mu, k, tau, friction
  const double lo[4] = {o_.mu_min, o_.k_min, o_.tau_min, 0.0}, hi[4] = {o_.mu_max, o_.k_max, o_.tau_max, o_.friction_max_nm};
  Normal n = evaluate(p);
  double lambda = 1e-3;
  for (int it = 1; it <= o_.max_iterations; ++it) {
    fit.iterations = it;
    bool accepted = false, small = false;
    const double before = n.cost;
    while (lambda < 1e16) {
      Eigen::MatrixXd a = n.h.topLeftCorner(np, np);
      for (int j = 0; j < np; ++j) a(j, j) += lambda * a(j, j) + 1e-12 * (1.0 + a(j, j));
      const Eigen::VectorXd d = a.ldlt().solve(-n.g.head(np));
      double q[4] = {p[0], p[1], p[2], p[3]};
      small = true;
      for (int j = 0; j < np; ++j) {
        const int c = col(j);
        q[c] = std::clamp(p[c] + (std::isfinite(d(j)) ? d(j) : 0.0), lo[c], hi[c]);
        small = small && std::abs(q[c] - p[c]) <= 1e-10 * (1.0 + std::abs(p[c]));
      }
      const Normal m = evaluate(q);
      if (m.cost <= n.cost) {
        std::copy(q, q + 4, p);
        n = m;
        lambda = std::max(lambda / 10.0, 1e-12);
        accepted = true;
        break;
      }
      lambda *= 10.0;
    }
    if (!accepted || small || before - n.cost <= 1e-12 * before) {
      fit.ok = true;
      break;
    }
  }
  fit.mu = p[0];
  fit.k = p[1];
  fit.tau = p[2];
  fit.friction_nm = p[3];
  // Channel RMS residuals, utilisation and the mean force error at the solution.
  double ss[2] = {0, 0};
  std::size_t cnt[2] = {0, 0};
  double abs_force = 0, force_cost = 0;
  for (const auto& t : terms) {
    Residuals(shape_, t, p, 1.0, 1.0, [&](double r, const double*, int ch) {
      ss[ch] += r * r;
      ++cnt[ch];
      if (ch == 0) {
        abs_force += std::abs(r);
        force_cost += 0.5 * r * r;
      }
    });
    // Utilisation of the whole grip: the lateral brush's share of mu_y, combined with rx.
    const BrushEval a = Eval(shape_, t.fz, t.x, fit.mu, fit.k, fit.tau, t.rx);
    fit.utilisation = std::max(fit.utilisation, std::hypot(a.y / t.fz, t.rx) / fit.mu);
    if (t.axle) fit.utilisation = std::max(fit.utilisation, Eval(shape_, t.fz_p, t.x_p, fit.mu, fit.k, fit.tau, 0.0).util);
  }
  fit.sf = cnt[0] ? std::sqrt(ss[0] / static_cast<double>(cnt[0])) : 0;
  fit.sm = cnt[1] ? std::sqrt(ss[1] / static_cast<double>(cnt[1])) : 0;
  fit.cost = force_cost;
  fit.mean_abs_force_error = cnt[0] ? abs_force / static_cast<double>(cnt[0]) : 0;
  // Standard error of mu: the inverse information, scaled by the residual
  // variance of the weighted cost (1 when the noise scales are right).
  const std::size_t nres = cnt[0] + (moments ? cnt[1] : 0);  // the residuals fitted
  const double dof = std::max<double>(1.0, static_cast<double>(nres) - np);
  const double scale = 2.0 * n.cost / dof;
  const Eigen::MatrixXd h = n.h.topLeftCorner(np, np);
  Eigen::FullPivLU<Eigen::MatrixXd> lu(h);
  if (lu.isInvertible()) {
    const double v = lu.inverse()(0, 0) * scale;
    fit.sigma_mu = v > 0 ? std::sqrt(v) : INFINITY;
  } else {
    fit.sigma_mu = INFINITY;
  }
  fit.ok = fit.ok && std::isfinite(fit.mu) && std::isfinite(n.cost);
  return fit;
}

double TrailSolver::ResidualCorrelation(const std::vector<TrailTerm>& terms, const TrailFit& fit) const {
  // Each kind of residual (this tire's force, the other front tire's force
  // in axle mode, the moment) is one series over the window, in time order.
  const double p[4] = {fit.mu, fit.k, fit.tau, fit.friction_nm};
  constexpr int kSeries = 3;
  double prev[kSeries] = {0, 0, 0}, lag[kSeries] = {0, 0, 0}, sq[kSeries] = {0, 0, 0};
  bool have[kSeries] = {false, false, false};
  for (const auto& t : terms) {
    int forces = 0;
    Residuals(shape_, t, p, 1.0, 1.0, [&](double r, const double*, int ch) {
      const int j = ch == 1 ? 2 : std::min(forces++, 1);
      if (have[j]) lag[j] += r * prev[j];
      sq[j] += r * r;
      prev[j] = r;
      have[j] = true;
    });
  }
  double rho = 0;
  for (int j = 0; j < kSeries; ++j)
    if (sq[j] > 0) rho = std::max(rho, lag[j] / sq[j]);
  return std::min(rho, 0.999);
}

TrailFit TrailSolver::FitReweighted(const std::vector<TrailTerm>& terms, bool axle) const {
  const double sm0 = axle ? o_.axle_sigma_nm : o_.moment_sigma_nm;
  const TrailFit first = Fit(terms, o_.force_sigma_n, sm0);
  if (!first.ok) return first;
  // A channel fitted to within a tenth of its nominal noise is not trusted to
  // be that exact on the next window: floors keep either from dominating.
  const double sf = std::max(first.sf, 0.1 * o_.force_sigma_n), sm = std::max(first.sm, 0.1 * sm0);
  return Fit(terms, sf, sm);
}

std::vector<TrailTerm> Smoothed(const std::vector<TrailTerm>& terms, int half) {
  if (half <= 0) return terms;
  std::vector<TrailTerm> out = terms;
  const std::size_t n = terms.size(), h = static_cast<std::size_t>(half);
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t a = i >= h ? i - h : 0, b = std::min(n - 1, i + h);
    double w = 0, ta = 0, fy = 0, fz = 0, mz = 0, rx = 0, fric = 0, tp = 0, fyp = 0, fzp = 0;
    for (std::size_t j = a; j <= b; ++j) {
      const TrailTerm& t = terms[j];
      if (t.axle != terms[i].axle) continue;
      w += 1, ta += t.tan_alpha, fy += t.fy, fz += t.fz, mz += t.mz, rx += t.rx, fric += t.fric;
      tp += t.tan_alpha_p, fyp += t.fy_p, fzp += t.fz_p;
    }
    TrailTerm& o = out[i];
    ta /= w, fy /= w, fz /= w, mz /= w;
    const double sg = ta >= 0 ? 1.0 : -1.0;
    o.tan_alpha = ta, o.fy = fy, o.fz = fz, o.mz = mz, o.rx = rx / w, o.fric = fric / w;
    o.sign = sg;
    o.x = o.c * std::abs(ta) / fz;
    o.y = -sg * fy;
    o.slip = std::abs(ta);
    if (!o.axle) {
      o.m = sg * mz;
      continue;
    }
    o.m = mz;
    tp /= w, fyp /= w, fzp /= w;
    const double sp = tp >= 0 ? 1.0 : -1.0;
    o.tan_alpha_p = tp, o.fy_p = fyp, o.fz_p = fzp, o.sign_p = sp;
    o.x_p = o.c_p * std::abs(tp) / fzp;
    o.y_p = -sp * fyp;
  }
  return out;
}

void TrailEstimator::Reset() {
  memory_.Reset();
  win_.Reset();
  previous_ok_ = false;
  last_ = MuEstimate{};
  last_fit_ = TrailFit{};
}

bool TrailEstimator::TermOf(const TireSample& s, TrailTerm* t) const {
  if (!IsUsable(s, o_.alpha_min_rad)) return false;
  const bool tire = std::isfinite(s.mz_nm) && std::abs(s.mz_nm) <= 1e5 && o_.moment != "steer_torque";
  const bool axle = !tire && o_.moment != "tire" && std::isfinite(s.axle_mz_nm) && std::abs(s.axle_mz_nm) <= 2e5;
  if (!tire && !axle) return false;
  const double ta = std::tan(s.alpha_rad), sg = ta >= 0 ? 1.0 : -1.0;
  // The cornering stiffness at this load (load_sensitivity_p; the dataset's
  // value holds at the wheel's static load).
  auto stiffness = [&](double fz) {
    if (!(s.nominal_load_n > 0)) return s.c_alpha_n_per_rad;
    return LoadSensitiveStiffness(s.c_alpha_n_per_rad, fz, o_.load_sensitivity_p, s.nominal_load_n);
  };
  t->c = stiffness(s.fz_n);
  t->fz = s.fz_n;
  t->x = t->c * std::abs(ta) / s.fz_n;
  t->y = -sg * s.fy_n;
  t->sign = sg;
  t->f_ratio = std::hypot(s.fy_n, s.fx_n) / s.fz_n;
  t->rx = std::abs(s.fx_n) / s.fz_n;
  t->slip = std::abs(ta);
  t->tan_alpha = ta;
  t->fy = s.fy_n;
  if (tire) {
    t->axle = false;
    t->m = sg * s.mz_nm;
    t->mz = s.mz_nm;
    return true;
  }
  TireSample p = s;  // the other front tire, checked as a sample of its own
  p.fy_n = s.partner_fy_n;
  p.fz_n = s.partner_fz_n;
  p.alpha_rad = s.partner_alpha_rad;
  p.fx_n = 0.0;
  if (!IsUsable(p, o_.alpha_min_rad)) return false;
  const double tp = std::tan(p.alpha_rad), sp = tp >= 0 ? 1.0 : -1.0;
  t->axle = true;
  t->m = s.axle_mz_nm;
  t->mz = s.axle_mz_nm;
  t->tan_alpha_p = tp;
  t->fy_p = p.fy_n;
  t->fz_p = p.fz_n;
  t->c_p = stiffness(p.fz_n);
  t->x_p = t->c_p * std::abs(tp) / p.fz_n;
  t->y_p = -sp * p.fy_n;
  t->sign_p = sp;
  t->fric = std::isfinite(s.steer_rate_rad_s) ? std::tanh(s.steer_rate_rad_s / o_.friction_rate_rad_s) : 0.0;
  t->f_ratio = std::max(t->f_ratio, std::abs(p.fy_n) / p.fz_n);
  return true;
}

MuEstimate TrailEstimator::Update(const TireSample& sample) { return memory_.Apply(sample, Claim(sample)); }

MuEstimate TrailEstimator::Claim(const TireSample& sample) {
  TrailTerm t;
  const bool usable = TermOf(sample, &t);
  const bool due = win_.Add(usable, t, sample.discontinuity, o_.cadence);
  NextEstimate(&last_, due, win_.skipped(), [this] {
    const bool change = RoadChanged();
    MuEstimate e = FitWindow();
    e.road_change = change;
    return e;
  });
  if (due) return last_;
  if (last_.status == MuStatus::kNoData && !win_.empty() && win_.count() % o_.cadence.step == 0) {
    // Before the first fit, once a step: the model-free bound of what the tire showed.
    double bound = 0;
    for (const auto& k : win_.terms()) bound = std::max(bound, k.f_ratio - kMaxNoise * o_.force_sigma_n / k.fz);
    if (bound > 0) {
      MuEstimate e;
      e.status = MuStatus::kLowerBound;
      e.mu_lower = bound;
      e.samples_used = win_.size();
      e.samples_skipped = win_.skipped();
      e.fresh = true;
      return e;  // not kept: the first fit replaces it
    }
  }
  return last_;
}

bool TrailEstimator::RoadChanged() {
  // The newest step's samples against the last fit: an RMS error above
  // change_ratio times the fit's own residuals (both channels normalised)
  // means another road, and the window keeps only those samples.
  const TrailFit& f = last_fit_;
  if (!(o_.change_ratio > 0) || !f.ok || last_.status != MuStatus::kConverged || win_.empty()) return false;
  const double sf = std::max(f.sf, 0.1 * o_.force_sigma_n);
  const double sm = std::max(f.sm, 0.1 * (win_.terms().back().axle ? o_.axle_sigma_nm : o_.moment_sigma_nm));
  const std::size_t first = win_.FirstWithin(o_.cadence.step);
  const std::vector<TrailTerm>& ring = win_.terms();
  const std::size_t n = ring.size() - first;
  if (n < static_cast<std::size_t>(std::max(10, o_.cadence.min_samples / 4))) return false;
  double ss = 0;
  std::size_t cnt = 0;
  const double p[4] = {f.mu, f.k, f.tau, f.friction_nm};
  for (std::size_t i = first; i < ring.size(); ++i)
    Residuals(solver_.shape(), ring[i], p, sf, sm, [&](double r, const double*, int) {
      ss += r * r;
      ++cnt;
    });
  if (!(std::sqrt(ss / static_cast<double>(cnt)) > o_.change_ratio)) return false;
  win_.KeepFrom(first);
  return true;
}

MuEstimate TrailEstimator::FitWindow() {
  MuEstimate e;
  e.fresh = e.solved = true;
  const std::vector<TrailTerm>& ring = win_.terms();
  e.samples_used = ring.size();
  bool axle = false;
  for (const auto& t : ring) axle = axle || t.axle;
  // Noisy measurements are averaged (Smoothed): the force's noise above
  // smooth_above_n. Noise-free signals (a
  // simulation's truth) are fitted as they are: averaging bends a curve
  // that is sampled coarsely.
  // The noise from second differences (6 sigma^2 for white noise; a smooth
  // signal's own second difference is small at these rates).
  double d2 = 0;
  for (std::size_t i = 1; i + 1 < ring.size(); ++i) {
    const double d = ring[i + 1].fy - 2.0 * ring[i].fy + ring[i - 1].fy;
    d2 += d * d;
  }
  const double step_noise = ring.size() > 2 ? std::sqrt(d2 / (6.0 * static_cast<double>(ring.size() - 2))) : 0.0;
  const int averaged = step_noise > o_.smooth_above_n ? o_.smooth : 0;
  const std::vector<TrailTerm> fitted = Smoothed(ring, averaged);
  TrailFit f = solver_.FitReweighted(fitted, axle);
  // Averaged neighbours share their noise: the window holds 2 averaged + 1 times
  // fewer independent samples than terms, and the standard error is that
  // much larger than the fit's.
  // Residuals that follow each other (a model that misses the curve's shape,
  // or an observer's slip that drifts) carry fewer independent samples than
  // the window holds: the variance of a mean of an AR(1) series grows by
  // (1 + rho) / (1 - rho), rho the lag-one autocorrelation. The larger of the
  // two inflations is applied (averaging alone gives rho near 1 - 1 / (2 averaged + 1)).
  const double rho = f.ok && o_.residual_correlation ? solver_.ResidualCorrelation(fitted, f) : 0.0;
  f.sigma_mu *= std::max(std::sqrt(2.0 * averaged + 1.0), std::sqrt((1.0 + rho) / (1.0 - rho)));
  const bool had_previous = previous_ok_;
  previous_ok_ = false;  // set again below by a window that passes every other test
  last_fit_ = f;
  e.iterations = f.iterations;
  e.final_cost = f.cost;
  e.mean_force_error_n = f.mean_abs_force_error;
  // The model-free bound, the largest |F| / Fz of the raw samples less the
  // force noise they carry: the second differences' estimate where the fit
  // saw averages (its residual is the averages'), else the fit's residual.
  // The largest of a window's 1000 noisy samples sits up to 3.9 sigma above
  // its noise-free value (95 %), so kMaxNoise = 4 sigma come off: 2 did not
  // do, and the bound read 0.063-0.085 on an ice road of 0.05 with the hub's 50 N.
  const double noise = averaged > 0 ? std::max(step_noise, f.ok ? f.sf : 0.0)
                                    : (f.ok ? std::max(f.sf, 0.1 * o_.force_sigma_n) : o_.force_sigma_n);
  double bound = 0;
  for (const auto& t : ring) bound = std::max(bound, t.f_ratio - kMaxNoise * noise / t.fz);
  auto as_bound = [&]() {
    if (bound > 0) {
      e.status = MuStatus::kLowerBound;
      e.mu_lower = bound;
    } else {
      e.status = MuStatus::kNoData;
    }
    return e;
  };
  if (!f.ok) {
    e.status = MuStatus::kDiverged;
    return e;
  }
  const double span = o_.mu_max - o_.mu_min;
  if (f.mu <= o_.mu_min + 1e-6 * span || f.mu >= o_.mu_max - 1e-6 * span) {
    e.status = MuStatus::kDiverged;
    return e;
  }
  if (f.utilisation < o_.min_utilisation || !(f.sigma_mu <= o_.max_relative_error * f.mu)) return as_bound();
  // Slip that is noise (straight driving) fits a tiny mu at full sliding
  // exactly: a tenth of the window must be steered beyond min_slip_rad.
  std::size_t slipping = 0;
  for (const auto& t : ring) slipping += t.slip >= std::tan(o_.min_slip_rad);
  if (10 * slipping < ring.size()) return as_bound();
  // Lack of fit: moments that the brush tire misses by much more than the
  // sensor's noise say the model (or the source's forces and slip) is wrong
  // here, and its small standard error would be a confident wrong answer.
  if (o_.max_misfit > 0 && f.sm > o_.max_misfit * (axle ? o_.axle_sigma_nm : o_.moment_sigma_nm)) return as_bound();
  // The channels must agree: a mu that the moments want but that fits the
  // forces clearly worse than the forces' own best brush tire is the
  // moment's model error (a column friction, another tire's trail), not mu.
  if (o_.max_force_degradation > 0 || o_.channels_agree) {
    const TrailFit forces = solver_.Fit(fitted, std::max(f.sf, 0.1 * o_.force_sigma_n), 1.0, false);
    if (o_.max_force_degradation > 0 && forces.ok && f.sf > o_.max_force_degradation * std::max(forces.sf, 0.1 * o_.force_sigma_n))
      return as_bound();
    // The forces' own brush fit sees mu in the force's bend, the joint fit
    // mostly in the trail's fall. On the brush tire both say the same; on a
    // tire whose force bends earlier (or later) than the brush's, or with
    // forces and slip from an observer's model, they part, and the joint mu
    // is the model's error: on the Magic Formula's dry chicane the forces say
    // 0.45-0.55 and the joint fit 0.6-0.9. Where the forces' fit has an
    // answer inside the range (one at an end has seen no bend: no test), the
    // two must agree within their 90 % intervals and the model error.
    const bool forces_answered = forces.ok && forces.mu > o_.mu_min + 1e-6 * span && forces.mu < o_.mu_max - 1e-6 * span;
    if (o_.channels_agree && forces_answered && std::isfinite(forces.sigma_mu) &&
        std::abs(forces.mu - f.mu) > kZ90 * std::hypot(f.sigma_mu, forces.sigma_mu) + o_.model_error * f.mu)
      return as_bound();
  }
  const double half = kZ90 * f.sigma_mu + o_.model_error * f.mu;
  // Two windows in a row must agree: one that straddles a road change (or a
  // moment's transient) fits a mu of neither, with a small standard error.
  const bool agrees = !o_.confirm || (had_previous && std::abs(previous_mu_ - f.mu) <= half);
  previous_ok_ = true;
  previous_mu_ = f.mu;
  if (!agrees) return as_bound();
  e.status = MuStatus::kConverged;
  e.mu = f.mu;
  e.mu_lower = std::max(0.0, f.mu - half);
  e.mu_upper = f.mu + half;
  return e;
}

std::vector<std::string> TrailInputs(const OptionMap& options) {
  const auto it = options.find("moment");
  if (it != options.end() && it->second == "tire") return {"mz"};
  if (it != options.end() && it->second == "steer_torque") return {"steer_torque"};
  return {"mz|steer_torque"};
}

std::unique_ptr<MuEstimator> CreateTrail(const OptionMap& options) {
  return std::make_unique<TrailEstimator>(ParseOptions<TrailOptions>(options, "trail"));
}

}  // namespace mubench
