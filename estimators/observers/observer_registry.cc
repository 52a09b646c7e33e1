#include "estimators/observers/observer_registry.h"

#include <fmt/format.h>

#include "core/error.h"
#include "estimators/observers/column_observer.h"
#include "estimators/observers/ekf.h"
#include "estimators/observers/linear_kf.h"
#include "estimators/observers/ukf.h"

namespace mubench {

namespace {

nlohmann::ordered_json KalmanDescribe() {
  KalmanOptions o;
  OptionBinder b;
  o.Bind(b);
  return b.Describe();
}

template <class Filter>
std::function<std::unique_ptr<Observer>(const OptionMap&)> KalmanFactory(const char* name) {
  return [name](const OptionMap& options) -> std::unique_ptr<Observer> {
    return std::make_unique<Filter>(ParseOptions<KalmanOptions>(options, name));
  };
}

std::function<std::unique_ptr<Observer>(const OptionMap&)> ColumnFactory(const char* name, bool truth) {
  return [name, truth](const OptionMap& options) -> std::unique_ptr<Observer> {
    OptionBinder b;
    b.Apply(options, name);  // no options: any key is an error
    return std::make_unique<ColumnObserver>(truth);
  };
}

}  // namespace

namespace {

std::vector<ObserverInfo>& Registry() {
  static std::vector<ObserverInfo> list = {
      {"truth", "the dataset's true_fy/fz/alpha_* columns (simulator truth)", [] { return nlohmann::ordered_json::array(); },
       ColumnFactory("truth", true)},
      {"measured", "the dataset's fy/fz/alpha_* columns (dynamometric hubs or another simulator)",
       [] { return nlohmann::ordered_json::array(); }, ColumnFactory("measured", false)},
      {"linear_kf", "linear single-track Kalman filter (vy, r; linear tires with the nominal stiffnesses): the classic baseline",
       [] {
         LinearKfOptions o;
         OptionBinder b;
         o.Bind(b);
         return b.Describe();
       },
       [](const OptionMap& options) -> std::unique_ptr<Observer> {
         return std::make_unique<LinearKfObserver>(ParseOptions<LinearKfOptions>(options, "linear_kf"));
       }},
      {"ekf", "extended Kalman filter: single-track body, axle forces relaxing to a brush tire with stiffness and friction states (Doumiati et al. 2009)", KalmanDescribe,
       KalmanFactory<EkfObserver>("ekf")},
      {"ukf", "unscented Kalman filter on the same model (Doumiati et al. 2009)", KalmanDescribe,
       KalmanFactory<UkfObserver>("ukf")},
  };
  return list;
}

}  // namespace

const std::vector<ObserverInfo>& Observers() { return Registry(); }

void RegisterObserver(ObserverInfo info) {
  if (!IsValidRegistryName(info.name))
    throw InputError(fmt::format("observer name '{}' is not valid: 1-64 characters of a-z, 0-9, '_' and '-'", info.name));
  for (const auto& o : Registry())
    if (o.name == info.name)
      throw InputError(fmt::format("observer '{}' is already registered ({})", info.name,
                                   o.origin.empty() ? "built in" : "by " + o.origin));
  if (!info.options || !info.create)
    throw InputError(fmt::format("observer '{}': needs its options and its create function", info.name));
  Registry().push_back(std::move(info));
}

std::unique_ptr<Observer> CreateObserver(const std::string& name, const OptionMap& options) {
  for (const auto& o : Observers())
    if (o.name == name) return o.create(options);
  std::string valid;
  for (const auto& o : Observers()) valid += (valid.empty() ? "" : ", ") + o.name;
  throw InputError(fmt::format("unknown observer '{}'; valid: {}", name, valid));
}

}  // namespace mubench
