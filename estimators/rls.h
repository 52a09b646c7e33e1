#pragma once
// `rls`: recursive least squares with a forgetting factor (after Liu and Peng,
// Vehicle System Dynamics 1996) on a linear-in-parameters form of Dugoff.
// In the saturated regime (lambda < 1) seed eq. 2-4 give exactly
//   y = mu Fz - mu^2 Fz^2 / (4 C |tan a|) = phi' theta,
//   phi = [Fz, -Fz^2 / (4 C |tan a|)],  theta = [mu, mu^2].
// Treating mu^2 as a second parameter makes the model linear, so RLS applies
// with no linearisation and no iteration; the estimate is theta_1. Only
// samples in that regime enter (force below regime_ratio x the linear tire's,
// a test on the data, independent of the current estimate); in the linear
// regime the force carries no information on mu.
#include <memory>

#include <Eigen/Core>

#include "estimators/online_estimator.h"

namespace mubench {

struct RlsOptions {
  OnlineOptions online;
  double forgetting = 0.998;  ///< forgetting factor per used sample (memory ~ 1/(1 - f) samples)
  double initial_variance = 1.0;  ///< initial covariance of theta (1)

  void Bind(OptionBinder& b);
  bool IsValid(std::string* error) const;
};

class RlsEstimator : public OnlineMuEstimator {
 public:
  explicit RlsEstimator(const RlsOptions& o);

 protected:
  bool Step(const DugoffTerm& t, double* error_n) override;
  void ResetState() override;
  double mu() const override;

 private:
  RlsOptions o_;
  Eigen::Vector2d theta_;
  Eigen::Matrix2d p_;
};

std::unique_ptr<MuEstimator> CreateRls(const OptionMap& options);

}  // namespace mubench
