#include "benchmarks/harness/suite.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include "core/error.h"
#include "core/input_file.h"
#include "core/rng.h"
#include "core/tire_presets.h"
#include "datasets/road.h"
#include "datasets/scenario.h"
#include "datasets/scenario_file.h"
#include "datasets/vehicle_presets.h"
#include "datasets/yaml_document.h"
#include "estimators/filter_mu.h"
#include "estimators/observers/observer_registry.h"
#include "estimators/registry.h"

namespace mubench {

namespace {

const char* kPaper = R"(name: paper
description: the seed's protocol (Ghandour et al. 2010) - the 60 km/h chicane on dry, wet, snow and ice, simulated apart and concatenated, windows of 2000 samples at 426 Hz, LM from 0.01, every estimator, forces from truth, the linear_kf baseline, ekf and ukf; instance 0 is the seed's run, 39 more perturb the sensor noise, speed, path, each road's mu and the truth tire's shape; front-left and rear-left wheels
datasets:
  - {label: paper-chicane, scenario: chicane, roads: [dry, wet, snow, ice], mode: concat, seed: 1, instances: 40}
forces: [truth, linear_kf, ekf, ukf]
wheels: [fl, rl]
estimators:
  - {name: lm}
  - {name: lm, label: lm-seed, options: {excitation: "false", change_detection: "false"}}
  - {name: lm, label: lm-no-detection, options: {change_detection: "false"}}
  - {name: ceres_lm}
  - {name: nlopt}
  - {name: exact}
  - {name: exact_incremental}
  - {name: lm_joint}
  - {name: brush_lm}
  - {name: imm}
  - {name: gradient_descent}
  - {name: rls}
  - {name: ekf_mu}
  - {name: ukf_mu}
)";

const char* kFamilies = R"(name: families
description: estimator families beyond Dugoff - the seed's chicane (about 4 m/s^2) on dry, wet, snow and ice and mild traction ramps (0.1, 0.2, 0.3 g), braking at 0.2 g, an ABS stop and brake-in-turn, on the Magic Formula, TMeasy, brush and Dugoff tires, and the ramps on tires whose slip stiffness falls on slippery roads (mf_slip_slope, tmeasy_slip_slope, 16 mu^0.5 per unit slip), truth, measured (hub forces, moments, slip) and ekf forces, front-left; lm, lm_joint and brush_lm against trail (from mz, from the steering column, and trail-mf with the Magic Formula shape and load sensitivity of the default tire, calibrated beforehand) and slip_slope (the peak rule, and slip_slope-map with the 16 mu^0.5 tires' slope-to-mu map); two instances of each (docs/estimators.md)
datasets:
  - {label: chicane-mf, scenario: chicane, roads: [dry, wet, snow, ice], mode: concat, seed: 21, tire: mf_default, instances: 2}
  - {label: chicane-tmeasy, scenario: chicane, roads: [dry, wet, snow, ice], mode: concat, seed: 21, tire: tmeasy_car, instances: 2}
  - {label: chicane-brush, scenario: chicane, roads: [dry, wet, snow, ice], mode: concat, seed: 21, tire: brush, instances: 2}
  - {label: chicane-dugoff, scenario: chicane, roads: [dry, wet, snow, ice], mode: concat, seed: 21, tire: dugoff, instances: 2}
  - {label: traction-0.1g-mf, scenario: traction_ramp, roads: [dry, wet, snow, ice], mode: concat, seed: 22, tire: mf_default, params: {level_g: 0.1}, instances: 2}
  - {label: traction-0.2g-mf, scenario: traction_ramp, roads: [dry, wet, snow, ice], mode: concat, seed: 22, tire: mf_default, params: {level_g: 0.2}, instances: 2}
  - {label: traction-0.3g-mf, scenario: traction_ramp, roads: [dry, wet, snow, ice], mode: concat, seed: 22, tire: mf_default, params: {level_g: 0.3}, instances: 2}
  - {label: traction-0.2g-tmeasy, scenario: traction_ramp, roads: [dry, wet, snow, ice], mode: concat, seed: 22, tire: tmeasy_car, params: {level_g: 0.2}, instances: 2}
  - {label: traction-0.2g-brush, scenario: traction_ramp, roads: [dry, wet, snow, ice], mode: concat, seed: 22, tire: brush, params: {level_g: 0.2}, instances: 2}
  - {label: braking-0.2g-mf, scenario: braking_ramp, roads: [dry, wet, snow, ice], mode: concat, seed: 23, tire: mf_default, params: {level_g: 0.2}, instances: 2}
  - {label: abs-stop-mf, scenario: abs_stop, roads: [dry, wet, snow, ice], mode: concat, seed: 24, tire: mf_default, instances: 2}
  - {label: brake-in-turn-mf, scenario: brake_in_turn, roads: [dry, wet, snow, ice], mode: concat, seed: 25, tire: mf_default, instances: 2}
  - {label: traction-0.1g-mf_slip_slope, scenario: traction_ramp, roads: [dry, wet, snow, ice], mode: concat, seed: 26, tire: mf_slip_slope, params: {level_g: 0.1}, instances: 2}
  - {label: traction-0.2g-mf_slip_slope, scenario: traction_ramp, roads: [dry, wet, snow, ice], mode: concat, seed: 26, tire: mf_slip_slope, params: {level_g: 0.2}, instances: 2}
  - {label: traction-0.3g-mf_slip_slope, scenario: traction_ramp, roads: [dry, wet, snow, ice], mode: concat, seed: 26, tire: mf_slip_slope, params: {level_g: 0.3}, instances: 2}
  - {label: braking-0.2g-mf_slip_slope, scenario: braking_ramp, roads: [dry, wet, snow, ice], mode: concat, seed: 27, tire: mf_slip_slope, params: {level_g: 0.2}, instances: 2}
  - {label: traction-0.2g-tmeasy_slip_slope, scenario: traction_ramp, roads: [dry, wet, snow, ice], mode: concat, seed: 26, tire: tmeasy_slip_slope, params: {level_g: 0.2}, instances: 2}
forces: [truth, measured, ekf]
wheels: [fl]
estimators:
  - {name: lm}
  - {name: lm_joint}
  - {name: brush_lm}
  - {name: trail}
  - {name: trail, label: trail-column, options: {moment: steer_torque}}
  - {name: trail, label: trail-mf, options: {shape: magic_formula, load_sensitivity_p: 2}}
  - {name: slip_slope}
  - {name: slip_slope, label: slip_slope-map, options: {slope_map: "3.58:0.05,5.06:0.1,7.16:0.2,10.12:0.4,12.39:0.6,15.18:0.9,17.53:1.2"}}
)";

