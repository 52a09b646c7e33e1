#pragma once
// Every mu_max estimator, by name. Adding one: its own header, source and test,
// and one line in registry.cc; or out of tree, a plugin (estimators/plugin.h).
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/mu_estimator.h"
#include "core/options.h"

namespace mubench {

class FilterMuEstimator;  // estimators/filter_mu.h

struct EstimatorInfo {
  std::string name;
  std::string description;
  std::string kind;  ///< "window" (sliding-window batch solver), "online", or "vehicle" (reads sensors)
  std::function<nlohmann::ordered_json()> options;  ///< every option with its default
  /// Tire-level estimators (window, online).
  std::function<std::unique_ptr<MuEstimator>(const OptionMap&)> create;
  /// Vehicle-level estimators (kind "vehicle"): sensors in, one estimate per wheel out.
  std::function<std::unique_ptr<FilterMuEstimator>(const OptionMap&)> create_vehicle;
  /// Where it comes from: empty when built in, else "plugin PATH".
  std::string origin = {};
  /// Signals it needs beyond Fy, Fz and alpha, each one of "mz" (the tire's
  /// aligning moment), "steer_torque" (the front axle's moment from the
  /// steering column: front tires of a source that passes the column torque
  /// on), "kappa" (slip ratio) or "fx" (a longitudinal force column), or
  /// several of them joined by '|' when any one will do. The harness runs a
  /// job only where its samples have each, and says why where not.
  std::vector<std::string> inputs = {};
  /// The inputs for a given set of options where they depend on them (trail's
  /// `moment`: the tire's moment, or the column's); empty: `inputs` always.
  std::function<std::vector<std::string>(const OptionMap&)> inputs_for = {};
};

/// Why `samples` (one tire of one force source) cannot feed estimator `e`
/// with `options`: its first input that no sample has, in words; empty when
/// every input is there. `has_fx`: the source has a longitudinal force.
std::string MissingInputs(const EstimatorInfo& e, const std::vector<TireSample>& samples, bool has_fx, const OptionMap& options = {});

/// Every estimator: the built-in ones, then those plugins registered, in order.
const std::vector<EstimatorInfo>& Estimators();
/// Adds an estimator (a plugin's, estimators/plugin.h). InputError when the
/// name is taken or not valid (1-64 of a-z 0-9 _ -), or the kind and create
/// functions do not match. Not thread-safe: register before running anything.
void RegisterEstimator(EstimatorInfo info);
const EstimatorInfo* FindEstimator(const std::string& name);
/// Creates by name, its answers through the claim guard (estimators/claim_guard.h);
/// an unknown name or option is an InputError listing what is valid.
std::unique_ptr<MuEstimator> CreateEstimator(const std::string& name, const OptionMap& options = {});
/// Creates a vehicle-level estimator (ekf_mu, ukf_mu) by name.
std::unique_ptr<FilterMuEstimator> CreateVehicleEstimator(const std::string& name, const OptionMap& options = {});

}  // namespace mubench
