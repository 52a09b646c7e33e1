#pragma once
// Roads: a friction coefficient per stretch of road and per side, looked up by
// the distance a wheel has travelled along the drive. A front wheel reaches a
// new stretch before the rear wheels; a stretch with different left and right
// friction is a mu-split road.
#include <string>
#include <vector>

namespace mubench {

struct RoadState {
  std::string name;  ///< dry, wet, snow, ice, or the number as given
  double mu = 0.9;
};

/// Parses "dry" (0.9), "wet" (0.6), "snow" (0.2), "ice" (0.05) or a number in
/// (0, 2]. `where` names the option for the error.
RoadState ParseRoadState(const std::string& text, const std::string& where);
/// Named road states with their friction, for `mubench list`.
const std::vector<RoadState>& NamedRoadStates();

struct RoadStretch {
  double start_m = 0.0;  ///< distance along the drive where the stretch begins
  double mu_left = 0.9;
  double mu_right = 0.9;
  std::string name;
};

class Road {
 public:
  Road() = default;
  explicit Road(std::vector<RoadStretch> stretches);  ///< sorted by start_m; the first starts at or before 0
  static Road Uniform(const RoadState& state);

  double Mu(double distance_m, bool left) const;
  const std::vector<RoadStretch>& stretches() const { return stretches_; }

 private:
  std::vector<RoadStretch> stretches_;
};

}  // namespace mubench
