#pragma once
// Every observer by name: truth, measured, ekf, ukf (and the filters' mu
// variants, which the mu-estimator side wraps).
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/observer.h"
#include "core/options.h"

namespace mubench {

struct ObserverInfo {
  std::string name;
  std::string description;
  std::function<nlohmann::ordered_json()> options;
  std::function<std::unique_ptr<Observer>(const OptionMap&)> create;
  /// Where it comes from: empty when built in, else "plugin PATH".
  std::string origin = {};
};

/// Every observer: the built-in ones, then those plugins registered, in order.
const std::vector<ObserverInfo>& Observers();
/// Adds an observer (a plugin's, estimators/plugin.h); InputError when the
/// name is taken or not valid. Register before running anything.
void RegisterObserver(ObserverInfo info);
/// Creates by name; unknown names and options are InputErrors listing what is valid.
std::unique_ptr<Observer> CreateObserver(const std::string& name, const OptionMap& options = {});

}  // namespace mubench