const char* kAblation = R"(name: ablation
description: the ablation of the seed's method - the seed's LM (no excitation test, no change detection), with change detection alone, with the excitation test alone, and with both (lm) x the Magic Formula, brush, Dugoff and TMeasy truths x truth, linear_kf, ekf and ukf forces, on the paper's four-road chicane, ten instances each, front-left and rear-left (docs/estimators.md, "Ablation")
datasets:
  - {label: chicane-mf, scenario: chicane, roads: [dry, wet, snow, ice], mode: concat, seed: 41, tire: mf_default, instances: 10}
  - {label: chicane-brush, scenario: chicane, roads: [dry, wet, snow, ice], mode: concat, seed: 42, tire: brush, instances: 10}
  - {label: chicane-dugoff, scenario: chicane, roads: [dry, wet, snow, ice], mode: concat, seed: 43, tire: dugoff, instances: 10}
  - {label: chicane-tmeasy, scenario: chicane, roads: [dry, wet, snow, ice], mode: concat, seed: 44, tire: tmeasy_car, instances: 10}
forces: [truth, linear_kf, ekf, ukf]
wheels: [fl, rl]
estimators:
  - {name: lm, label: lm-seed, options: {excitation: "false", change_detection: "false"}}
  - {name: lm, label: lm-detection, options: {excitation: "false", change_detection: "true"}}
  - {name: lm, label: lm-excitation, options: {excitation: "true", change_detection: "false"}}
  - {name: lm, label: lm-both}
)";

const char* kQuick = R"(name: quick
description: the CI subset - the seed's chicane on the four roads (also stitched at 60/60/40/30 km/h with drifting sensor biases) and a circle to the limit on a wet road, eight instances of each, truth, linear_kf and ukf forces, four estimators
datasets:
  - {label: chicane-4roads, scenario: chicane, roads: [dry, wet, snow, ice], mode: concat, seed: 1, instances: 8}
  - {label: chicane-stitched, scenario: chicane, roads: [dry, wet, snow, ice], mode: concat, seed: 3, noise: realistic, params: {speed_kmh: [60, 60, 40, 30]}, instances: 8}
  - {label: circle-wet, scenario: circle, roads: [wet], mode: single, seed: 2, params: {duration_s: 30}, instances: 8}
forces: [truth, linear_kf, ukf]
wheels: [fl, rl]
estimators:
  - {name: lm}
  - {name: exact}
  - {name: lm_joint}
  - {name: rls}
)";

const char* kTires = R"(name: tires
description: cross-tire conformance - every tire family and preset x two vehicles (midsize, suv) x {the chicane on a dry road at about 4 m/s^2, a circle ramp to the limit on a wet road}, truth and measured forces, every estimator, front-left and rear-left; two instances of each (the second perturbs noise, speed, path, road mu and the tire's shape around the preset) (docs/estimators.md, the cross-tire table)
datasets:
  - {label: mf_default-midsize-chicane, scenario: chicane, roads: [dry], mode: single, seed: 11, tire: mf_default, vehicle: midsize, instances: 2}
  - {label: mf_default-midsize-circle, scenario: circle, roads: [wet], mode: single, seed: 12, tire: mf_default, vehicle: midsize, params: {duration_s: 30}, instances: 2}
  - {label: mf_default-suv-chicane, scenario: chicane, roads: [dry], mode: single, seed: 11, tire: mf_default, vehicle: suv, instances: 2}
  - {label: mf_default-suv-circle, scenario: circle, roads: [wet], mode: single, seed: 12, tire: mf_default, vehicle: suv, params: {duration_s: 30}, instances: 2}
  - {label: mf_early_bend-midsize-chicane, scenario: chicane, roads: [dry], mode: single, seed: 11, tire: mf_early_bend, vehicle: midsize, instances: 2}
  - {label: mf_early_bend-midsize-circle, scenario: circle, roads: [wet], mode: single, seed: 12, tire: mf_early_bend, vehicle: midsize, params: {duration_s: 30}, instances: 2}
  - {label: mf_early_bend-suv-chicane, scenario: chicane, roads: [dry], mode: single, seed: 11, tire: mf_early_bend, vehicle: suv, instances: 2}
  - {label: mf_early_bend-suv-circle, scenario: circle, roads: [wet], mode: single, seed: 12, tire: mf_early_bend, vehicle: suv, params: {duration_s: 30}, instances: 2}
  - {label: mf_peaky-midsize-chicane, scenario: chicane, roads: [dry], mode: single, seed: 11, tire: mf_peaky, vehicle: midsize, instances: 2}
  - {label: mf_peaky-midsize-circle, scenario: circle, roads: [wet], mode: single, seed: 12, tire: mf_peaky, vehicle: midsize, params: {duration_s: 30}, instances: 2}
  - {label: mf_peaky-suv-chicane, scenario: chicane, roads: [dry], mode: single, seed: 11, tire: mf_peaky, vehicle: suv, instances: 2}
  - {label: mf_peaky-suv-circle, scenario: circle, roads: [wet], mode: single, seed: 12, tire: mf_peaky, vehicle: suv, params: {duration_s: 30}, instances: 2}
  - {label: mf_load_sensitive-midsize-chicane, scenario: chicane, roads: [dry], mode: single, seed: 11, tire: mf_load_sensitive, vehicle: midsize, instances: 2}
  - {label: mf_load_sensitive-midsize-circle, scenario: circle, roads: [wet], mode: single, seed: 12, tire: mf_load_sensitive, vehicle: midsize, params: {duration_s: 30}, instances: 2}
  - {label: mf_load_sensitive-suv-chicane, scenario: chicane, roads: [dry], mode: single, seed: 11, tire: mf_load_sensitive, vehicle: suv, instances: 2}
  - {label: mf_load_sensitive-suv-circle, scenario: circle, roads: [wet], mode: single, seed: 12, tire: mf_load_sensitive, vehicle: suv, params: {duration_s: 30}, instances: 2}
  - {label: tmeasy_car-midsize-chicane, scenario: chicane, roads: [dry], mode: single, seed: 11, tire: tmeasy_car, vehicle: midsize, instances: 2}
  - {label: tmeasy_car-midsize-circle, scenario: circle, roads: [wet], mode: single, seed: 12, tire: tmeasy_car, vehicle: midsize, params: {duration_s: 30}, instances: 2}
  - {label: tmeasy_car-suv-chicane, scenario: chicane, roads: [dry], mode: single, seed: 11, tire: tmeasy_car, vehicle: suv, instances: 2}
  - {label: tmeasy_car-suv-circle, scenario: circle, roads: [wet], mode: single, seed: 12, tire: tmeasy_car, vehicle: suv, params: {duration_s: 30}, instances: 2}
  - {label: brush_static_sliding-midsize-chicane, scenario: chicane, roads: [dry], mode: single, seed: 11, tire: brush_static_sliding, vehicle: midsize, instances: 2}
  - {label: brush_static_sliding-midsize-circle, scenario: circle, roads: [wet], mode: single, seed: 12, tire: brush_static_sliding, vehicle: midsize, params: {duration_s: 30}, instances: 2}
  - {label: brush_static_sliding-suv-chicane, scenario: chicane, roads: [dry], mode: single, seed: 11, tire: brush_static_sliding, vehicle: suv, instances: 2}
  - {label: brush_static_sliding-suv-circle, scenario: circle, roads: [wet], mode: single, seed: 12, tire: brush_static_sliding, vehicle: suv, params: {duration_s: 30}, instances: 2}
  - {label: brush-midsize-chicane, scenario: chicane, roads: [dry], mode: single, seed: 11, tire: brush, vehicle: midsize, instances: 2}
  - {label: brush-midsize-circle, scenario: circle, roads: [wet], mode: single, seed: 12, tire: brush, vehicle: midsize, params: {duration_s: 30}, instances: 2}
  - {label: brush-suv-chicane, scenario: chicane, roads: [dry], mode: single, seed: 11, tire: brush, vehicle: suv, instances: 2}
  - {label: brush-suv-circle, scenario: circle, roads: [wet], mode: single, seed: 12, tire: brush, vehicle: suv, params: {duration_s: 30}, instances: 2}
  - {label: dugoff-midsize-chicane, scenario: chicane, roads: [dry], mode: single, seed: 11, tire: dugoff, vehicle: midsize, instances: 2}
  - {label: dugoff-midsize-circle, scenario: circle, roads: [wet], mode: single, seed: 12, tire: dugoff, vehicle: midsize, params: {duration_s: 30}, instances: 2}
  - {label: dugoff-suv-chicane, scenario: chicane, roads: [dry], mode: single, seed: 11, tire: dugoff, vehicle: suv, instances: 2}
  - {label: dugoff-suv-circle, scenario: circle, roads: [wet], mode: single, seed: 12, tire: dugoff, vehicle: suv, params: {duration_s: 30}, instances: 2}
forces: [truth, measured]
wheels: [fl, rl]
estimators:
  - {name: lm}
  - {name: ceres_lm}
  - {name: nlopt}
  - {name: exact}
  - {name: lm_joint}
  - {name: brush_lm}
  - {name: trail}
  - {name: slip_slope}
  - {name: imm}
  - {name: gradient_descent}
  - {name: rls}
  - {name: ekf_mu}
  - {name: ukf_mu}
)";

