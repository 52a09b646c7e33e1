#include "estimators/observer_registry.h"

#include <fmt/format.h>

#include "core/error.h"
#include "estimators/column_observer.h"
#include "estimators/ekf.h"
#include "estimators/ukf.h"

namespace mubench {

namespace {

nlohmann::ordered_json KalmanDescribe() {
  KalmanOptions o;
  OptionBinder b;
  o.Bind(b);
  return b.Describe();
}

template <class Filter>
std::function<std::unique_ptr<Observer>(const OptionMap&)> KalmanFactory(const char* name, bool mu_mode) {
  return [name, mu_mode](const OptionMap& options) -> std::unique_ptr<Observer> {
    return std::make_unique<Filter>(ParseOptions<KalmanOptions>(options, name), mu_mode);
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

const std::vector<ObserverInfo>& Observers() {
  static const std::vector<ObserverInfo> list = {
      {"truth", "the dataset's true_fy/fz/alpha_* columns (simulator truth)", [] { return nlohmann::ordered_json::array(); },
       ColumnFactory("truth", true)},
      {"measured", "the dataset's fy/fz/alpha_* columns (dynamometric hubs or another simulator)",
       [] { return nlohmann::ordered_json::array(); }, ColumnFactory("measured", false)},
      {"ekf", "extended Kalman filter, four-wheel model, axle forces as random walks (Doumiati et al. 2009)", KalmanDescribe,
       KalmanFactory<EkfObserver>("ekf", false)},
      {"ukf", "unscented Kalman filter on the same model (Doumiati et al. 2009)", KalmanDescribe,
       KalmanFactory<UkfObserver>("ukf", false)},
  };
  return list;
}

std::unique_ptr<Observer> CreateObserver(const std::string& name, const OptionMap& options) {
  for (const auto& o : Observers())
    if (o.name == name) return o.create(options);
  std::string valid;
  for (const auto& o : Observers()) valid += (valid.empty() ? "" : ", ") + o.name;
  throw InputError(fmt::format("unknown observer '{}'; valid: {}", name, valid));
}

}  // namespace mubench
