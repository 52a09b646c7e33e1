#include "datasets/path.h"

#include <cmath>
#include <numbers>

namespace mubench {

Point2 CirclePath::At(double s) const { return {r_ * std::sin(s / r_), r_ * (1.0 - std::cos(s / r_))}; }

double CosineStep(double u) {
  if (u <= 0.0) return 0.0;
  if (u >= 1.0) return 1.0;
  return 0.5 * (1.0 - std::cos(std::numbers::pi * u));
}

}  // namespace mubench
