#include "core/tire_presets.h"

#include <fmt/format.h>

#include "core/error.h"

namespace mubench {

const std::vector<TirePreset>& TirePresets() {
  // Magic Formula shape keys are all given by every MF preset, so that a
  // preset chosen on top of a scenario file's tire map means the same curve.
  static const std::vector<TirePreset> presets = {
      {"mf_default", "magic_formula", "the default truth: Magic Formula C 1.3, E -0.5, peak at the road's mu for every load",
       {{"mf_shape_lateral", 1.3}, {"mf_curvature_lateral", -0.5}, {"mf_shape_longitudinal", 1.65},
        {"mf_curvature_longitudinal", -0.5}, {"mu_load_sensitivity", 0.0}, {"longitudinal_stiffness_mu_exponent", 0.0}}},
      {"mf_early_bend", "magic_formula", "Magic Formula C 1.2, E 0.6: bends earlier than the default (26 % below linear at 3 deg on dry, the default 17 %), late flat peak",
       {{"mf_shape_lateral", 1.2}, {"mf_curvature_lateral", 0.6}, {"mf_shape_longitudinal", 1.4},
        {"mf_curvature_longitudinal", 0.3}, {"mu_load_sensitivity", 0.0}, {"longitudinal_stiffness_mu_exponent", 0.0}}},
      {"mf_peaky", "magic_formula", "Magic Formula C 1.7, E -2: stays linear longer, sharp peak near 5.5 deg, strong fall-off (sliding at 45 % of the peak)",
       {{"mf_shape_lateral", 1.7}, {"mf_curvature_lateral", -2.0}, {"mf_shape_longitudinal", 1.7},
        {"mf_curvature_longitudinal", -1.5}, {"mu_load_sensitivity", 0.0}, {"longitudinal_stiffness_mu_exponent", 0.0}}},
      {"mf_load_sensitive", "magic_formula", "the default Magic Formula whose peak friction falls 10 % per doubling of the load",
       {{"mf_shape_lateral", 1.3}, {"mf_curvature_lateral", -0.5}, {"mf_shape_longitudinal", 1.65},
        {"mf_curvature_longitudinal", -0.5}, {"mu_load_sensitivity", -0.1}, {"longitudinal_stiffness_mu_exponent", 0.0}}},
      {"mf_slip_slope", "magic_formula", "the default Magic Formula whose slip stiffness falls on slippery roads as mu^0.5 (16 per unit slip at mu 1; 15.2 dry, 12.4 wet, 7.2 snow, 3.6 ice): the slip-slope hypothesis",
       {{"mf_shape_lateral", 1.3}, {"mf_curvature_lateral", -0.5}, {"mf_shape_longitudinal", 1.65},
        {"mf_curvature_longitudinal", -0.5}, {"mu_load_sensitivity", 0.0}, {"longitudinal_stiffness_mu_exponent", 0.5}}},
      {"tmeasy_car", "tmeasy", "TMeasy passenger-car tire (Rill's typical values): peak slip 0.20, sliding at 0.95 F_M from slip 0.80, at mu 1",
       {{"tm_peak_slip_lateral", 0.20}, {"tm_sliding_slip_lateral", 0.80}, {"tm_sliding_ratio_lateral", 0.95},
        {"tm_peak_slip_longitudinal", 0.11}, {"tm_sliding_slip_longitudinal", 0.50}, {"tm_sliding_ratio_longitudinal", 0.95},
        {"mu_load_sensitivity", 0.0}, {"longitudinal_stiffness_mu_exponent", 0.0}}},
      {"tmeasy_slip_slope", "tmeasy", "the TMeasy car tire whose slip stiffness falls on slippery roads as mu^0.5 (as mf_slip_slope)",
       {{"tm_peak_slip_lateral", 0.20}, {"tm_sliding_slip_lateral", 0.80}, {"tm_sliding_ratio_lateral", 0.95},
        {"tm_peak_slip_longitudinal", 0.11}, {"tm_sliding_slip_longitudinal", 0.50}, {"tm_sliding_ratio_longitudinal", 0.95},
        {"mu_load_sensitivity", 0.0}, {"longitudinal_stiffness_mu_exponent", 0.5}}},
      {"brush_static_sliding", "brush", "brush with sliding friction 0.8 x static: peaks at 0.816 x the road's mu, slides at 0.8",
       {{"sliding_friction_ratio", 0.8}, {"mu_load_sensitivity", 0.0}, {"longitudinal_stiffness_mu_exponent", 0.0}}},
  };
  return presets;
}

const TirePreset* FindTirePreset(const std::string& name) {
  for (const auto& p : TirePresets())
    if (p.name == name) return &p;
  return nullptr;
}

std::string TireChoiceNames() {
  std::string out;
  for (const auto& p : TirePresets()) out += (out.empty() ? "" : ", ") + p.name;
  for (const auto& [n, d] : TireModelNames()) out += ", " + n;
  return out;
}

bool ApplyTireChoice(const std::string& name, std::string* model, TireParams* params, const std::string& where) {
  if (const TirePreset* p = FindTirePreset(name)) {
    *model = p->model;
    for (const auto& [k, v] : p->params) params->Set(k, v, "tire preset " + p->name);
    return true;
  }
  for (const auto& [n, d] : TireModelNames())
    if (n == name) {
      *model = n;
      return false;
    }
  throw InputError(fmt::format("{}: unknown tire model '{}'; valid presets and models: {}", where, name, TireChoiceNames()));
}

}  // namespace mubench
