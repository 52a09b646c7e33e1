#include "estimators/gradient_descent.h"

#include <algorithm>
#include <cmath>

#include "core/error.h"

namespace mubench {

void GradientDescentOptions::Bind(OptionBinder& b) {
  online.Bind(b);
  b.Add("step", &step, "fraction of the Gauss-Newton step taken per sample");
  b.Add("regulariser", &regulariser, "eps in the normaliser J^2 + eps Fz^2");
}

bool GradientDescentOptions::IsValid(std::string* error) const {
  if (!online.IsValid(error)) return false;
  if (!(step > 0 && step <= 1) || !(regulariser >= 0)) {
    if (error) *error = "expected step in (0, 1] and regulariser >= 0";
    return false;
  }
  return true;
}

GradientDescentEstimator::GradientDescentEstimator(const GradientDescentOptions& o)
    : OnlineMuEstimator(o.online), o_(o), mu_(o.online.mu_init) {}

double GradientDescentEstimator::StepFraction(const DugoffTerm& t) const {
  // The fraction of the step, times the sample's weight (1 unweighted).
  return t.w == 1.0 ? o_.step : std::min(1.0, o_.step * t.w);
}

bool GradientDescentEstimator::Step(const DugoffTerm& t, double* error_n) {
  const double e = DugoffWindow::Model(t, mu_) - t.y;
  *error_n = e;
  const double j = DugoffWindow::ModelDmu(t, mu_);
  if (j == 0.0) {
    if (!(t.y < o_.online.regime_ratio * t.lin) || !(t.y > 0)) return false;
    // Lower root of b mu^2 - a mu + y = 0 (below the breakpoint since y < lin).
    const double implied = 2.0 * t.y / (t.a + std::sqrt(std::max(t.a * t.a - 4.0 * t.b * t.y, 0.0)));
    mu_ = std::clamp(mu_ + StepFraction(t) * (implied - mu_), o_.online.mu_min, o_.online.mu_max);
    return true;
  }
  mu_ = std::clamp(mu_ - StepFraction(t) * e * j / (j * j + o_.regulariser * t.a * t.a), o_.online.mu_min, o_.online.mu_max);
  return true;
}

std::unique_ptr<MuEstimator> CreateGradientDescent(const OptionMap& options) {
  return std::make_unique<GradientDescentEstimator>(ParseOptions<GradientDescentOptions>(options, "gradient_descent"));
}

}  // namespace mubench