const char* kTiresQuick = R"(name: tires-quick
description: the CI subset of `tires` - three tire families (the default Magic Formula, TMeasy, a peaky Magic Formula) on the midsize car, the same two manoeuvres, truth and measured forces, four estimators, front-left
datasets:
  - {label: mf_default-midsize-chicane, scenario: chicane, roads: [dry], mode: single, seed: 11, tire: mf_default, vehicle: midsize}
  - {label: mf_default-midsize-circle, scenario: circle, roads: [wet], mode: single, seed: 12, tire: mf_default, vehicle: midsize, params: {duration_s: 30}}
  - {label: tmeasy_car-midsize-chicane, scenario: chicane, roads: [dry], mode: single, seed: 11, tire: tmeasy_car, vehicle: midsize}
  - {label: tmeasy_car-midsize-circle, scenario: circle, roads: [wet], mode: single, seed: 12, tire: tmeasy_car, vehicle: midsize, params: {duration_s: 30}}
  - {label: mf_peaky-midsize-chicane, scenario: chicane, roads: [dry], mode: single, seed: 11, tire: mf_peaky, vehicle: midsize}
  - {label: mf_peaky-midsize-circle, scenario: circle, roads: [wet], mode: single, seed: 12, tire: mf_peaky, vehicle: midsize, params: {duration_s: 30}}
forces: [truth, measured]
wheels: [fl]
estimators:
  - {name: lm}
  - {name: exact}
  - {name: rls}
  - {name: ukf_mu}
)";

