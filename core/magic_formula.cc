#include "core/magic_formula.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <numbers>
#include <vector>

namespace mubench {

double MagicFormulaTire::Shape::Exact(double u, double c, double e) {
  const double w = u - e * (u - std::atan(u));
  return std::sin(c * std::atan(w));
}

namespace {

long double ShapeLong(long double u, long double c, long double e) {
  const long double w = u - e * (u - std::atan(u));
  return std::sin(c * std::atan(w));
}

}  // namespace

struct MagicFormulaTire::Shape::Table {
  std::vector<double> coef;  // kPieces x kCoefficients
  double max_error = 0.0;    // against the formula in long double, between the nodes
};

namespace {

using ShapeTable = MagicFormulaTire::Shape;

std::shared_ptr<ShapeTable::Table> BuildTable(double c, double e) {
  // Per piece, interpolation of shape(u) / u at the Chebyshev nodes (the
  // coefficients by the discrete cosine sum); the formula is analytic on the
  // real axis, so nine coefficients on pieces of width 1/16 come down to the
  // formula's own rounding.
  constexpr long double kPi = 3.141592653589793238462643383279502884L;
  constexpr int n = ShapeTable::kCoefficients, pieces = ShapeTable::kPieces;
  long double node[n], cosine[n][n];
  for (int k = 0; k < n; ++k) {
    node[k] = std::cos(kPi * (k + 0.5L) / n);
    for (int j = 0; j < n; ++j) cosine[j][k] = std::cos(kPi * j * (k + 0.5L) / n);
  }
  auto table = std::make_shared<ShapeTable::Table>();
  table->coef.resize(static_cast<std::size_t>(pieces) * n);
  const long double h = static_cast<long double>(ShapeTable::kMaxU) / pieces;
  for (int p = 0; p < pieces; ++p) {
    long double f[n];
    for (int k = 0; k < n; ++k) {
      // The shape over u (C at u = 0): the force keeps its relative accuracy
      // however small the slip.
      const long double u = h * (p + 0.5L * (node[k] + 1.0L));
      f[k] = ShapeLong(u, c, e) / u;
    }
    // Chebyshev coefficients, then the same polynomial in powers of x (the
    // coefficients fall fast, so the change of basis loses nothing; powers
    // evaluate with a shorter chain of operations than Clenshaw's recurrence).
    long double power[n] = {}, t_prev[n] = {}, t_cur[n] = {}, t_next[n];
    t_prev[0] = 1.0L;  // T_0
    t_cur[1] = 1.0L;   // T_1
    for (int j = 0; j < n; ++j) {
      long double a = 0.0L;
      for (int k = 0; k < n; ++k) a += f[k] * cosine[j][k];
      a *= (j == 0 ? 1.0L : 2.0L) / n;
      const long double* t = j == 0 ? t_prev : t_cur;
      for (int i = 0; i < n; ++i) power[i] += a * t[i];
      if (j >= 1) {  // T_{j+1} = 2 x T_j - T_{j-1}
        for (int i = 0; i < n; ++i) t_next[i] = (i > 0 ? 2.0L * t_cur[i - 1] : 0.0L) - t_prev[i];
        for (int i = 0; i < n; ++i) t_prev[i] = t_cur[i], t_cur[i] = t_next[i];
      }
    }
    for (int i = 0; i < n; ++i) table->coef[static_cast<std::size_t>(p) * n + i] = static_cast<double>(power[i]);
  }
  return table;
}

// Tables by (C, E), shared by every tire with those shapes (both axles, every run).
std::shared_ptr<const ShapeTable::Table> CachedTable(double c, double e, const std::function<void(ShapeTable::Table&)>& check) {
  static std::mutex mutex;
  static std::map<std::pair<double, double>, std::shared_ptr<const ShapeTable::Table>> cache;
  const std::lock_guard<std::mutex> lock(mutex);
  auto& slot = cache[{c, e}];
  if (!slot) {
    auto t = BuildTable(c, e);
    check(*t);
    slot = t;
  }
  return slot;
}

}  // namespace

MagicFormulaTire::Shape::Shape(double c, double e) : c_(c), e_(e) {
  auto check = [&](Table& t) {
    // Checked between the nodes against the formula in long double; a table
    // that misses (shapes far outside the presets) is not used.
    coef_ = t.coef.data();
    for (int i = 0; i < kPieces * 4; ++i) {
      const double u = (i + 0.37) * (kMaxU / (kPieces * 4));
      const long double exact = ShapeLong(u, c, e);
      t.max_error = std::max(t.max_error, static_cast<double>(std::abs(((*this)(u) - exact) / exact)));
    }
    if (!(t.max_error <= kMaxError)) t.coef.clear();
  };
  table_ = CachedTable(c, e, check);
  coef_ = table_->coef.empty() ? nullptr : table_->coef.data();
}

double MagicFormulaTire::Shape::max_table_error() const { return table_->max_error; }

double MagicFormulaTire::Shape::operator()(double u) const {
  if (!(u < kMaxU) || coef_ == nullptr) return Exact(u, c_, e_);
  const double q = u * (kPieces / kMaxU);
  const int p = static_cast<int>(q);
  const double x = 2.0 * (q - p) - 1.0;  // the piece mapped to [-1, 1]
  const double* a = coef_ + static_cast<std::size_t>(p) * kCoefficients;
  static_assert(kCoefficients == 9, "the evaluation below is written for degree 8");
  // Estrin's scheme: pairs, then quadruples, then the whole.
  const double x2 = x * x, x4 = x2 * x2;
  const double p01 = a[0] + a[1] * x, p23 = a[2] + a[3] * x, p45 = a[4] + a[5] * x, p67 = a[6] + a[7] * x;
  return u * ((p01 + x2 * p23) + x4 * ((p45 + x2 * p67) + x4 * a[8]));
}

double MagicFormulaTire::PeakArgument(double c, double e) {
  // The peak is where C atan(w) = pi/2; w(u) increases with u for E < 1.
  const double w_peak = std::tan(std::numbers::pi / (2.0 * c));
  double lo = 0.0, hi = 1.0;
  while (hi - e * (hi - std::atan(hi)) < w_peak) hi *= 2.0;
  for (int i = 0; i < 100; ++i) {
    const double mid = 0.5 * (lo + hi);
    (mid - e * (mid - std::atan(mid)) < w_peak ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

MagicFormulaTire::MagicFormulaTire(const TireParams& p)
    : p_(p),
      u_peak_y_(PeakArgument(p.mf_shape_lateral, p.mf_curvature_lateral)),
      u_peak_x_(PeakArgument(p.mf_shape_longitudinal, p.mf_curvature_longitudinal)),
      shape_y_(p.mf_shape_lateral, p.mf_curvature_lateral),
      shape_x_(p.mf_shape_longitudinal, p.mf_curvature_longitudinal) {
  // Per-tire constants of ForcesTan: B_x x / u_peak_x = kappa/(1+kappa) C_kappa/(C_x D u_peak_x)
  // with C_kappa / D = longitudinal_stiffness_per_n / mu_peak (times mu^q where the
  // stiffness falls on slippery roads, applied per call), and B_y / u_peak_y
  // with C_alpha(Fz) / Fz = c0 (1 + x0^2) / (x0 p Fz0) / (1 + x^2), x = Fz / (p Fz0)
  // (TireParams::CorneringStiffness over Fz, the load cancelled).
  kx_ = p.longitudinal_stiffness_per_n / (p.mf_shape_longitudinal * u_peak_x_);
  ky_ = 1.0 / (p.mf_shape_lateral * u_peak_y_);
  c0_ = p.cornering_stiffness_n_per_rad * p.stiffness_scale;
  load_sensitive_ = p.load_sensitivity_p > 0.0;
  if (load_sensitive_) {
    const double x0 = 1.0 / p.load_sensitivity_p;
    inv_p_fz0_ = 1.0 / (p.load_sensitivity_p * p.nominal_load_n);
    kc_ = c0_ * ((1.0 + x0 * x0) / x0) * inv_p_fz0_;
  }
  // cos(C_t atan(w)) = 0 where C_t atan(w) = pi/2: the same argument as a force peak.
  trail_b_ = PeakArgument(p.mf_trail_shape, p.mf_trail_curvature) / p.mf_trail_zero_slip;
}

double MagicFormulaTire::NormalisedSlip(double fz_n, double kappa, double tan_alpha, double mu) const {
  if (!(fz_n > 0.0) || !(mu > 0.0)) return 0.0;
  const double mu_peak = p_.mu_load_sensitivity == 0.0 ? mu : mu * p_.PeakFrictionFactor(fz_n);
  const double stiffness_per_load = load_sensitive_ ? kc_ / (1.0 + (fz_n * inv_p_fz0_) * (fz_n * inv_p_fz0_)) : c0_ / fz_n;
  const double inv = 1.0 / (mu_peak * (1.0 + std::max(kappa, -0.99)));
  const double nx = kappa * KappaScale(mu) * inv;
  const double ny = tan_alpha * (stiffness_per_load * ky_) * inv;
  return std::sqrt(nx * nx + ny * ny);
}

double MagicFormulaTire::Trail(double fz_n, double s) const {
  const double u = trail_b_ * s;
  const double w = u - p_.mf_trail_curvature * (u - std::atan(u));
  return p_.ContactHalfLength(fz_n) / 3.0 * std::cos(p_.mf_trail_shape * std::atan(w));
}

TireForces MagicFormulaTire::ForcesMomentTan(double fz_n, double kappa, double tan_alpha, double mu) const {
  TireForces f = ForcesTan(fz_n, kappa, tan_alpha, mu);
  if (f.fy_n == 0.0) return f;  // no lateral force, no moment (also no load or no slip)
  const double cos_alpha = 1.0 / std::sqrt(1.0 + tan_alpha * tan_alpha);
  f.mz_nm = -Trail(fz_n, NormalisedSlip(fz_n, kappa, tan_alpha, mu)) * cos_alpha * f.fy_n;
  return f;
}

TireForces MagicFormulaTire::ForcesTan(double fz_n, double kappa, double tan_alpha, double mu) const {
  if (!(fz_n > 0.0) || !(mu > 0.0)) return {};
  const double mu_peak = p_.mu_load_sensitivity == 0.0 ? mu : mu * p_.PeakFrictionFactor(fz_n);
  const double d = mu_peak * fz_n;
  double stiffness_per_load;  // C_alpha(Fz) / Fz
  if (load_sensitive_) {
    const double x = fz_n * inv_p_fz0_;
    stiffness_per_load = kc_ / (1.0 + x * x);
  } else {
    stiffness_per_load = c0_ / fz_n;
  }
  // Slips normalised by their peak slips (x B / u_peak, B = stiffness / (C D)).
  const double inv = 1.0 / (mu_peak * (1.0 + std::max(kappa, -0.99)));
  const double nx = kappa * KappaScale(mu) * inv;
  const double ny = tan_alpha * (stiffness_per_load * ky_) * inv;
  const double s = std::sqrt(nx * nx + ny * ny);
  if (s == 0.0) return {};
  const double inv_s = 1.0 / s;
  const double fx0 = d * shape_x_(s * u_peak_x_);
  const double fy0 = d * shape_y_(s * u_peak_y_);
  return {fx0 * (nx * inv_s), -fy0 * (ny * inv_s)};
}

double MagicFormulaTire::PeakFriction(double fz_n, double mu_road) const {
  // Both pure curves peak at D, and the combined force is D on the normalised
  // circle s = 1, so the peak is D / Fz in every direction.
  return mu_road * p_.PeakFrictionFactor(fz_n);
}

}  // namespace mubench
