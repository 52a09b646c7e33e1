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

namespace mubench {

struct EstimatorInfo {
  std::string name;
  std::string description;
  std::string kind;  ///< "window" (sliding-window batch solver) or "online"
  std::function<nlohmann::ordered_json()> options;  ///< every option with its default
  std::function<std::unique_ptr<MuEstimator>(const OptionMap&)> create;
};

const std::vector<EstimatorInfo>& Estimators();
const EstimatorInfo* FindEstimator(const std::string& name);
/// Creates by name; an unknown name or option is an InputError listing what is valid.
std::unique_ptr<MuEstimator> CreateEstimator(const std::string& name, const OptionMap& options = {});

}  // namespace mubench