const char* kRoads = R"(name: roads
description: road-change detection - continuous drives whose road changes under the car at given distances (dry to ice, ice to dry, wet to snow, snow to wet, ice and snow patches of 20 to 200 m, a mu-split stretch, a five-minute country road with many changes) and uniform country roads of 150 s for false-change rates, truth, linear_kf and ukf forces, nine estimators, front-left and rear-left; two instances of each (the second perturbs noise, speed, path, each road's mu within its class and the tire's shape)
datasets:
  # One change each, 2 chicane runs (313 m, 18.8 s) before and after. At the
  # default 4 m/s^2 dry is unobservable (45 % of the grip), wet observable,
  # snow and ice saturate; the `-hard` chicane (amplitude 2 m, 6 m/s^2) makes dry observable.
  - {label: dry-ice, scenario: chicane, stretches: [{road: dry}, {at_m: 313, road: ice}], distance_m: 626, seed: 21, instances: 2}
  - {label: ice-dry, scenario: chicane, stretches: [{road: ice}, {at_m: 313, road: dry}], distance_m: 626, seed: 22, instances: 2}
  - {label: ice-dry-hard, scenario: chicane, params: {amplitude_m: 2.0}, stretches: [{road: ice}, {at_m: 313, road: dry}], distance_m: 626, seed: 23, instances: 2}
  - {label: dry-wet-hard, scenario: chicane, params: {amplitude_m: 2.0}, stretches: [{road: dry}, {at_m: 313, road: wet}], distance_m: 626, seed: 24, instances: 2}
  - {label: wet-snow, scenario: chicane, stretches: [{road: wet}, {at_m: 313, road: snow}], distance_m: 626, seed: 25, instances: 2}
  - {label: snow-wet, scenario: chicane, stretches: [{road: snow}, {at_m: 313, road: wet}], distance_m: 626, seed: 26, instances: 2}
  # Patches of 20, 50, 100 and 200 m, each 20 m into a chicane run (in its
  # first bend), 313 m apart.
  - label: ice-patches-on-dry
    scenario: chicane
    stretches: [{road: dry}, {at_m: 333, road: ice}, {at_m: 353, road: dry}, {at_m: 646, road: ice}, {at_m: 696, road: dry},
                {at_m: 959, road: ice}, {at_m: 1059, road: dry}, {at_m: 1272, road: ice}, {at_m: 1472, road: dry}]
    distance_m: 1800
    seed: 27
    instances: 2
  - label: snow-patches-on-wet
    scenario: chicane
    stretches: [{road: wet}, {at_m: 333, road: snow}, {at_m: 353, road: wet}, {at_m: 646, road: snow}, {at_m: 696, road: wet},
                {at_m: 959, road: snow}, {at_m: 1059, road: wet}, {at_m: 1272, road: snow}, {at_m: 1472, road: wet}]
    distance_m: 1800
    seed: 28
    instances: 2
  # mu-split: left wheels on dry, right wheels on ice for 313 m, then uniform dry.
  - {label: mu-split-dry-ice, scenario: chicane, stretches: [{road: dry}, {at_m: 313, road: dry, mu_right: 0.05}, {at_m: 626, road: dry}], distance_m: 939, seed: 29, instances: 2}
  # Five minutes of country road (70 km/h) with twelve changes.
  - label: mixed-country-road
    scenario: country_road
    stretches: [{road: dry}, {at_m: 500, road: wet}, {at_m: 1100, road: dry}, {at_m: 1600, road: snow}, {at_m: 1900, road: dry},
                {at_m: 2500, road: ice}, {at_m: 2600, road: dry}, {at_m: 3100, road: wet}, {at_m: 3700, road: snow},
                {at_m: 4000, road: wet}, {at_m: 4600, road: dry}, {at_m: 5200, road: ice}, {at_m: 5250, road: dry}]
    distance_m: 5800
    seed: 30
    instances: 2
  # Uniform roads (no change) at speeds a driver would choose on them.
  - {label: uniform-dry, scenario: country_road, roads: [dry], mode: single, seed: 31, params: {duration_s: 150}, instances: 2}
  - {label: uniform-wet, scenario: country_road, roads: [wet], mode: single, seed: 32, params: {duration_s: 150}, instances: 2}
  - {label: uniform-snow, scenario: country_road, roads: [snow], mode: single, seed: 33, params: {duration_s: 150, speed_kmh: 50}, instances: 2}
  - {label: uniform-ice, scenario: country_road, roads: [ice], mode: single, seed: 34, params: {duration_s: 150, speed_kmh: 25, speed_swing_kmh: 5}, instances: 2}
forces: [truth, linear_kf, ukf]
wheels: [fl, rl]
estimators:
  - {name: lm}
  - {name: lm, label: lm-seed, options: {excitation: "false", change_detection: "false"}}
  - {name: lm, label: lm-no-detection, options: {change_detection: "false"}}
  - {name: exact}
  - {name: exact_incremental}
  - {name: lm_joint}
  - {name: brush_lm}
  - {name: imm}
  - {name: rls}
)";

const char* kBiased = R"(name: biased
description: honesty on observer forces - a ten-minute country drive on dry and wet roads (150 s each, dry, wet, dry, wet, one continuous drive) with the realistic sensors' drifting biases, and the same with the drift x3, truth, linear_kf, ekf and ukf forces, eleven estimators, all four wheels (for the car-level check); two instances of each
datasets:
  - {label: country-dry-wet-biased, scenario: country_road, roads: [dry, wet, dry, wet], mode: continuous, noise: realistic, seed: 41, params: {duration_s: 150}, instances: 2}
  - {label: country-dry-wet-biased-x3, scenario: country_road, roads: [dry, wet, dry, wet], mode: continuous, noise: realistic, drift_scale: 3, seed: 42, params: {duration_s: 150}, instances: 2}
forces: [truth, linear_kf, ekf, ukf]
wheels: [fl, fr, rl, rr]
estimators:
  - {name: lm}
  - {name: lm, label: lm-seed, options: {excitation: "false", change_detection: "false"}}
  - {name: exact}
  - {name: exact_incremental}
  - {name: lm_joint}
  - {name: brush_lm}
  - {name: gradient_descent}
  - {name: rls}
  - {name: imm}
  - {name: ekf_mu}
  - {name: ukf_mu}
)";

const char* kFull = R"(name: full
description: every scenario on the four roads with and without noise, two seeds, concatenated and continuous drives, all force sources, every estimator, all wheels
generate_full: true
)";

std::string Scalar(const YAML::Node& n, const std::string& path, const std::string& key) {
  if (!n.IsScalar()) {
    const auto m = n.Mark();
    throw InputError(fmt::format("{}:{}:{}: key '{}': expected a value", path, m.line + 1, m.column + 1, key));
  }
  return n.Scalar();
}

[[noreturn]] void Fail(const YAML::Node& n, const std::string& path, const std::string& what) {
  const auto m = n.Mark();
  throw InputError(fmt::format("{}:{}:{}: {}", path, m.line + 1, m.column + 1, what));
}

double Number(const YAML::Node& n, const std::string& path, const std::string& key) {
  const std::string t = Scalar(n, path, key);
  char* end = nullptr;
  const double v = std::strtod(t.c_str(), &end);
  if (t.empty() || end != t.c_str() + t.size() || !std::isfinite(v)) Fail(n, path, fmt::format("key '{}': expected a finite number, found '{}'", key, t));
  return v;
}

