#pragma once
// `gradient_descent`: online, one normalised gradient step per sample on the
// squared Dugoff force error (after Haffner, Kozek, Shi, AVEC 2008):
//   e = y_model(mu) - y,  J = dy_model/dmu,
//   mu <- clamp(mu - step e J / (J^2 + eps Fz^2), mu_min, mu_max).
// Normalising by J^2 makes the step a fraction `step` of the Gauss-Newton
// step, whatever the load; eps keeps it finite as J -> 0. Samples outside the
// mu-sensitive region have J = 0 and leave mu unchanged, with one exception:
// where the estimate sits above a sample's breakpoint but the sample shows
// saturation (force below regime_ratio x linear, so mu < breakpoint), the
// gradient is zero on the wrong side; the estimate then moves the fraction
// `step` towards the mu that the sample implies (the lower root of
// a mu - b mu^2 = y), so an estimate started above the truth can come down.
#include <memory>

#include "estimators/online_estimator.h"

namespace mubench {

struct GradientDescentOptions {
  OnlineOptions online;
  double step = 0.05;         ///< fraction of the Gauss-Newton step taken per sample (1)
  double regulariser = 1e-4;  ///< eps: J^2 + eps Fz^2 in the normaliser (1)

  void Bind(OptionBinder& b);
  bool IsValid(std::string* error) const;
};

class GradientDescentEstimator : public OnlineMuEstimator {
 public:
  explicit GradientDescentEstimator(const GradientDescentOptions& o);

 protected:
  bool Step(const DugoffTerm& t, double* error_n) override;
  void ResetState() override { mu_ = o_.online.mu_init; }
  double mu() const override { return mu_; }

 private:
  /// The step fraction for one sample: `step` times its weight, at most 1.
  double StepFraction(const DugoffTerm& t) const;
  GradientDescentOptions o_;
  double mu_;
};

std::unique_ptr<MuEstimator> CreateGradientDescent(const OptionMap& options);

}  // namespace mubench
