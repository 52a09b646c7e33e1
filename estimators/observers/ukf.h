#pragma once
// `ukf`: unscented Kalman filter on the same four-wheel model (Doumiati et al.
// 2009, block 2): 2n+1 sigma points from a Cholesky factor of the covariance,
// additive process and measurement noise. A failed Cholesky is a status of the
// step (the filter restarts from the measurements), never an abort.
#include "estimators/observers/filter_observer.h"

namespace mubench {

class UkfObserver : public FilterObserver {
 public:
  explicit UkfObserver(const KalmanOptions& o);

 protected:
  bool Predict(const FilterInputs& u, std::string* message) override;
  bool Correct(const MVec& z, const std::array<bool, fx::kM>& mask, const FilterInputs& u, std::string* message) override;

 private:
  bool SigmaPoints(std::array<FVec, 2 * fx::kN + 1>* pts, std::string* message) const;
  double lambda_;
  std::array<double, 2 * fx::kN + 1> wm_, wc_;
};

}  // namespace mubench