void GenerateFull(Suite& s) {
  const std::vector<std::string> scenarios = {"chicane", "double_lane_change", "slalom", "sine_steer", "step_steer", "circle",
                                              "straight"};
  for (const auto& sc : scenarios)
    for (const char* road : {"dry", "wet", "snow", "ice"})
      for (bool noise : {true, false})
        for (std::uint64_t seed : {1, 2}) {
          if (!noise && seed > 1) continue;  // noise-free runs do not depend on the seed
          SuiteDataset d;
          d.label = fmt::format("{}-{}-{}-s{}", sc, road, noise ? "noisy" : "clean", seed);
          d.scenario = sc;
          d.roads = {road};
          d.mode = "single";
          d.seed = seed;
          d.noise = noise;
          s.datasets.push_back(d);
        }
  for (const auto& sc : {"chicane", "slalom"})
    for (const char* mode : {"concat", "continuous"}) {
      SuiteDataset d;
      d.label = fmt::format("{}-4roads-{}", sc, mode);
      d.scenario = sc;
      d.roads = {"dry", "wet", "snow", "ice"};
      d.mode = mode;
      s.datasets.push_back(d);
    }
  {
    SuiteDataset d;
    d.label = "chicane-4roads-stitched-realistic";
    d.scenario = "chicane";
    d.roads = {"dry", "wet", "snow", "ice"};
    d.mode = "concat";
    d.noise_profile = "realistic";
    d.road_params = {{{"speed_kmh", 60}}, {{"speed_kmh", 60}}, {{"speed_kmh", 40}}, {{"speed_kmh", 30}}};
    s.datasets.push_back(d);
  }
  s.forces = {"truth", "measured", "linear_kf", "ekf", "ukf"};
  s.wheels = {"fl", "fr", "rl", "rr"};
  for (const auto& e : Estimators()) s.estimators.push_back({e.name, e.name, {}});
}

