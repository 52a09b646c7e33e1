#include "estimators/brush_lm.h"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "core/error.h"
#include "estimators/levenberg_marquardt.h"

namespace mubench {

namespace {

// theta = k C|t| / (3 mu Fz) = k x / (3 mu), x = C|t| / Fz (the term's x).
inline double Theta(const DugoffTerm& t, double mu, double k) { return k * t.x / (3.0 * mu); }

// Model, dy/dmu and dy/dk of one term at theta (one pass needs all three).
struct Eval {
  double y, dmu, dk;
};

inline Eval Evaluate(const DugoffTerm& t, double mu, double k, double inv_3mu) {
  const double th = k * t.x * inv_3mu;
  if (th >= 1.0) return {mu * t.a, t.a, 0.0};  // full sliding: mu Fz
  const double s = 1.0 - th;
  return {mu * t.a * (1.0 - s * s * s), t.a * th * th * (3.0 - 2.0 * th), 3.0 * mu * t.a * th * s * s / k};
}

}  // namespace

void BrushLmOptions::Bind(OptionBinder& b) {
  window.Bind(b);
  excitation.Bind(b);
  bounds.Bind(b);
  b.Add("max_iterations", &max_iterations, "iterations before giving up (status diverged)");
  b.Add("residual_tol_n", &residual_tol_n, "stop when the RMS force error is below this (N)");
  b.Add("step_tol", &step_tol, "stop when every |step| <= step_tol (1 + |x|)");
  b.Add("initial_damping", &initial_damping, "Marquardt damping lambda at the start");
  b.Add("damping_up", &damping_up, "factor on lambda after a rejected step");
  b.Add("damping_down", &damping_down, "divisor of lambda after an accepted step");
  b.Add("fit_stiffness", &fit_stiffness, "fit a cornering-stiffness scale jointly with mu (2x2 Levenberg-Marquardt)");
  b.Add("k_init", &k_init, "fit_stiffness: initial cornering-stiffness scale");
  b.Add("k_min", &k_min, "fit_stiffness: lower bound of the stiffness scale");
  b.Add("k_max", &k_max, "fit_stiffness: upper bound of the stiffness scale");
  b.Add("min_utilisation", &min_utilisation, "the fitted brush tire must use at least this share of its grip on some sample, else only a bound");
  b.Add("max_relative_error", &max_relative_error, "largest relative standard error of mu (Fisher information, RMS residual as noise) for an answer, else only a bound");
}

bool BrushLmOptions::IsValid(std::string* error) const {
  if (!window.IsValid(error) || !excitation.IsValid(error) || !bounds.IsValid(error)) return false;
  auto fail = [&](const std::string& m) {
    if (error) *error = m;
    return false;
  };
  if (max_iterations < 1 || !(residual_tol_n >= 0) || !(step_tol > 0) || !(initial_damping > 0) || !(damping_up > 1) ||
      !(damping_down > 1))
    return fail("max_iterations >= 1, residual_tol_n >= 0, step_tol > 0, initial_damping > 0, damping_up > 1, damping_down > 1");
  if (!(k_min > 0 && k_min <= k_init && k_init <= k_max && k_max <= 10))
    return fail(fmt::format("expected 0 < k_min <= k_init <= k_max <= 10, found {}, {}, {}", k_min, k_init, k_max));
  if (!(min_utilisation >= 0 && min_utilisation <= 1))
    return fail(fmt::format("min_utilisation must be in [0, 1], found {}", min_utilisation));
  if (!(max_relative_error > 0))
    return fail(fmt::format("max_relative_error must be above 0, found {}", max_relative_error));
  return true;
}

double BrushLmSolver::Model(const DugoffTerm& t, double mu, double k) {
  const double th = Theta(t, mu, k);
  if (th >= 1.0) return mu * t.a;
  const double s = 1.0 - th;
  return mu * t.a * (1.0 - s * s * s);
}

double BrushLmSolver::ModelDmu(const DugoffTerm& t, double mu, double k) {
  const double th = Theta(t, mu, k);
  if (th >= 1.0) return t.a;
  return t.a * th * th * (3.0 - 2.0 * th);
}

double BrushLmSolver::ModelDk(const DugoffTerm& t, double mu, double k) {
  const double th = Theta(t, mu, k);
  if (th >= 1.0) return 0.0;
  return 3.0 * mu * t.a * th * (1.0 - th) * (1.0 - th) / k;
}

double BrushLmSolver::Cost(const DugoffWindow& w, double mu, double k) {
  double sum = 0.0;
  for (const auto& t : w.terms()) {
    const double r = Model(t, mu, k) - t.y;
    sum += t.w * r * r;
  }
  return 0.5 * sum;
}

double BrushLmSolver::MaxUtilisation(const DugoffWindow& w, double mu, double k) {
  // Utilisation grows with theta, so the top theta (the top x) decides.
  double x = 0.0;
  for (const auto& t : w.terms()) x = std::max(x, t.x);
  const double th = std::min(k * x / (3.0 * mu), 1.0);
  const double s = 1.0 - th;
  return 1.0 - s * s * s;
}

WindowFit BrushLmSolver::Fit(const DugoffWindow& w) {
  WindowFit fit = o_.fit_stiffness ? FitJoint(w) : FitMu(w);
  if (fit.ok && std::isfinite(fit.mu)) Judge(w, &fit);
  return fit;
}

LmControl BrushLmSolver::Control() const {
  return {o_.max_iterations, o_.residual_tol_n, o_.step_tol, o_.initial_damping, o_.damping_up, o_.damping_down, "zero Jacobian"};
}

WindowFit BrushLmSolver::FitMu(const DugoffWindow& w) const {
  // The seed's one-parameter LM (as lm.cc), on the brush model: cost, J'eps
  // and J'J in one pass per trial.
  auto evaluate = [&w](double mu, double* g, double* h) {
    const double inv = 1.0 / (3.0 * mu);
    double cost = 0.0, gs = 0.0, hs = 0.0;
    for (const auto& t : w.terms()) {
      // Model and dy/dmu only (k = 1), without a branch: theta clamped at 1
      // gives the sliding values mu Fz and Fz exactly.
      const double th = std::min(t.x * inv, 1.0), s = 1.0 - th;
      const double r = mu * t.a * (1.0 - s * s * s) - t.y;
      const double j = t.a * th * th * (3.0 - 2.0 * th);
      cost += t.w * r * r;
      gs += t.w * r * j;
      hs += t.w * j * j;
    }
    *g = gs;
    *h = hs;
    return 0.5 * cost;
  };
  WindowFit fit;
  double g = 0, h = 0;
  const double cost = evaluate(o_.bounds.mu_init, &g, &h);
  // Only with no sample at all is J'J zero: every sample with alpha != 0 depends on mu.
  LmMu(evaluate, o_.bounds.mu_init, cost, g, h, static_cast<double>(w.size()), o_.bounds.mu_min, o_.bounds.mu_max, Control(), &fit);
  return fit;
}

WindowFit BrushLmSolver::FitJoint(const DugoffWindow& w) const {
  // Two-parameter LM on (mu, k), as lm_joint.cc: (H + lambda diag H) d = -g.
  struct Normal {
    double cost = 0, hmm = 0, hmk = 0, hkk = 0, gm = 0, gk = 0;
  };
  auto evaluate = [&w](double mu, double k) {
    const double inv = 1.0 / (3.0 * mu);
    Normal s;
    for (const auto& t : w.terms()) {
      const Eval e = Evaluate(t, mu, k, inv);
      const double r = e.y - t.y;
      s.cost += t.w * r * r;
      s.hmm += t.w * e.dmu * e.dmu;
      s.hmk += t.w * e.dmu * e.dk;
      s.hkk += t.w * e.dk * e.dk;
      s.gm += t.w * e.dmu * r;
      s.gk += t.w * e.dk * r;
    }
    s.cost *= 0.5;
    return s;
  };
  WindowFit fit;
  LmMuK([&](double mu, double k) { return evaluate(mu, k).cost; },
        [&](double mu, double k) {
          const Normal s = evaluate(mu, k);
          return LmNormal2{s.hmm, s.hmk, s.hkk, s.gm, s.gk};
        },
        o_.bounds.mu_init, o_.k_init, static_cast<double>(w.size()), o_.bounds.mu_min, o_.bounds.mu_max, o_.k_min, o_.k_max, Control(), &fit);
  return fit;
}

void BrushLmSolver::Judge(const DugoffWindow& w, WindowFit* fit) const {
  const double k = fit->stiffness_scale;
  const double u = MaxUtilisation(w, fit->mu, k);
  if (u < o_.min_utilisation) {
    fit->bound_only = true;
    fit->message += fmt::format("; bound only: the fitted tire uses at most {:.3f} of its grip", u);
    return;
  }
  // Fisher information of mu (the mu entry of the inverse information in the
  // joint fit), with the RMS residual as the noise.
  double hmm = 0, hmk = 0, hkk = 0;
  const double inv = 1.0 / (3.0 * fit->mu);
  for (const auto& t : w.terms()) {
    const Eval e = Evaluate(t, fit->mu, k, inv);
    hmm += e.dmu * e.dmu;
    hmk += e.dmu * e.dk;
    hkk += e.dk * e.dk;
  }
  double info = hmm;
  if (o_.fit_stiffness && hkk > 0) info = hmm - hmk * hmk / hkk;  // 1 / (H^-1)_mm
  const double sigma = std::sqrt(2.0 * std::max(fit->cost, 0.0) / static_cast<double>(w.size()));
  const double rel = info > 0 ? sigma / (fit->mu * std::sqrt(info)) : INFINITY;
  if (!(rel <= o_.max_relative_error)) {
    fit->bound_only = true;
    fit->message += fmt::format("; bound only: relative standard error of mu {:.3g}", rel);
  }
}

std::unique_ptr<MuEstimator> CreateBrushLm(const OptionMap& options) {
  const auto o = ParseOptions<BrushLmOptions>(options, "brush_lm");
  return std::make_unique<SlidingWindowEstimator>(std::make_unique<BrushLmSolver>(o), o.window, o.excitation);
}

}  // namespace mubench
