#include "core/tire_model.h"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "core/brush.h"
#include "core/dugoff.h"
#include "core/error.h"
#include "core/magic_formula.h"
#include "core/tmeasy.h"

namespace mubench {

double LoadSensitiveStiffness(double c0, double fz_n, double p, double fz0_n) {
  if (p <= 0.0) return c0;
  // sin(2 atan(x)) = 2x / (1 + x^2): the MF 5.2 form without trigonometry.
  const double x = std::max(fz_n, 0.0) / (p * fz0_n);
  const double x0 = 1.0 / p;
  return c0 * (x / (1.0 + x * x)) * ((1.0 + x0 * x0) / x0);
}

double TireParams::CorneringStiffness(double fz_n) const {
  return LoadSensitiveStiffness(cornering_stiffness_n_per_rad * stiffness_scale, fz_n, load_sensitivity_p, nominal_load_n);
}

double TireParams::PeakFrictionFactor(double fz_n) const {
  if (mu_load_sensitivity == 0.0) return 1.0;  // exactly: today's tires keep the road's mu
  if (!(fz_n > 0.0)) return kMaxLoadFactor;
  const double f = 1.0 + mu_load_sensitivity * std::log2(fz_n / nominal_load_n);
  return std::clamp(f, kMinLoadFactor, kMaxLoadFactor);
}

double TireParams::ContactHalfLength(double fz_n) const {
  return contact_half_length_m * std::sqrt(std::max(fz_n, 0.0) / nominal_load_n);
}

const std::vector<TireParams::Key>& TireParams::Keys() {
  static const std::vector<Key> keys = {
      {"stiffness_scale", &TireParams::stiffness_scale, "truth C_alpha over the dataset's nominal value"},
      {"longitudinal_stiffness_per_n", &TireParams::longitudinal_stiffness_per_n, "C_kappa / Fz"},
      {"longitudinal_stiffness_mu_exponent", &TireParams::longitudinal_stiffness_mu_exponent, "q: C_kappa x mu_road^q (slip stiffness lower on slippery roads), in [0, 2]; 0: the same on every road"},
      {"mf_shape_lateral", &TireParams::mf_shape_lateral, "Magic Formula C_y, in (1, 2)"},
      {"mf_curvature_lateral", &TireParams::mf_curvature_lateral, "Magic Formula E_y, below 1"},
      {"mf_shape_longitudinal", &TireParams::mf_shape_longitudinal, "Magic Formula C_x, in (1, 2)"},
      {"mf_curvature_longitudinal", &TireParams::mf_curvature_longitudinal, "Magic Formula E_x, below 1"},
      {"mu_load_sensitivity", &TireParams::mu_load_sensitivity, "d: peak friction x (1 + d log2(Fz/Fz0)), in [-0.5, 0.5]"},
      {"sliding_friction_ratio", &TireParams::sliding_friction_ratio, "brush: mu_sliding / mu_static, in (0, 1]"},
      {"tm_peak_slip_lateral", &TireParams::tm_peak_slip_lateral, "TMeasy s_My at peak friction 1"},
      {"tm_sliding_slip_lateral", &TireParams::tm_sliding_slip_lateral, "TMeasy s_Sy at peak friction 1"},
      {"tm_sliding_ratio_lateral", &TireParams::tm_sliding_ratio_lateral, "TMeasy F_Sy / F_My, in (0, 1]"},
      {"tm_peak_slip_longitudinal", &TireParams::tm_peak_slip_longitudinal, "TMeasy s_Mx at peak friction 1"},
      {"tm_sliding_slip_longitudinal", &TireParams::tm_sliding_slip_longitudinal, "TMeasy s_Sx at peak friction 1"},
      {"tm_sliding_ratio_longitudinal", &TireParams::tm_sliding_ratio_longitudinal, "TMeasy F_Sx / F_Mx, in (0, 1]"},
      {"contact_half_length_m", &TireParams::contact_half_length_m, "half the contact length at nominal load (m); trail at zero slip a/3"},
      {"mf_trail_shape", &TireParams::mf_trail_shape, "Magic Formula C_t of the pneumatic trail, in (1, 2)"},
      {"mf_trail_curvature", &TireParams::mf_trail_curvature, "Magic Formula E_t of the pneumatic trail, below 1"},
      {"mf_trail_zero_slip", &TireParams::mf_trail_zero_slip, "Magic Formula: normalised slip where the trail crosses zero (1 = force peak)"},
      {"tm_trail_zero_slip", &TireParams::tm_trail_zero_slip, "TMeasy s_y0 (trail zero) at peak friction 1"},
      {"tm_trail_end_slip", &TireParams::tm_trail_end_slip, "TMeasy s_yE (end of the negative trail) at peak friction 1"},
  };
  return keys;
}

void TireParams::Set(const std::string& key, double value, const std::string& where) {
  for (const auto& k : Keys())
    if (key == k.name) {
      this->*(k.member) = value;
      return;
    }
  std::string valid;
  for (const auto& k : Keys()) valid += (valid.empty() ? "" : ", ") + std::string(k.name);
  throw InputError(fmt::format("{}: unknown tire key '{}'; valid: {}", where, key, valid));
}

bool TireParams::IsValid(std::string* error) const {
  auto fail = [&](const char* key, double v, const char* want) {
    if (error) *error = fmt::format("tire.{}: expected {}, found {}", key, want, v);
    return false;
  };
  if (!(cornering_stiffness_n_per_rad > 0)) return fail("cornering_stiffness_n_per_rad", cornering_stiffness_n_per_rad, "a positive number");
  if (!(nominal_load_n > 0)) return fail("nominal_load_n", nominal_load_n, "a positive number");
  if (!(stiffness_scale > 0)) return fail("stiffness_scale", stiffness_scale, "a positive number");
  if (!(load_sensitivity_p >= 0)) return fail("load_sensitivity_p", load_sensitivity_p, "a non-negative number");
  if (!(longitudinal_stiffness_per_n > 0)) return fail("longitudinal_stiffness_per_n", longitudinal_stiffness_per_n, "a positive number");
  if (!(longitudinal_stiffness_mu_exponent >= 0.0 && longitudinal_stiffness_mu_exponent <= 2.0))
    return fail("longitudinal_stiffness_mu_exponent", longitudinal_stiffness_mu_exponent, "a number in [0, 2]");
  if (!(mf_shape_lateral > 1.0 && mf_shape_lateral < 2.0)) return fail("mf_shape_lateral", mf_shape_lateral, "a number in (1, 2)");
  if (!(mf_shape_longitudinal > 1.0 && mf_shape_longitudinal < 2.0)) return fail("mf_shape_longitudinal", mf_shape_longitudinal, "a number in (1, 2)");
  if (!(mf_curvature_lateral < 1.0)) return fail("mf_curvature_lateral", mf_curvature_lateral, "a number below 1");
  if (!(mf_curvature_longitudinal < 1.0)) return fail("mf_curvature_longitudinal", mf_curvature_longitudinal, "a number below 1");
  if (!(mf_curvature_lateral > -10.0)) return fail("mf_curvature_lateral", mf_curvature_lateral, "a number above -10");
  if (!(mf_curvature_longitudinal > -10.0)) return fail("mf_curvature_longitudinal", mf_curvature_longitudinal, "a number above -10");
  if (!(std::abs(mu_load_sensitivity) <= 0.5)) return fail("mu_load_sensitivity", mu_load_sensitivity, "a number in [-0.5, 0.5]");
  if (!(sliding_friction_ratio > 0.0 && sliding_friction_ratio <= 1.0)) return fail("sliding_friction_ratio", sliding_friction_ratio, "a number in (0, 1]");
  if (!(tm_peak_slip_lateral > 0.0 && tm_peak_slip_lateral < 10.0)) return fail("tm_peak_slip_lateral", tm_peak_slip_lateral, "a number in (0, 10)");
  if (!(tm_peak_slip_longitudinal > 0.0 && tm_peak_slip_longitudinal < 10.0)) return fail("tm_peak_slip_longitudinal", tm_peak_slip_longitudinal, "a number in (0, 10)");
  if (!(tm_sliding_slip_lateral > tm_peak_slip_lateral && tm_sliding_slip_lateral < 100.0))
    return fail("tm_sliding_slip_lateral", tm_sliding_slip_lateral, "a number above tm_peak_slip_lateral (and below 100)");
  if (!(tm_sliding_slip_longitudinal > tm_peak_slip_longitudinal && tm_sliding_slip_longitudinal < 100.0))
    return fail("tm_sliding_slip_longitudinal", tm_sliding_slip_longitudinal, "a number above tm_peak_slip_longitudinal (and below 100)");
  if (!(tm_sliding_ratio_lateral > 0.0 && tm_sliding_ratio_lateral <= 1.0)) return fail("tm_sliding_ratio_lateral", tm_sliding_ratio_lateral, "a number in (0, 1]");
  if (!(tm_sliding_ratio_longitudinal > 0.0 && tm_sliding_ratio_longitudinal <= 1.0))
    return fail("tm_sliding_ratio_longitudinal", tm_sliding_ratio_longitudinal, "a number in (0, 1]");
  if (!(contact_half_length_m > 0.0 && contact_half_length_m < 1.0)) return fail("contact_half_length_m", contact_half_length_m, "a number in (0, 1) m");
  if (!(mf_trail_shape > 1.0 && mf_trail_shape < 2.0)) return fail("mf_trail_shape", mf_trail_shape, "a number in (1, 2)");
  if (!(mf_trail_curvature < 1.0 && mf_trail_curvature > -10.0)) return fail("mf_trail_curvature", mf_trail_curvature, "a number in (-10, 1)");
  if (!(mf_trail_zero_slip > 0.0 && mf_trail_zero_slip < 100.0)) return fail("mf_trail_zero_slip", mf_trail_zero_slip, "a number in (0, 100)");
  if (!(tm_trail_zero_slip > 0.0 && tm_trail_zero_slip < 10.0)) return fail("tm_trail_zero_slip", tm_trail_zero_slip, "a number in (0, 10)");
  if (!(tm_trail_end_slip > tm_trail_zero_slip && tm_trail_end_slip < 100.0))
    return fail("tm_trail_end_slip", tm_trail_end_slip, "a number above tm_trail_zero_slip (and below 100)");
  return true;
}

const std::vector<std::pair<std::string, std::string>>& TireModelNames() {
  static const std::vector<std::pair<std::string, std::string>> names = {
      {"magic_formula", "Pacejka Magic Formula, peak mu Fz, load-dependent stiffness independent of mu, combined slip by normalised slip"},
      {"tmeasy", "TMeasy (Hirschberg/Rill): rational rise to F_M at s_M, Hermite fall to F_S at s_S, normalised combined slip"},
      {"dugoff", "Dugoff model (seed eq. 2-4) with combined slip; the model the estimators assume; no aligning moment"},
      {"brush", "brush (Fiala) model with parabolic pressure and combined slip"},
  };
  return names;
}

std::unique_ptr<TireModel> CreateTireModel(const std::string& name, const TireParams& params) {
  std::string err;
  if (!params.IsValid(&err)) throw InputError(err);
  if (name == "magic_formula") return std::make_unique<MagicFormulaTire>(params);
  if (name == "tmeasy") return std::make_unique<TmeasyTire>(params);
  if (name == "dugoff") return std::make_unique<DugoffTire>(params);
  if (name == "brush") return std::make_unique<BrushTire>(params);
  std::string valid;
  for (const auto& [n, d] : TireModelNames()) valid += (valid.empty() ? "" : ", ") + n;
  throw InputError(fmt::format("unknown tire model '{}'; valid: {}", name, valid));
}

double SearchPeakFriction(const TireModel& tire, double fz_n, double mu_road, int steps) {
  double best = 0.0;
  auto take = [&](double kappa, double alpha) {
    const TireForces f = tire.Forces(fz_n, kappa, alpha, mu_road);
    best = std::max(best, std::hypot(f.fx_n, f.fy_n) / fz_n);
  };
  // Quadratic spacing: fine at the small slips where the peaks of real tires are.
  for (int i = 1; i <= steps; ++i) {
    const double q = static_cast<double>(i) / steps;
    take(0.0, 1.5 * q * q);            // slip angle up to 86 deg (tan 14)
    take(4.0 * q * q, 0.0);            // drive slip up to 4
    take(-0.95 * q * q, 0.0);          // brake slip down to -0.95
  }
  const int coarse = std::max(10, steps / 10);
  for (int i = 1; i <= coarse; ++i)
    for (int j = 1; j <= coarse; ++j) {
      const double qi = static_cast<double>(i) / coarse, qj = static_cast<double>(j) / coarse;
      take(-0.95 * qi * qi, 1.5 * qj * qj);
      take(4.0 * qi * qi, 1.5 * qj * qj);
    }
  return best;
}

}  // namespace mubench