Suite Parse(const std::string& text, const std::string& path) {
  const YAML::Node root = LoadYamlDocument(text, path);
  if (!root.IsMap()) throw InputError(fmt::format("{}: expected a map at the top level", path));
  Suite s;
  s.source_text = text;
  for (const auto& kv : root) {
    const std::string key = kv.first.Scalar();
    const YAML::Node& v = kv.second;
    if (key == "name") {
      s.name = Scalar(v, path, key);
    } else if (key == "description") {
      s.description = Scalar(v, path, key);
    } else if (key == "generate_full") {
      const std::string g = Scalar(v, path, key);
      if (g != "true" && g != "false") Fail(v, path, fmt::format("key 'generate_full': expected true or false, found '{}'", g));
      if (g == "true") GenerateFull(s);
    } else if (key == "forces" || key == "wheels") {
      if (!v.IsSequence()) Fail(v, path, fmt::format("key '{}': expected a list", key));
      std::vector<std::string> items;
      for (const auto& x : v) items.push_back(Scalar(x, path, key));
      for (const auto& x : items) {
        if (key == "forces") {
          bool known = false;
          for (const auto& o : Observers()) known = known || o.name == x;
          if (!known) Fail(v, path, fmt::format("key 'forces': unknown force source '{}'", x));
        } else if (x != "fl" && x != "fr" && x != "rl" && x != "rr") {
          Fail(v, path, fmt::format("key 'wheels': expected fl, fr, rl or rr, found '{}'", x));
        }
      }
      if (items.empty()) Fail(v, path, fmt::format("key '{}': expected at least one entry", key));
      (key == "forces" ? s.forces : s.wheels) = items;
    } else if (key == "datasets") {
      if (!v.IsSequence()) Fail(v, path, "key 'datasets': expected a list");
      std::set<std::string> labels;
      for (const auto& d : v) {
        if (!d.IsMap()) Fail(d, path, "key 'datasets': each entry is a map ({label: ..., scenario: ...} or {file: ...})");
        SuiteDataset ds;
        int instances = 1;
        std::set<std::string> given;
        for (const auto& f : d) {
          const std::string k = f.first.Scalar();
          const YAML::Node& x = f.second;
          if (!given.insert(k).second) Fail(f.first, path, fmt::format("dataset key '{}' given twice", k));
          if (k == "label") ds.label = Scalar(x, path, k);
          else if (k == "file") ds.file = Scalar(x, path, k);
          else if (k == "map") ds.import_map = Scalar(x, path, k);
          else if (k == "scenario") {
            ds.scenario = Scalar(x, path, k);
            if (!FindScenario(ds.scenario)) Fail(x, path, fmt::format("key 'scenario': unknown scenario '{}'", ds.scenario));
          } else if (k == "mode") {
            ds.mode = Scalar(x, path, k);
            if (ds.mode != "single" && ds.mode != "concat" && ds.mode != "continuous")
              Fail(x, path, fmt::format("key 'mode': expected single, concat or continuous, found '{}'", ds.mode));
          } else if (k == "instances") {
            const std::string t = Scalar(x, path, k);
            int n = 0;
            const auto [ptr, ec] = std::from_chars(t.data(), t.data() + t.size(), n);
            if (ec != std::errc() || ptr != t.data() + t.size() || n < 1 || n > 1000)
              Fail(x, path, fmt::format("key 'instances': expected a whole number from 1 to 1000, found '{}'", t));
            instances = n;
          } else if (k == "instance_axes") {
            if (!x.IsSequence()) Fail(x, path, "key 'instance_axes': expected a list, e.g. [noise, speed, path, road_mu, tire, vehicle]");
            ds.instance_axes.clear();
            for (const auto& a : x) {
              const std::string axis = Scalar(a, path, k);
              if (std::find_if(std::begin(kInstanceAxes), std::end(kInstanceAxes), [&](const char* n) { return axis == n; }) == std::end(kInstanceAxes))
                Fail(a, path, fmt::format("key 'instance_axes': unknown axis '{}'; valid: noise, speed, path, road_mu, tire, vehicle", axis));
              if (std::find(ds.instance_axes.begin(), ds.instance_axes.end(), axis) != ds.instance_axes.end())
                Fail(a, path, fmt::format("key 'instance_axes': axis '{}' given twice", axis));
              ds.instance_axes.push_back(axis);
            }
            if (ds.instance_axes.empty())
              Fail(x, path, "key 'instance_axes': expected at least one axis (with none, every instance would be instance 0 again)");
          } else if (k == "seed") {
            const std::string t = Scalar(x, path, k);
            try {
              std::size_t used = 0;
              ds.seed = std::stoull(t, &used);
              if (used != t.size() || t.front() == '-') throw std::invalid_argument(t);
            } catch (const std::exception&) {
              Fail(x, path, fmt::format("key 'seed': expected a non-negative integer, found '{}'", t));
            }
          } else if (k == "noise") {
            // YAML booleans mean the default profile (true) or none (false).
            std::string n = Scalar(x, path, k);
            if (n == "true") n = "default";
            if (n == "false") n = "none";
            if (n != "default" && n != "realistic" && n != "none")
              Fail(x, path, fmt::format("key 'noise': expected default, realistic, none, true or false, found '{}'", n));
            ds.noise = n != "none";
            ds.noise_profile = ds.noise ? n : "default";
          } else if (k == "drift_scale") {
            ds.drift_scale = Number(x, path, k);
            if (!(ds.drift_scale >= 0.0 && ds.drift_scale <= 100.0))
              Fail(x, path, fmt::format("key 'drift_scale': expected a factor in [0, 100], found {}", ds.drift_scale));
          } else if (k == "vehicle_mismatch") {
            if (!x.IsMap()) Fail(x, path, "key 'vehicle_mismatch': expected a map of mass, cornering_stiffness, cg_position");
            for (const auto& p : x) {
              const std::string mk = p.first.Scalar();
              if (mk != "mass" && mk != "cornering_stiffness" && mk != "cg_position")
                Fail(p.first, path, fmt::format("unknown vehicle_mismatch key '{}'; valid: mass, cornering_stiffness, cg_position", mk));
              ds.vehicle_mismatch[mk] = Number(p.second, path, "vehicle_mismatch." + mk);
            }
          } else if (k == "tire") {
            ds.tire = Scalar(x, path, k);
            std::string model;
            TireParams params;
            try {
              (void)ApplyTireChoice(ds.tire, &model, &params, "key 'tire'");
            } catch (const InputError& e) {
              Fail(x, path, e.what());
            }
          } else if (k == "vehicle") {
            ds.vehicle = Scalar(x, path, k);
            try {
              (void)GetVehiclePreset(ds.vehicle, "key 'vehicle'");
            } catch (const InputError& e) {
              Fail(x, path, e.what());
            }
          } else if (k == "roads") {
            if (!x.IsSequence()) Fail(x, path, "key 'roads': expected a list, e.g. [dry] or [dry, wet, snow, ice]");
            ds.roads.clear();
            for (const auto& r : x) {
              ds.roads.push_back(Scalar(r, path, k));
              try {
                (void)ParseRoadState(ds.roads.back(), "road");
              } catch (const InputError& e) {
                Fail(r, path, fmt::format("key 'roads': {}", e.what()));
              }
            }
            if (ds.roads.empty()) Fail(x, path, "key 'roads': expected at least one road");
          } else if (k == "stretches") {
            const RoadLayout layout = ParseStretches(x, path);
            ds.roads.clear();
            for (const auto& r : layout.roads) ds.roads.push_back(r.name);
            ds.road_start_m = layout.start_m;
            ds.mu_right = layout.mu_right;
          } else if (k == "distance_m") {
            ds.distance_m = Number(x, path, k);
            if (!(ds.distance_m > 0.0)) Fail(x, path, fmt::format("key 'distance_m': expected a positive length (m), found {}", ds.distance_m));
          } else if (k == "params") {
            if (!x.IsMap()) Fail(x, path, "key 'params': expected a map");
            for (const auto& p : x) {
              const std::string pk = p.first.Scalar();
              if (p.second.IsSequence()) {
                if (p.second.size() == 0) Fail(p.second, path, fmt::format("key 'params.{}': expected a number, or a list of one per road; found []", pk));
                std::size_t i = 0;
                for (const auto& y : p.second) {
                  if (ds.road_params.size() <= i) ds.road_params.resize(i + 1);
                  ds.road_params[i++][pk] = Number(y, path, "params." + pk);
                }
              } else {
                ds.params[pk] = Number(p.second, path, "params." + pk);
              }
            }
          } else {
            Fail(f.first, path,
                 fmt::format("unknown dataset key '{}'; valid: label, file, map, scenario, roads, mode, seed, noise, drift_scale, tire, vehicle, vehicle_mismatch, params, stretches, distance_m, instances, instance_axes", k));
          }
        }
        if (!ds.import_map.empty() && ds.file.empty()) Fail(d["map"], path, "key 'map': needs 'file' (the log the map reads)");
        if (!ds.file.empty()) {
          // A map file, like the log, is relative to the suite file.
          const auto suite_dir = std::filesystem::path(path).parent_path();
          const bool map_is_file = ds.import_map.find('/') != std::string::npos || ds.import_map.ends_with(".yaml") || ds.import_map.ends_with(".yml");
          if (map_is_file && std::filesystem::path(ds.import_map).is_relative() && !suite_dir.empty() && path.find("built-in") == std::string::npos)
            ds.import_map = (suite_dir / ds.import_map).string();
          for (const char* sim : {"scenario", "roads", "stretches", "distance_m", "mode", "seed", "instances", "instance_axes", "noise", "drift_scale", "tire", "vehicle", "vehicle_mismatch", "params"})
            if (given.count(sim))
              Fail(d, path, fmt::format("dataset '{}': 'file' and '{}' exclude each other (a file is read, not simulated)", ds.file, sim));
          // Relative to the suite file, not to the working folder.
          const auto dir = std::filesystem::path(path).parent_path();
          if (std::filesystem::path(ds.file).is_relative() && !dir.empty() && path.find("built-in") == std::string::npos)
            ds.file = (dir / ds.file).string();
        }
        // A road layout at given distances is one continuous drive.
        if (given.count("stretches")) {
          if (given.count("roads")) Fail(d["roads"], path, "key 'roads': 'stretches' gives the roads; use one of them");
          if (given.count("mode") && ds.mode != "continuous")
            Fail(d["mode"], path, "key 'mode': 'stretches' make one continuous drive; mode must be continuous or absent");
          ds.mode = "continuous";
          if (ds.distance_m > 0.0 && !(ds.distance_m > ds.road_start_m.back()))
            Fail(d["distance_m"], path, fmt::format("key 'distance_m': expected a length beyond the last stretch's start ({} m), found {}",
                                                    ds.road_start_m.back(), ds.distance_m));
        } else if (given.count("distance_m")) {
          Fail(d["distance_m"], path, "key 'distance_m': needs 'stretches' (a road layout at given distances)");
        }
        if (!ds.road_params.empty() && (ds.road_params.size() != ds.roads.size() || ds.mode != "concat"))
          Fail(d, path, fmt::format("dataset '{}': a list in params needs mode concat and one value per road", ds.label));
        if (ds.mode == "single" && ds.roads.size() > 1)
          Fail(d, path, fmt::format("dataset '{}': {} roads need mode concat or continuous", ds.label, ds.roads.size()));
        if (ds.file.empty()) {
          // Parameters are checked against the scenario now, not in the middle of a run.
          try {
            for (std::size_t i = 0; i < std::max<std::size_t>(1, ds.road_params.size()); ++i) {
              auto merged = ds.params;
              if (!ds.road_params.empty())
                for (const auto& [pk, pv] : ds.road_params[i]) merged[pk] = pv;
              (void)BuildScenario(ds.scenario, merged, 1);
            }
          } catch (const InputError& e) {
            Fail(d, path, e.what());
          }
        }
        if (ds.label.empty()) ds.label = ds.file.empty() ? ds.scenario : ds.file;
        if (!labels.insert(ds.label).second) Fail(d, path, fmt::format("dataset label '{}' is used twice; labels must be unique", ds.label));
        if (given.count("instance_axes") && instances == 1)
          Fail(d["instance_axes"], path, "key 'instance_axes': needs 'instances' of 2 or more (instance 0 is the entry as written)");
        if (instances == 1) {
          s.datasets.push_back(ds);
        } else {
          ds.instance_of = ds.label;
          for (int k = 0; k < instances; ++k) {
            SuiteDataset inst = InstanceOf(ds, k);
            if (k > 0 && !labels.insert(inst.label).second)
              Fail(d, path, fmt::format("dataset label '{}' (instance {} of '{}') is used twice; labels must be unique", inst.label, k, ds.label));
            s.datasets.push_back(std::move(inst));
          }
        }
      }
    } else if (key == "estimators") {
      if (!v.IsSequence()) Fail(v, path, "key 'estimators': expected a list");
      for (const auto& e : v) {
        if (!e.IsMap()) Fail(e, path, "key 'estimators': each entry is a map ({name: ..., label: ..., options: {...}})");
        SuiteEstimator se;
        for (const auto& f : e) {
          const std::string k = f.first.Scalar();
          if (k == "name") se.name = Scalar(f.second, path, k);
          else if (k == "label") se.label = Scalar(f.second, path, k);
          else if (k == "options") {
            if (!f.second.IsMap()) Fail(f.second, path, "key 'options': expected a map of KEY: VALUE");
            for (const auto& o : f.second) se.options[o.first.Scalar()] = Scalar(o.second, path, "options");
          }
          else Fail(f.first, path, fmt::format("unknown estimator key '{}'; valid: name, label, options", k));
        }
        if (!FindEstimator(se.name)) Fail(e, path, fmt::format("unknown estimator '{}'", se.name));
        // Options are checked now, not in the middle of a run.
        try {
          if (FindEstimator(se.name)->create) (void)CreateEstimator(se.name, se.options);
          else (void)CreateVehicleEstimator(se.name, se.options);
        } catch (const InputError& err) {
          Fail(e, path, err.what());
        }
        if (se.label.empty()) se.label = se.name;
        for (const auto& other : s.estimators)
          if (other.label == se.label) Fail(e, path, fmt::format("estimator label '{}' is used twice; give each a unique label", se.label));
        s.estimators.push_back(se);
      }
    } else {
      Fail(kv.first, path, fmt::format("unknown key '{}'; valid: name, description, datasets, forces, wheels, estimators", key));
    }
  }
  if (s.name.empty()) throw InputError(fmt::format("{}: key 'name': required key is missing", path));
  if (s.datasets.empty() || s.estimators.empty())
    throw InputError(fmt::format("{}: a suite needs at least one dataset and one estimator", path));
  return s;
}

}  // namespace

