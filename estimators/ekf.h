#pragma once
// `ekf`: extended Kalman filter on the shared four-wheel model (Doumiati et al.
// 2009, block 2). Prediction with the model's exact Jacobian; measurement update
// in Joseph form, so the covariance stays symmetric positive definite.
// `ekf_mu` carries mu per axle as a random-walk state with Dugoff forces.
#include "estimators/filter_observer.h"

namespace mubench {

class EkfObserver : public FilterObserver {
 public:
  EkfObserver(const KalmanOptions& o, bool mu_mode) : FilterObserver(o, mu_mode) {}

 protected:
  bool Predict(const FilterInputs& u, std::string* message) override;
  bool Correct(const MVec& z, const std::array<bool, fx::kM>& mask, const FilterInputs& u, std::string* message) override;
};

}  // namespace mubench
