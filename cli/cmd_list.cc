#include <iostream>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "benchmarks/harness/suite.h"
#include "cli/commands.h"
#include "core/tire_model.h"
#include "core/tire_presets.h"
#include "datasets/vehicle_presets.h"
#include "datasets/road.h"
#include "estimators/observers/observer_registry.h"
#include "estimators/registry.h"
#include "datasets/scenario.h"

namespace mubench::cli {

Action AddList(CLI::App& app) {
  auto json = std::make_shared<bool>(false);
  app.add_flag("--json", *json, "Print everything as JSON, with every option and its default");
  return [json] {
    using Json = nlohmann::ordered_json;
    Json out;
    Json scenarios = Json::array();
    for (const auto& s : BuiltinScenarios()) {
      Json params = Json::array();
      for (const auto& p : s.params) params.push_back({{"key", p.key}, {"default", p.value}, {"help", p.help}});
      scenarios.push_back({{"name", s.name}, {"description", s.description}, {"params", params}});
    }
    Json roads = Json::array();
    for (const auto& r : NamedRoadStates()) roads.push_back({{"name", r.name}, {"mu", r.mu}});
    Json tires = Json::array();
    for (const auto& [n, d] : TireModelNames()) tires.push_back({{"name", n}, {"description", d}});
    Json estimators = Json::array();
    for (const auto& e : Estimators())
    {
      estimators.push_back({{"name", e.name}, {"kind", e.kind}, {"description", e.description}, {"options", e.options()}});
      if (!e.origin.empty()) estimators.back()["origin"] = e.origin;
    }
    out["estimators"] = estimators;
    Json observers = Json::array();
    for (const auto& o : Observers())
    {
      observers.push_back({{"name", o.name}, {"description", o.description}, {"options", o.options()}});
      if (!o.origin.empty()) observers.back()["origin"] = o.origin;
    }
    out["observers"] = observers;
    Json suites = Json::array();
    for (const auto& [n, d] : BuiltinSuites()) suites.push_back({{"name", n}, {"description", d}});
    out["suites"] = suites;
    out["scenarios"] = scenarios;
    out["roads"] = roads;
    out["tire_models"] = tires;
    Json tire_presets = Json::array();
    for (const auto& p : TirePresets()) {
      Json params = Json::object();
      for (const auto& [k, v] : p.params) params[k] = v;
      tire_presets.push_back({{"name", p.name}, {"model", p.model}, {"description", p.description}, {"params", params}});
    }
    out["tire_presets"] = tire_presets;
    Json vehicles = Json::array();
    for (const auto& p : VehiclePresets())
      vehicles.push_back({{"name", p.name}, {"description", p.description}, {"vehicle", VehicleToJson(p.vehicle)},
                          {"drive_share_front", p.chassis.drive_share_front}});
    out["vehicle_presets"] = vehicles;
    if (*json) {
      std::cout << out.dump(2) << "\n";
      return 0;
    }
    const auto from = [](const std::string& origin) { return origin.empty() ? std::string() : fmt::format(" [{}]", origin); };
    for (const auto& e : Estimators())
      std::cout << fmt::format("estimator  {:<20} {} ({}){}\n", e.name, e.description, e.kind, from(e.origin));
    for (const auto& o : Observers()) std::cout << fmt::format("observer   {:<20} {}{}\n", o.name, o.description, from(o.origin));
    for (const auto& s : BuiltinScenarios()) std::cout << fmt::format("scenario   {:<20} {}\n", s.name, s.description);
    for (const auto& r : NamedRoadStates())
      std::cout << fmt::format("road       {:<20} mu = {} (or give any number)\n", r.name, r.mu);
    for (const auto& [n, d] : TireModelNames()) std::cout << fmt::format("tire       {:<20} {}\n", n, d);
    for (const auto& p : TirePresets()) std::cout << fmt::format("tire       {:<20} {} ({} preset)\n", p.name, p.description, p.model);
    for (const auto& p : VehiclePresets()) std::cout << fmt::format("vehicle    {:<20} {}\n", p.name, p.description);
    for (const auto& [n, d] : BuiltinSuites()) std::cout << fmt::format("suite      {:<20} {}\n", n, d);
    return 0;
  };
}

}  // namespace mubench::cli