Suite ParseSuite(const std::string& text, const std::string& where) { return Parse(text, where); }

std::vector<std::pair<std::string, std::string>> BuiltinSuites() {
  std::vector<std::pair<std::string, std::string>> out;
  for (const char* t : {kPaper, kQuick, kTires, kTiresQuick, kRoads, kFamilies, kAblation, kBiased, kFull}) {
    const Suite s = Parse(t, "built-in");
    out.push_back({s.name, s.description});
  }
  return out;
}

Suite LoadSuite(const std::string& name_or_file) {
  if (name_or_file == "paper") return Parse(kPaper, "built-in suite 'paper'");
  if (name_or_file == "quick") return Parse(kQuick, "built-in suite 'quick'");
  if (name_or_file == "full") return Parse(kFull, "built-in suite 'full'");
  if (name_or_file == "tires") return Parse(kTires, "built-in suite 'tires'");
  if (name_or_file == "tires-quick") return Parse(kTiresQuick, "built-in suite 'tires-quick'");
  if (name_or_file == "roads") return Parse(kRoads, "built-in suite 'roads'");
  if (name_or_file == "families") return Parse(kFamilies, "built-in suite 'families'");
  if (name_or_file == "ablation") return Parse(kAblation, "built-in suite 'ablation'");
  if (name_or_file == "biased") return Parse(kBiased, "built-in suite 'biased'");
  if (!std::ifstream(name_or_file))
    throw InputError(fmt::format("{}: cannot open file (built-in suites: paper, quick, tires, tires-quick, roads, families, ablation, biased, full)", name_or_file));
  return Parse(ReadInputFile(name_or_file, kMaxYamlBytes, "a suite file"), name_or_file);
}

namespace {

bool HasAxis(const SuiteDataset& d, const char* axis) {
  return std::find(d.instance_axes.begin(), d.instance_axes.end(), axis) != d.instance_axes.end();
}

// A generator of its own per (seed, k, stream): instance k draws the same
// whatever N is, and one axis's draws do not move another's.
Rng InstanceRng(std::uint64_t seed, int k, std::uint64_t stream) {
  std::uint64_t z = seed * 0x9E3779B97F4A7C15ull + static_cast<std::uint64_t>(k) * 0xBF58476D1CE4E5B9ull + stream * 0xD6E8FEB86659FD93ull;
  z = (z ^ (z >> 31)) * 0x94D049BB133111EBull;
  return Rng(z ^ (z >> 29));
}

}  // namespace

