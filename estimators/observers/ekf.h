#pragma once
// `ekf`: extended Kalman filter on the shared four-wheel model (Doumiati et al.
// 2009, block 2). Prediction with the model's exact Jacobian; measurement update
// in Joseph form, so the covariance stays symmetric positive definite.
#include "estimators/observers/filter_observer.h"

namespace mubench {

class EkfObserver : public FilterObserver {
 public:
  explicit EkfObserver(const KalmanOptions& o) : FilterObserver(o) {}

 protected:
  bool Predict(const FilterInputs& u, std::string* message) override;
  bool Correct(const MVec& z, const std::array<bool, fx::kM>& mask, const FilterInputs& u, std::string* message) override;
};

}  // namespace mubench
