#include "datasets/road.h"

#include <algorithm>
#include <charconv>
#include <cmath>

#include <fmt/format.h>

#include "core/error.h"

namespace mubench {

const std::vector<RoadState>& NamedRoadStates() {
  static const std::vector<RoadState> states = {{"dry", 0.9}, {"wet", 0.6}, {"snow", 0.2}, {"ice", 0.05}};
  return states;
}

RoadState ParseRoadState(const std::string& text, const std::string& where) {
  for (const auto& s : NamedRoadStates())
    if (s.name == text) return s;
  double mu = 0.0;
  const char* end = text.data() + text.size();
  auto [ptr, ec] = std::from_chars(text.data(), end, mu);
  if (ec != std::errc() || ptr != end || !std::isfinite(mu) || !(mu > 0.0) || mu > 2.0)
    throw InputError(fmt::format("{}: expected dry, wet, snow, ice or a friction coefficient in (0, 2], found '{}'", where, text));
  return {text, mu};
}

Road::Road(std::vector<RoadStretch> stretches) : stretches_(std::move(stretches)) {
  std::stable_sort(stretches_.begin(), stretches_.end(),
                   [](const RoadStretch& a, const RoadStretch& b) { return a.start_m < b.start_m; });
  if (stretches_.empty()) throw InputError("road: expected at least one stretch");
  for (const auto& s : stretches_)
    if (!(s.mu_left > 0.0) || !(s.mu_right > 0.0))
      throw InputError(fmt::format("road stretch '{}': friction must be positive", s.name));
}

Road Road::Uniform(const RoadState& state) {
  return Road({RoadStretch{-1e12, state.mu, state.mu, state.name}});
}

double Road::Mu(double distance_m, bool left) const {
  // Few stretches: a linear scan from the end is as fast as a search.
  for (auto it = stretches_.rbegin(); it != stretches_.rend(); ++it)
    if (distance_m >= it->start_m) return left ? it->mu_left : it->mu_right;
  const auto& first = stretches_.front();
  return left ? first.mu_left : first.mu_right;
}

}  // namespace mubench