SuiteDataset InstanceOf(const SuiteDataset& entry, int k) {
  SuiteDataset d = entry;
  d.instance = k;
  if (d.instance_of.empty()) d.instance_of = entry.label;
  if (k == 0) return d;
  d.label = fmt::format("{}#{}", entry.label, k);
  // Stream 0 draws in a fixed order whatever the axes: noise seed, speed,
  // amplitude, each road's mu.
  Rng rng = InstanceRng(entry.seed, k, 0);
  auto around = [](Rng& g, double share) { return 1.0 + share * (2.0 * g.Uniform() - 1.0); };
  const auto noise_seed = static_cast<std::uint64_t>(rng.Uniform() * 0x1.0p53);
  if (HasAxis(entry, "noise")) d.seed = noise_seed;
  const ScenarioInfo* info = FindScenario(d.scenario);
  auto scale = [&](const char* key, double factor) {
    if (!info) return;
    double base = NAN;
    for (const auto& p : info->params)
      if (p.key == key) base = p.value;
    if (std::isnan(base)) return;  // the scenario has no such parameter
    const auto it = entry.params.find(key);
    d.params[key] = (it != entry.params.end() ? it->second : base) * factor;
    for (std::size_t r = 0; r < d.road_params.size(); ++r) {
      const auto rt = entry.road_params[r].find(key);
      if (rt != entry.road_params[r].end()) d.road_params[r][key] = rt->second * factor;
    }
  };
  const double speed = around(rng, kInstanceSpeed), amplitude = around(rng, kInstanceAmplitude);
  if (HasAxis(entry, "speed")) scale("speed_kmh", speed);
  if (HasAxis(entry, "path")) {
    scale("amplitude_m", amplitude);
    scale("offset_m", amplitude);
  }
  d.road_mu.clear();
  for (const auto& road : d.roads) {
    const double u = rng.Uniform();
    double mu = NAN;
    for (const auto& r : kInstanceMu)
      if (road == r.road) mu = r.lo + u * (r.hi - r.lo);
    d.road_mu.push_back(HasAxis(entry, "road_mu") ? mu : NAN);  // NaN: the road keeps its mu
  }
  if (HasAxis(entry, "tire")) {
    // The shape of the tire as named (its preset, or the default truth).
    std::string family = "magic_formula";
    TireParams tire;
    if (!entry.tire.empty()) (void)ApplyTireChoice(entry.tire, &family, &tire, "suite dataset " + entry.label);
    for (const auto& [key, value] : entry.tire_params) tire.Set(key, value, "suite dataset " + entry.label);
    Rng g = InstanceRng(entry.seed, k, 1);
    for (const auto& r : kInstanceTireShape) {
      if (family != r.family) continue;
      const double u = 2.0 * g.Uniform() - 1.0;
      double base = NAN;
      for (const auto& key : TireParams::Keys())
        if (std::string(key.name) == r.key) base = tire.*(key.member);
      const double v = r.relative ? base * (1.0 + r.spread * u) : base + r.spread * u;
      d.tire_params[r.key] = std::clamp(v, r.lo, r.hi);
    }
  }
  if (HasAxis(entry, "vehicle")) {
    Rng g = InstanceRng(entry.seed, k, 2);
    for (const auto& r : kInstanceVehicleMismatch) d.vehicle_mismatch[r.key] += r.spread * (2.0 * g.Uniform() - 1.0);
  }
  return d;
}

std::string SplitSeedHash(std::uint64_t split_seed) {
  const std::string text = std::to_string(split_seed);
  std::uint64_t h = 1469598103934665603ull;
  for (unsigned char c : text) h = (h ^ c) * 1099511628211ull;
  return fmt::format("{:016x}", h);
}

Suite TestSplitOf(const Suite& dev, std::uint64_t split_seed) {
  Suite t = dev;
  t.datasets.clear();
  // Entries in order, each once (an entry with instances appears N times in dev).
  std::vector<std::pair<SuiteDataset, int>> entries;
  for (const auto& d : dev.datasets) {
    if (!d.file.empty()) {
      t.datasets.push_back(d);
      continue;
    }
    if (d.instance > 0) {
      ++entries.back().second;
      continue;
    }
    SuiteDataset e = d;
    e.label = d.instance_of.empty() ? d.label : d.instance_of;
    entries.push_back({e, 1});
  }
  for (auto& [entry, n] : entries) {
    const bool lateral = entry.scenario == "chicane" || entry.scenario == "circle" || entry.scenario == "country_road";
    // The variants instance k cycles through.
    struct Variant {
      std::string scenario, tire;
      std::map<std::string, double> tire_params;
    };
    std::vector<Variant> variants = {{entry.scenario, entry.tire, entry.tire_params}};
    if (lateral)
      for (const char* sc : kHeldOutScenarios) variants.push_back({sc, entry.tire, entry.tire_params});
    for (const auto& ht : kHeldOutTires) {
      Variant v{entry.scenario, ht.family, {}};
      for (const auto& [k, x] : ht.params) v.tire_params[k] = x;
      variants.push_back(v);
    }
    SuiteDataset base = entry;
    std::uint64_t z = entry.seed ^ (split_seed * 0x9E3779B97F4A7C15ull + 0x632BE59BD9B4E019ull);
    z = (z ^ (z >> 31)) * 0x94D049BB133111EBull;
    base.seed = z ^ (z >> 29);
    base.instance_of = entry.label + "@test";
    if (base.instance_axes.empty()) base.instance_axes = {"noise", "speed", "path", "road_mu", "tire"};
    for (int k = 0; k < n; ++k) {
      // Where an entry starts in the cycle: from the split seed and its label,
      // so that suites of few instances per entry still meet the held-out kinds.
      std::uint64_t o = split_seed * 0xD6E8FEB86659FD93ull;
      for (unsigned char ch : entry.label) o = (o ^ ch) * 1099511628211ull;
      const Variant& v = variants[(static_cast<std::size_t>(k) + static_cast<std::size_t>(o % variants.size())) % variants.size()];
      SuiteDataset e = base;
      if (v.scenario != entry.scenario) {
        // Another manoeuvre: the entry's parameters that it does not have are dropped.
        e.scenario = v.scenario;
        const ScenarioInfo* info = FindScenario(v.scenario);
        auto keep = [&](std::map<std::string, double>& m) {
          for (auto it = m.begin(); it != m.end();) {
            bool known = false;
            for (const auto& p : info->params) known = known || p.key == it->first;
            it = known ? std::next(it) : m.erase(it);
          }
        };
        keep(e.params);
        for (auto& m : e.road_params) keep(m);
      }
      e.tire = v.tire;
      e.tire_params = v.tire_params;
      SuiteDataset inst = InstanceOf(e, k + 1);  // never instance 0: every one is drawn
      inst.instance = k;
      inst.label = fmt::format("{}@test#{}", entry.label, k);
      inst.instance_of = entry.label + "@test";
      t.datasets.push_back(std::move(inst));
    }
  }
  t.source_text = dev.source_text + "\n# split: test\n";
  t.split = "test";
  t.split_seed_hash = SplitSeedHash(split_seed);
  return t;
}

}  // namespace mubench
