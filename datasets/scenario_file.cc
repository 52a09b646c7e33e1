#include "datasets/scenario_file.h"

#include <cmath>
#include <functional>
#include <map>
#include <optional>

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include "core/error.h"
#include "core/input_file.h"
#include "core/tire_presets.h"
#include "datasets/scenario.h"
#include "datasets/vehicle_presets.h"
#include "datasets/yaml_document.h"

namespace mubench {

namespace {

class FileContext {
 public:
  explicit FileContext(std::string path) : path_(std::move(path)) {}

  [[noreturn]] void Fail(const YAML::Node& n, const std::string& what) const {
    const YAML::Mark m = n.Mark();
    if (m.line >= 0) throw InputError(fmt::format("{}:{}:{}: {}", path_, m.line + 1, m.column + 1, what));
    throw InputError(fmt::format("{}: {}", path_, what));
  }

  double Number(const YAML::Node& n, const std::string& key) const {
    if (!n.IsScalar()) Fail(n, fmt::format("key '{}': expected a number", key));
    try {
      return n.as<double>();
    } catch (const YAML::Exception&) {
      Fail(n, fmt::format("key '{}': expected a number, found '{}'", key, n.Scalar()));
    }
  }

  std::string String(const YAML::Node& n, const std::string& key) const {
    if (!n.IsScalar()) Fail(n, fmt::format("key '{}': expected a string", key));
    return n.Scalar();
  }

  // Reads a map of numbers into the fields of `table`.
  void Fields(const YAML::Node& map, const std::string& section, const std::map<std::string, double*>& table) const {
    if (!map.IsMap()) Fail(map, fmt::format("key '{}': expected a map", section));
    for (const auto& kv : map) {
      const std::string key = kv.first.Scalar();
      auto it = table.find(key);
      if (it == table.end()) {
        std::string valid;
        for (const auto& [k, p] : table) valid += (valid.empty() ? "" : ", ") + k;
        Fail(kv.first, fmt::format("unknown key '{}.{}'; valid: {}", section, key, valid));
      }
      *it->second = Number(kv.second, section + "." + key);
    }
  }

  const std::string& path() const { return path_; }

