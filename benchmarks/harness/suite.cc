#include "benchmarks/harness/suite.h"

#include <fstream>
#include <sstream>

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include "core/error.h"
#include "estimators/registry.h"
#include "estimators/observers/observer_registry.h"

namespace mubench {

namespace {

const char* kPaper = R"(name: paper
description: the seed's protocol (Ghandour et al. 2010) - the 60 km/h chicane on dry, wet, snow and ice, simulated apart and concatenated, front-left wheel, windows of 2000 samples at 426 Hz, LM from 0.01, every estimator, forces from truth, the linear_kf baseline, ekf and ukf
datasets:
  - {label: paper-chicane, scenario: chicane, roads: [dry, wet, snow, ice], mode: concat, seed: 1}
forces: [truth, linear_kf, ekf, ukf]
wheels: [fl]
estimators:
  - {name: lm}
  - {name: lm, label: lm-seed, options: {excitation: "false"}}
  - {name: ceres_lm}
  - {name: nlopt}
  - {name: exact}
  - {name: lm_joint}
  - {name: gradient_descent}
  - {name: rls}
  - {name: ekf_mu}
  - {name: ukf_mu}
)";

const char* kQuick = R"(name: quick
description: the CI subset - the seed's chicane on the four roads (also stitched at 60/60/40/30 km/h with drifting sensor biases) and a circle to the limit on a wet road, truth, linear_kf and ukf forces, four estimators
datasets:
  - {label: chicane-4roads, scenario: chicane, roads: [dry, wet, snow, ice], mode: concat, seed: 1}
  - {label: chicane-stitched, scenario: chicane, roads: [dry, wet, snow, ice], mode: concat, seed: 3, noise: realistic, params: {speed_kmh: [60, 60, 40, 30]}}
  - {label: circle-wet, scenario: circle, roads: [wet], mode: single, seed: 2, params: {duration_s: 30}}
forces: [truth, linear_kf, ukf]
wheels: [fl, rl]
estimators:
  - {name: lm}
  - {name: exact}
  - {name: lm_joint}
  - {name: rls}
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
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::ParserException& e) {
    throw InputError(fmt::format("{}:{}:{}: invalid YAML: {}", path, e.mark.line + 1, e.mark.column + 1, e.msg));
  }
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
      GenerateFull(s);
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
      (key == "forces" ? s.forces : s.wheels) = items;
    } else if (key == "datasets") {
      if (!v.IsSequence()) Fail(v, path, "key 'datasets': expected a list");
      for (const auto& d : v) {
        SuiteDataset ds;
        for (const auto& f : d) {
          const std::string k = f.first.Scalar();
          if (k == "label") ds.label = Scalar(f.second, path, k);
          else if (k == "file") ds.file = Scalar(f.second, path, k);
          else if (k == "scenario") ds.scenario = Scalar(f.second, path, k);
          else if (k == "mode") ds.mode = Scalar(f.second, path, k);
          else if (k == "seed") ds.seed = f.second.as<std::uint64_t>();
          else if (k == "noise") {
            const std::string n = Scalar(f.second, path, k);
            if (n != "default" && n != "realistic" && n != "none")
              Fail(f.second, path, fmt::format("key 'noise': expected default, realistic or none, found '{}'", n));
            ds.noise = n != "none";
            if (ds.noise) ds.noise_profile = n;
          } else if (k == "vehicle_mismatch") {
            if (!f.second.IsMap()) Fail(f.second, path, "key 'vehicle_mismatch': expected a map of mass, cornering_stiffness, cg_position");
            for (const auto& p : f.second) {
              const std::string mk = p.first.Scalar();
              if (mk != "mass" && mk != "cornering_stiffness" && mk != "cg_position")
                Fail(p.first, path, fmt::format("unknown vehicle_mismatch key '{}'; valid: mass, cornering_stiffness, cg_position", mk));
              ds.vehicle_mismatch[mk] = p.second.as<double>();
            }
          }
          else if (k == "roads") {
            ds.roads.clear();
            for (const auto& r : f.second) ds.roads.push_back(Scalar(r, path, k));
          } else if (k == "params") {
            for (const auto& p : f.second) {
              if (p.second.IsSequence()) {
                std::size_t i = 0;
                for (const auto& x : p.second) {
                  if (ds.road_params.size() <= i) ds.road_params.resize(i + 1);
                  ds.road_params[i++][p.first.Scalar()] = x.as<double>();
                }
              } else {
                ds.params[p.first.Scalar()] = p.second.as<double>();
              }
            }
          } else {
            Fail(f.first, path,
                 fmt::format("unknown dataset key '{}'; valid: label, file, scenario, roads, mode, seed, noise, vehicle_mismatch, params", k));
          }
        }
        if (!ds.road_params.empty() && (ds.road_params.size() != ds.roads.size() || ds.mode != "concat"))
          Fail(d, path, fmt::format("dataset '{}': a list in params needs mode concat and one value per road", ds.label));
        if (ds.label.empty()) ds.label = ds.file.empty() ? ds.scenario : ds.file;
        s.datasets.push_back(ds);
      }
    } else if (key == "estimators") {
      if (!v.IsSequence()) Fail(v, path, "key 'estimators': expected a list");
      for (const auto& e : v) {
        SuiteEstimator se;
        for (const auto& f : e) {
          const std::string k = f.first.Scalar();
          if (k == "name") se.name = Scalar(f.second, path, k);
          else if (k == "label") se.label = Scalar(f.second, path, k);
          else if (k == "options")
            for (const auto& o : f.second) se.options[o.first.Scalar()] = Scalar(o.second, path, "options");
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

std::vector<std::pair<std::string, std::string>> BuiltinSuites() {
  std::vector<std::pair<std::string, std::string>> out;
  for (const char* t : {kPaper, kQuick, kFull}) {
    const Suite s = Parse(t, "built-in");
    out.push_back({s.name, s.description});
  }
  return out;
}

Suite LoadSuite(const std::string& name_or_file) {
  if (name_or_file == "paper") return Parse(kPaper, "built-in suite 'paper'");
  if (name_or_file == "quick") return Parse(kQuick, "built-in suite 'quick'");
  if (name_or_file == "full") return Parse(kFull, "built-in suite 'full'");
  std::ifstream in(name_or_file);
  if (!in) throw InputError(fmt::format("{}: cannot open file (built-in suites: paper, quick, full)", name_or_file));
  std::stringstream ss;
  ss << in.rdbuf();
  return Parse(ss.str(), name_or_file);
}

}  // namespace mubench
