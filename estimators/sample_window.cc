#include "estimators/sample_window.h"

#include <fmt/format.h>

namespace mubench {

void WindowCadence::Bind(OptionBinder& b) {
  b.Add("window", &window, "samples per window");
  b.Add("step", &step, "samples between fits");
  b.Add("min_samples", &min_samples, "usable samples a window needs for a fit");
}

bool WindowCadence::IsValid(std::string* error) const {
  std::string m;
  if (window < 10 || window > 1000000) m = fmt::format("window must be in [10, 1000000], found {}", window);
  else if (step < 1 || step > window) m = fmt::format("step must be in [1, window], found {}", step);
  else if (min_samples < 10 || min_samples > window) m = fmt::format("min_samples must be in [10, window], found {}", min_samples);
  if (!m.empty() && error) *error = m;
  return m.empty();
}

}  // namespace mubench