 private:
  std::string path_;
};

}  // namespace

RoadLayout ParseStretches(const YAML::Node& node, const std::string& path) {
  FileContext ctx(path);
  if (!node.IsSequence() || node.size() == 0)
    ctx.Fail(node, "key 'stretches': expected a list of stretches, e.g. [{road: dry}, {at_m: 150, road: ice}]");
  RoadLayout out;
  bool split = false;
  for (std::size_t i = 0; i < node.size(); ++i) {
    const YAML::Node st = node[i];
    if (!st.IsMap()) ctx.Fail(st, fmt::format("key 'stretches[{}]': expected a map {{at_m: M, road: R, mu_right: X}}", i));
    std::optional<double> at, right;
    std::optional<RoadState> road;
    for (const auto& kv : st) {
      const std::string k = kv.first.Scalar();
      const std::string key = fmt::format("stretches[{}].{}", i, k);
      if (k == "at_m") {
        at = ctx.Number(kv.second, key);
        if (!std::isfinite(*at)) ctx.Fail(kv.second, fmt::format("key '{}': expected a finite distance (m)", key));
      } else if (k == "road") {
        const std::string text = ctx.String(kv.second, key);
        try {
          road = ParseRoadState(text, fmt::format("key '{}'", key));
        } catch (const InputError& e) {
          ctx.Fail(kv.second, e.what());
        }
      } else if (k == "mu_right") {
        right = ctx.Number(kv.second, key);
        if (!(*right > 0.0) || *right > 2.0) ctx.Fail(kv.second, fmt::format("key '{}': expected a friction in (0, 2], found {}", key, *right));
      } else {
        ctx.Fail(kv.first, fmt::format("unknown key '{}'; valid: at_m, road, mu_right", key));
      }
    }
    if (!road) ctx.Fail(st, fmt::format("key 'stretches[{}].road': required key is missing", i));
    if (i == 0) {
      if (at && *at != 0.0) ctx.Fail(st["at_m"], fmt::format("key 'stretches[0].at_m': the first stretch starts at 0 m, found {}", *at));
      at = 0.0;
    } else if (!at) {
      ctx.Fail(st, fmt::format("key 'stretches[{}].at_m': required key is missing (where the stretch begins, m)", i));
    } else if (!(*at > out.start_m.back())) {
      ctx.Fail(st["at_m"], fmt::format("key 'stretches[{}].at_m': expected a distance beyond the previous stretch's {} m, found {}", i,
                                       out.start_m.back(), *at));
    }
    out.roads.push_back(*road);
    out.start_m.push_back(*at);
    out.mu_right.push_back(right.value_or(road->mu));
    split = split || right.has_value();
  }
  if (!split) out.mu_right.clear();
  return out;
}

SimulationConfig LoadSimulationFile(const std::string& path, const std::string& vehicle_preset) {
  FileContext ctx(path);
  const YAML::Node root = LoadYamlDocument(ReadInputFile(path, kMaxYamlBytes, "a scenario file"), path);
  if (!root.IsMap()) throw InputError(fmt::format("{}: expected a map of keys at the top level", path));
  SimulationConfig cfg;
  cfg.generator = "scenario file " + path;
  if (!root["scenario"]) throw InputError(fmt::format("{}: key 'scenario': required key is missing", path));
  // The noise profile first, so that a `sensors` map refines it wherever it stands.
  if (const YAML::Node n = root["noise"]) {
    const std::string name = ctx.String(n, "noise");
    if (name != "default" && name != "realistic" && name != "none")
      ctx.Fail(n, fmt::format("key 'noise': expected default, realistic or none, found '{}'", name));
    cfg.noise = name != "none";
    if (name == "realistic") {
      cfg.sensors = SensorOptions::Realistic();
      cfg.noise_profile = "realistic";
    }
  }
  // The vehicle preset next, so that `vehicle:` and `chassis:` refine it wherever they stand.
  if (!vehicle_preset.empty()) {
    SelectVehicle(cfg, vehicle_preset, "--vehicle");
  } else if (const YAML::Node n = root["vehicle_preset"]) {
    const std::string name = ctx.String(n, "vehicle_preset");
    try {
      SelectVehicle(cfg, name, "key 'vehicle_preset'");
    } catch (const InputError& e) {
      ctx.Fail(n, e.what());
    }
  }
  std::map<std::string, std::vector<double>> per_road;
  std::map<std::string, YAML::Node> per_road_node;
  // Where the road keys stand, for the checks after the loop.
  std::optional<YAML::Node> stretches_node, roads_node, mode_node, mu_right_node, distance_node;

  for (const auto& kv : root) {
    const std::string key = kv.first.Scalar();
    const YAML::Node& v = kv.second;
    if (key == "scenario") {
      cfg.scenario = ctx.String(v, key);
      if (!FindScenario(cfg.scenario)) {
        std::string valid;
        for (const auto& s : BuiltinScenarios()) valid += (valid.empty() ? "" : ", ") + s.name;
        ctx.Fail(v, fmt::format("key 'scenario': unknown scenario '{}'; valid: {}", cfg.scenario, valid));
      }
    } else if (key == "params") {
      if (!v.IsMap()) ctx.Fail(v, "key 'params': expected a map");
      for (const auto& p : v) {
        const std::string k = p.first.Scalar();
        if (p.second.IsSequence()) {  // one value per road (concatenated runs)
          for (const auto& x : p.second) per_road[k].push_back(ctx.Number(x, "params." + k));
          per_road_node[k] = p.second;
        } else {
          cfg.scenario_params[k] = ctx.Number(p.second, "params." + k);
        }
      }
    } else if (key == "stretches") {
      stretches_node.emplace(v);
      const RoadLayout layout = ParseStretches(v, path);
      cfg.roads = layout.roads;
      cfg.road_start_m = layout.start_m;
      cfg.mu_right = layout.mu_right;
    } else if (key == "distance_m") {
      distance_node.emplace(v);
      cfg.distance_m = ctx.Number(v, key);
      if (!std::isfinite(cfg.distance_m) || !(cfg.distance_m > 0.0))
        ctx.Fail(v, fmt::format("key 'distance_m': expected a positive length (m), found {}", cfg.distance_m));
    } else if (key == "roads" || key == "road") {
      roads_node.emplace(v);
      cfg.roads.clear();
      if (v.IsSequence()) {
        for (const auto& r : v) cfg.roads.push_back(ParseRoadState(ctx.String(r, key), fmt::format("{}:{}:{}", path, r.Mark().line + 1, r.Mark().column + 1)));
      } else {
        cfg.roads.push_back(ParseRoadState(ctx.String(v, key), fmt::format("{}:{}:{}", path, v.Mark().line + 1, v.Mark().column + 1)));
      }
      if (cfg.roads.empty()) ctx.Fail(v, "key 'roads': expected at least one road");
      if (cfg.roads.size() > 1 && cfg.mode == RoadMode::kSingle) cfg.mode = RoadMode::kConcat;
    } else if (key == "mu_right") {
      mu_right_node.emplace(v);
      if (!v.IsSequence()) ctx.Fail(v, "key 'mu_right': expected a list of numbers, one per road");
      cfg.mu_right.clear();
      for (const auto& r : v) {
        const double mu = ctx.Number(r, key);
        if (!(mu > 0.0) || mu > 2.0) ctx.Fail(r, fmt::format("key 'mu_right': expected a friction in (0, 2], found {}", mu));
        cfg.mu_right.push_back(mu);
      }
    } else if (key == "mode") {
      mode_node.emplace(v);
      const std::string m = ctx.String(v, key);
      if (m == "single") cfg.mode = RoadMode::kSingle;
      else if (m == "concat") cfg.mode = RoadMode::kConcat;
      else if (m == "continuous") cfg.mode = RoadMode::kContinuous;
      else ctx.Fail(v, fmt::format("key 'mode': expected single, concat or continuous, found '{}'", m));
    } else if (key == "seed") {
      try {
        cfg.seed = v.as<std::uint64_t>();
      } catch (const YAML::Exception&) {
        ctx.Fail(v, fmt::format("key 'seed': expected a non-negative integer, found '{}'", v.IsScalar() ? v.Scalar() : "?"));
      }
    } else if (key == "rate_hz") {
      cfg.rate_hz = ctx.Number(v, key);
      if (!(cfg.rate_hz > 0.0) || !(cfg.rate_hz <= kMaxRateHz))
        ctx.Fail(v, fmt::format("key 'rate_hz': expected a rate in (0, {}] Hz", kMaxRateHz));
    } else if (key == "internal_rate_hz") {
      cfg.min_internal_rate_hz = ctx.Number(v, key);
      if (!(cfg.min_internal_rate_hz >= 1000.0) || !(cfg.min_internal_rate_hz <= kMaxInternalRateHz))
        ctx.Fail(v, fmt::format("key 'internal_rate_hz': expected 1000 to {} Hz", kMaxInternalRateHz));
    } else if (key == "noise" || key == "vehicle_preset") {
      // Read before the loop.
    } else if (key == "vehicle_mismatch") {
      if (!v.IsMap()) ctx.Fail(v, "key 'vehicle_mismatch': expected a map of mass, cornering_stiffness, cg_position");
      for (const auto& p : v) {
        try {
          cfg.vehicle_mismatch.Set(p.first.Scalar(), ctx.Number(p.second, "vehicle_mismatch." + p.first.Scalar()), "vehicle_mismatch");
        } catch (const InputError& e) {
          ctx.Fail(p.first, e.what());
        }
      }
    } else if (key == "name") {
      cfg.name = ctx.String(v, key);
    } else if (key == "vehicle") {
      if (!v.IsMap()) ctx.Fail(v, "key 'vehicle': expected a map");
      for (const auto& p : v) {
        const double value = ctx.Number(p.second, "vehicle." + p.first.Scalar());
        try {
          ApplyVehicleOverride(cfg.vehicle, p.first.Scalar(), value, "vehicle");
        } catch (const InputError& e) {
          ctx.Fail(p.first, e.what());
        }
      }
    } else if (key == "chassis") {
      auto& c = cfg.chassis;
      ctx.Fields(v, key, {{"wheel_inertia_kgm2", &c.wheel_inertia_kgm2}, {"drag_area_m2", &c.drag_area_m2},
                          {"air_density_kg_m3", &c.air_density_kg_m3}, {"rolling_resistance", &c.rolling_resistance},
                          {"ride_rate_n_per_m", &c.ride_rate_n_per_m}, {"brake_share_front", &c.brake_share_front},
                          {"drive_share_front", &c.drive_share_front}, {"min_slip_speed_mps", &c.min_slip_speed_mps}});
      if (!(c.drive_share_front >= 0.0 && c.drive_share_front <= 1.0))
        ctx.Fail(v, fmt::format("key 'chassis.drive_share_front': expected a number in [0, 1], found {}", c.drive_share_front));
    } else if (key == "tire") {
      // `tire: NAME` or `tire: {model: NAME, KEY: VALUE, ...}`: NAME a preset or a
      // family; the preset is applied first, so the keys refine it in any order.
      auto select = [&](const YAML::Node& n, const char* what) {
        try {
          SelectTire(cfg, ctx.String(n, what), fmt::format("key '{}'", what));
        } catch (const InputError& e) {
          ctx.Fail(n, e.what());
        }
      };
      if (v.IsScalar()) {
        select(v, "tire");
        continue;
      }
      if (!v.IsMap()) ctx.Fail(v, "key 'tire': expected a preset or model name, or a map");
      if (const YAML::Node m = v["model"]) select(m, "tire.model");
      double load_p = -1.0;
      std::map<std::string, double*> table = {{"load_sensitivity_p", &load_p}};
      for (const auto& k : TireParams::Keys()) table[k.name] = &(cfg.tire.*(k.member));
      for (const auto& p : v) {
        const std::string k = p.first.Scalar();
        if (k == "model") continue;
        auto it = table.find(k);
        if (it == table.end()) {
          std::string valid = "model";
          for (const auto& [name, ptr] : table) valid += ", " + name;
          ctx.Fail(p.first, fmt::format("unknown key 'tire.{}'; valid: {}", k, valid));
        }
        *it->second = ctx.Number(p.second, "tire." + k);
      }
      if (load_p >= 0.0) cfg.load_sensitivity_p = load_p;
    } else if (key == "driver") {
      auto& d = cfg.driver;
      ctx.Fields(v, key, {{"update_rate_hz", &d.update_rate_hz}, {"preview_time_s", &d.preview_time_s},
                          {"min_lookahead_m", &d.min_lookahead_m}, {"steer_max_rad", &d.steer_max_rad},
                          {"steer_rate_max_rad_s", &d.steer_rate_max_rad_s}, {"steer_lag_s", &d.steer_lag_s}, {"countersteer_gain_s", &d.countersteer_gain_s},
                          {"speed_kp_per_s", &d.speed_kp_per_s}, {"speed_ki_per_s2", &d.speed_ki_per_s2},
                          {"max_accel_mps2", &d.max_accel_mps2}, {"max_decel_mps2", &d.max_decel_mps2},
                          {"slip_control_threshold", &d.slip_control_threshold}, {"slip_control_band", &d.slip_control_band}});
    } else if (key == "steering") {
      auto& st = cfg.steering;
      ctx.Fields(v, key, {{"assist_gain", &st.assist_gain}, {"friction_nm", &st.friction_nm}, {"friction_rate_rad_s", &st.friction_rate_rad_s}});
      std::string err;
      if (!st.IsValid(&err)) ctx.Fail(v, fmt::format("key '{}'{}", err.substr(0, err.find(':')), err.substr(err.find(':'))));
    } else if (key == "sensors") {
      if (!v.IsMap()) ctx.Fail(v, "key 'sensors': expected a map");
      for (const auto& p : v) {
        SensorNoise* n = cfg.sensors.Find(p.first.Scalar());
        if (!n) {
          std::string valid;
          for (const auto& s : SensorOptions::Names()) valid += (valid.empty() ? "" : ", ") + s;
          ctx.Fail(p.first, fmt::format("unknown key 'sensors.{}'; valid: {}", p.first.Scalar(), valid));
        }
        ctx.Fields(p.second, "sensors." + p.first.Scalar(),
                   {{"sigma", &n->sigma}, {"bias", &n->bias}, {"drift", &n->drift}, {"drift_tau_s", &n->drift_tau_s}});
        if (!(n->drift >= 0.0) || !(n->drift_tau_s > 0.0))
          ctx.Fail(p.second, fmt::format("key 'sensors.{}': drift must be non-negative and drift_tau_s positive", p.first.Scalar()));
        if (!(n->sigma >= 0.0)) ctx.Fail(p.second, fmt::format("key 'sensors.{}.sigma': expected a non-negative number", p.first.Scalar()));
      }
    } else {
      ctx.Fail(kv.first, fmt::format("unknown key '{}'; valid: scenario, params, roads, mu_right, mode, stretches, distance_m, seed, rate_hz, "
                                     "internal_rate_hz, noise, name, vehicle_preset, vehicle, vehicle_mismatch, chassis, tire, driver, steering, sensors", key));
    }
  }
  // A road layout at given distances is one continuous drive; it replaces roads and mu_right.
  if (stretches_node) {
    if (roads_node) ctx.Fail(*roads_node, "key 'roads': 'stretches' gives the roads; use one of them");
    if (mu_right_node) ctx.Fail(*mu_right_node, "key 'mu_right': with 'stretches', give mu_right per stretch");
    if (mode_node && cfg.mode != RoadMode::kContinuous)
      ctx.Fail(*mode_node, "key 'mode': 'stretches' make one continuous drive; mode must be continuous or absent");
    cfg.mode = RoadMode::kContinuous;
    if (distance_node && !(cfg.distance_m > cfg.road_start_m.back()))
      ctx.Fail(*distance_node, fmt::format("key 'distance_m': expected a length beyond the last stretch's start ({} m), found {}",
                                          cfg.road_start_m.back(), cfg.distance_m));
  } else if (distance_node) {
    ctx.Fail(*distance_node, "key 'distance_m': needs 'stretches' (a road layout at given distances)");
  }
  for (const auto& [k, values] : per_road) {
    if (values.size() != cfg.roads.size() || cfg.mode != RoadMode::kConcat)
      ctx.Fail(per_road_node[k], fmt::format("key 'params.{}': a list needs concatenated runs and one value per road ({} roads, {} values)",
                                             k, cfg.roads.size(), values.size()));
    cfg.road_params.resize(cfg.roads.size());
    for (std::size_t i = 0; i < values.size(); ++i) cfg.road_params[i][k] = values[i];
  }
  for (const auto& rp : cfg.road_params) {
    std::map<std::string, double> merged = cfg.scenario_params;
    for (const auto& [k, x] : rp) merged[k] = x;
    try {
      BuildScenario(cfg.scenario, merged, 1);
    } catch (const InputError& e) {
      throw InputError(fmt::format("{}: {}", path, e.what()));
    }
  }
  // Scenario parameters are checked against the scenario here, so the error names the file.
  try {
    BuildScenario(cfg.scenario, cfg.scenario_params, 1);
  } catch (const InputError& e) {
    throw InputError(fmt::format("{}: {}", path, e.what()));
  }
  std::string err;
  if (!cfg.tire.IsValid(&err)) throw InputError(fmt::format("{}: {}", path, err));
  return cfg;
}

}  // namespace mubench
