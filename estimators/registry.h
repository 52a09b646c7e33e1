#pragma once
// Every mu_max estimator, by name. Adding one: its own header, source and test,
// and one line in registry.cc.
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/mu_estimator.h"
#include "core/options.h"
#include "estimators/filter_mu.h"

namespace mubench {

struct EstimatorInfo {
  std::string name;
  std::string description;
  std::string kind;  ///< "window" (sliding-window batch solver), "online", or "vehicle" (reads sensors)
  std::function<nlohmann::ordered_json()> options;  ///< every option with its default
  /// Tire-level estimators (window, online).
  std::function<std::unique_ptr<MuEstimator>(const OptionMap&)> create;
  /// Vehicle-level estimators (kind "vehicle"): sensors in, one estimate per wheel out.
  std::function<std::unique_ptr<FilterMuEstimator>(const OptionMap&)> create_vehicle;
};

const std::vector<EstimatorInfo>& Estimators();
const EstimatorInfo* FindEstimator(const std::string& name);
/// Creates by name; an unknown name or option is an InputError listing what is valid.
std::unique_ptr<MuEstimator> CreateEstimator(const std::string& name, const OptionMap& options = {});
/// Creates a vehicle-level estimator (ekf_mu, ukf_mu) by name.
std::unique_ptr<FilterMuEstimator> CreateVehicleEstimator(const std::string& name, const OptionMap& options = {});

}  // namespace mubench
