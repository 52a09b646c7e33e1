#include "core/tire_model.h"

#include <cmath>

#include <fmt/format.h>

#include "core/brush.h"
#include "core/dugoff.h"
#include "core/error.h"
#include "core/magic_formula.h"

namespace mubench {

double TireParams::CorneringStiffness(double fz_n) const {
  const double c0 = cornering_stiffness_n_per_rad * stiffness_scale;
  if (load_sensitivity_p <= 0.0) return c0;
  // sin(2 atan(x)) = 2x / (1 + x^2): the MF 5.2 form without trigonometry.
  const double x = std::max(fz_n, 0.0) / (load_sensitivity_p * nominal_load_n);
  const double x0 = 1.0 / load_sensitivity_p;
  return c0 * (x / (1.0 + x * x)) * ((1.0 + x0 * x0) / x0);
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
  if (!(mf_shape_lateral > 1.0 && mf_shape_lateral < 2.0)) return fail("mf_shape_lateral", mf_shape_lateral, "a number in (1, 2)");
  if (!(mf_shape_longitudinal > 1.0 && mf_shape_longitudinal < 2.0)) return fail("mf_shape_longitudinal", mf_shape_longitudinal, "a number in (1, 2)");
  if (!(mf_curvature_lateral < 1.0)) return fail("mf_curvature_lateral", mf_curvature_lateral, "a number below 1");
  if (!(mf_curvature_longitudinal < 1.0)) return fail("mf_curvature_longitudinal", mf_curvature_longitudinal, "a number below 1");
  return true;
}

const std::vector<std::pair<std::string, std::string>>& TireModelNames() {
  static const std::vector<std::pair<std::string, std::string>> names = {
      {"magic_formula", "Pacejka Magic Formula, peak mu Fz, load-dependent stiffness independent of mu, combined slip by normalised slip"},
      {"dugoff", "Dugoff model (seed eq. 2-4) with combined slip; the model the estimators assume"},
      {"brush", "brush (Fiala) model with parabolic pressure and combined slip"},
  };
  return names;
}

std::unique_ptr<TireModel> CreateTireModel(const std::string& name, const TireParams& params) {
  std::string err;
  if (!params.IsValid(&err)) throw InputError(err);
  if (name == "magic_formula") return std::make_unique<MagicFormulaTire>(params);
  if (name == "dugoff") return std::make_unique<DugoffTire>(params);
  if (name == "brush") return std::make_unique<BrushTire>(params);
  std::string valid;
  for (const auto& [n, d] : TireModelNames()) valid += (valid.empty() ? "" : ", ") + n;
  throw InputError(fmt::format("unknown tire model '{}'; valid: {}", name, valid));
}

}  // namespace mubench
