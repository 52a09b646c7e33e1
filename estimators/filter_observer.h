#pragma once
// The frame both Kalman observers share: block 1 (loads), the inputs and
// measurements of each step, the noise covariances, and the per-tire outputs
// with their variances. EKF and UKF implement only Predict and Correct.
#include <memory>
#include <string>

#include "core/observer.h"
#include "core/options.h"
#include "estimators/filter_model.h"
#include "estimators/load_transfer.h"

namespace mubench {

struct KalmanOptions {
  double q_vx = 0.05;        ///< process noise density of vx ((m/s^2)^2 s)
  double q_vy = 0.05;        ///< of vy ((m/s^2)^2 s)
  double q_r = 0.01;         ///< of the yaw rate ((rad/s^2)^2 s)
  double q_force = 3e7;      ///< of each axle force random walk (N^2/s)
  double q_mu = 0.001;       ///< of each axle mu random walk (1/s), mu mode
  double r_yaw = 1.5e-5;     ///< yaw-rate measurement variance ((rad/s)^2)
  double r_ay = 0.0025;        ///< lateral-acceleration measurement variance ((m/s^2)^2)
  double r_vx = 0.0025;        ///< speed measurement variance ((m/s)^2)
  double p0_force = 1e6;     ///< initial variance of the axle forces (N^2)
  double p0_mu = 0.25;       ///< initial variance of mu (mu mode)
  double mu_init = 0.5;      ///< initial mu (mu mode)
  double ukf_alpha = 1.0;    ///< UKF sigma-point spread
  double ukf_beta = 2.0;     ///< UKF prior-distribution parameter (2: Gaussian)
  double ukf_kappa = 0.0;    ///< UKF secondary scaling
  double split_exponent = 0.7;  ///< left/right split of an axle force: Fz^e shares (1 = load ratio)

  void Bind(OptionBinder& b);
  bool IsValid(std::string* error) const;
};

class FilterObserver : public Observer {
 public:
  FilterObserver(const KalmanOptions& o, bool mu_mode) : o_(o), mu_mode_(mu_mode) {}
  void Reset(const VehicleParams& vehicle) override;
  TireStates Update(const SensorSample& s) override;

  const FVec& state() const { return x_; }
  const FMat& covariance() const { return p_; }

 protected:
  /// x_, p_ -> prediction over u.dt. Returns false on numerical trouble.
  virtual bool Predict(const FilterInputs& u, std::string* message) = 0;
  /// Update with the measurements whose mask entry is true.
  virtual bool Correct(const MVec& z, const std::array<bool, fx::kM>& mask, const FilterInputs& u, std::string* message) = 0;

  FMat ProcessNoise(double dt) const;
  MVec MeasurementVariance() const;
  FMat InitialCovariance() const;
  void Clamp();  ///< keeps mu in [0.01, 2] in mu mode, P symmetric

  KalmanOptions o_;
  bool mu_mode_;
  std::unique_ptr<FilterModel> model_;
  FVec x_;
  FMat p_;

 private:
  VehicleParams v_;
  LoadTransfer loads_;
  double t_prev_ = kNaN;
};

}  // namespace mubench
