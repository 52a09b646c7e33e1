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
};

const std::vector<ObserverInfo>& Observers();
/// Creates by name; unknown names and options are InputErrors listing what is valid.
std::unique_ptr<Observer> CreateObserver(const std::string& name, const OptionMap& options = {});

}  // namespace mubench
