#include "estimators/registry.h"

#include "estimators/filter_mu.h"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "core/error.h"
#include "estimators/brush_lm.h"
#include "estimators/ceres_lm.h"
#include "estimators/claim_guard.h"
#include "estimators/exact.h"
#include "estimators/exact_incremental.h"
#include "estimators/gradient_descent.h"
#include "estimators/imm.h"
#include "estimators/lm.h"
#include "estimators/lm_joint.h"
#include "estimators/nlopt_fit.h"
#include "estimators/rls.h"
#include "estimators/slip_slope.h"
#include "estimators/trail.h"

namespace mubench {

namespace {

template <class Options>
std::function<nlohmann::ordered_json()> Describe() {
  return [] {
    Options o;
    OptionBinder b;
    o.Bind(b);
    return b.Describe();
  };
}

template <bool kUnscented>
std::unique_ptr<FilterMuEstimator> CreateFilterMu(const OptionMap& options) {
  return std::make_unique<FilterMuEstimator>(ParseOptions<FilterMuOptions>(options, kUnscented ? "ukf_mu" : "ekf_mu"), kUnscented);
}

}  // namespace

namespace {

std::vector<EstimatorInfo>& Registry() {
  static std::vector<EstimatorInfo> list = {
      {"lm", "the seed's Levenberg-Marquardt on the Dugoff model over a sliding window (Ghandour et al. 2010)", "window",
       Describe<LmOptions>(), CreateLm, nullptr},
      {"ceres_lm", "the seed's cost through Ceres (autodiff, bounded Levenberg-Marquardt)", "window", Describe<CeresLmOptions>(),
       CreateCeresLm, nullptr},
      {"nlopt", "the seed's cost through NLopt (gradient-based or derivative-free, by option)", "window", Describe<NloptOptions>(),
       CreateNlopt, nullptr},
      {"exact", "global minimum of the seed's window cost, piecewise quartic in mu, without iterations", "window",
       Describe<ExactOptions>(), CreateExact, nullptr},
      {"exact_incremental", "exact's global minimum after every sample of a sliding window: a treap over breakpoints, branch and bound over its pieces",
       "window", Describe<ExactIncrementalOptions>(), CreateExactIncremental, nullptr},
      {"lm_joint", "two-parameter Levenberg-Marquardt on mu and a cornering-stiffness scale (avoids the stiffness trap)", "window",
       Describe<LmJointOptions>(), CreateLmJoint, nullptr},
      {"brush_lm", "the seed's window fit with the brush (Fiala) tire instead of Dugoff: Levenberg-Marquardt on mu (option fit_stiffness: and a stiffness scale)",
       "window", Describe<BrushLmOptions>(), CreateBrushLm, nullptr},
      {"trail", "joint window fit of lateral force and aligning moment with the brush tire (or a given Magic Formula shape): mu from the fall of the pneumatic trail, from mz or the steering-column torque (Hsu, Laws, Gerdes 2010)",
       "window", Describe<TrailOptions>(), CreateTrail, nullptr, "", {"mz|steer_torque"}, TrailInputs},
      {"slip_slope", "longitudinal slip slope and curvature under traction or braking: mu from the brush curve of Fx / Fz against kappa over a window, optionally a slope-to-mu map (Gustafsson 1997)",
       "window", Describe<SlipSlopeOptions>(), CreateSlipSlope, nullptr, "", {"kappa", "fx"}},
      {"gradient_descent", "online normalised gradient descent on the Dugoff force error (Haffner, Kozek, Shi 2008)", "online",
       Describe<GradientDescentOptions>(), CreateGradientDescent, nullptr},
      {"rls", "online recursive least squares on Dugoff's linear-in-parameters form (after Liu, Peng 1996)", "online",
       Describe<RlsOptions>(), CreateRls, nullptr},
      {"imm", "interacting multiple models over dry, wet, snow and ice Dugoff modes with Markov switching: road-state probabilities and mu (Blom, Bar-Shalom 1988)",
       "online", Describe<ImmOptions>(), CreateImm, nullptr},
      {"ekf_mu", "the ekf observer's friction state per axle, claimed where the excitation test passes (joint estimation, sensors only)",
       "vehicle", Describe<FilterMuOptions>(), nullptr, CreateFilterMu<false>},
      {"ukf_mu", "the ukf observer's friction state per axle, claimed where the excitation test passes (joint estimation, sensors only)",
       "vehicle", Describe<FilterMuOptions>(), nullptr, CreateFilterMu<true>},
  };
  return list;
}

}  // namespace

const std::vector<EstimatorInfo>& Estimators() { return Registry(); }

namespace {

std::vector<std::string> Alternatives(const std::string& input) {
  std::vector<std::string> out;
  std::size_t start = 0;
  for (;;) {
    const std::size_t bar = input.find('|', start);
    out.push_back(input.substr(start, bar == std::string::npos ? std::string::npos : bar - start));
    if (bar == std::string::npos) return out;
    start = bar + 1;
  }
}

bool IsKnownInput(const std::string& s) { return s == "mz" || s == "steer_torque" || s == "kappa" || s == "fx"; }

std::string InputWords(const std::string& s) {
  if (s == "mz") return "the tire's aligning moment (mz_* or true_mz_*)";
  if (s == "steer_torque") return "the steering-column torque (steer_torque, front tires)";
  if (s == "kappa") return "the slip ratio (kappa_* or true_kappa_*)";
  return "a longitudinal force (fx_* or true_fx_*)";
}

}  // namespace

void RegisterEstimator(EstimatorInfo info) {
  if (!IsValidRegistryName(info.name))
    throw InputError(fmt::format("estimator name '{}' is not valid: 1-64 characters of a-z, 0-9, '_' and '-'", info.name));
  if (const EstimatorInfo* taken = FindEstimator(info.name))
    throw InputError(fmt::format("estimator '{}' is already registered ({})", info.name,
                                 taken->origin.empty() ? "built in" : "by " + taken->origin));
  const bool vehicle = info.kind == "vehicle";
  if (info.kind != "window" && info.kind != "online" && !vehicle)
    throw InputError(fmt::format("estimator '{}': kind '{}' is not window, online or vehicle", info.name, info.kind));
  if (!info.options || (vehicle ? !info.create_vehicle || info.create : !info.create || info.create_vehicle))
    throw InputError(fmt::format("estimator '{}': needs its options and exactly the create function of its kind", info.name));
  for (const auto& input : info.inputs)
    for (const auto& alt : Alternatives(input))
      if (!IsKnownInput(alt))
        throw InputError(fmt::format("estimator '{}': input '{}' is not one of mz, steer_torque, kappa, fx (alternatives joined by '|')", info.name, input));
  Registry().push_back(std::move(info));
}

std::string MissingInputs(const EstimatorInfo& e, const std::vector<TireSample>& samples, bool has_fx, const OptionMap& options) {
  auto has = [&](const std::string& input) {
    if (input == "fx") return has_fx;
    for (const auto& s : samples) {
      if (input == "mz" && std::isfinite(s.mz_nm)) return true;
      if (input == "steer_torque" && std::isfinite(s.axle_mz_nm)) return true;
      if (input == "kappa" && std::isfinite(s.kappa)) return true;
    }
    return false;
  };
  for (const auto& input : e.inputs_for ? e.inputs_for(options) : e.inputs) {
    const auto alts = Alternatives(input);
    if (std::none_of(alts.begin(), alts.end(), has)) {
      std::string words;
      for (std::size_t i = 0; i < alts.size(); ++i) words += (i ? i + 1 == alts.size() ? " or " : ", " : "") + InputWords(alts[i]);
      return fmt::format("needs {}; this tire of this source has none", words);
    }
  }
  return "";
}

const EstimatorInfo* FindEstimator(const std::string& name) {
  for (const auto& e : Estimators())
    if (e.name == name) return &e;
  return nullptr;
}

std::unique_ptr<MuEstimator> CreateEstimator(const std::string& name, const OptionMap& options) {
  const EstimatorInfo* info = FindEstimator(name);
  if (!info) {
    std::string valid;
    for (const auto& e : Estimators()) valid += (valid.empty() ? "" : ", ") + e.name;
    throw InputError(fmt::format("unknown estimator '{}'; valid: {}", name, valid));
  }
  if (!info->create)
    throw InputError(fmt::format("estimator '{}' reads the vehicle's sensors, not tire samples", name));
  // Every answer passes the claim guard (estimators/claim_guard.h): one
  // definition of a claim's evidence for the built-in estimators and plugins.
  return std::make_unique<GuardedEstimator>(info->create(options));
}

std::unique_ptr<FilterMuEstimator> CreateVehicleEstimator(const std::string& name, const OptionMap& options) {
  const EstimatorInfo* info = FindEstimator(name);
  if (!info || !info->create_vehicle) throw InputError(fmt::format("'{}' is not a vehicle-level estimator (ekf_mu, ukf_mu)", name));
  return info->create_vehicle(options);
}

}  // namespace mubench
