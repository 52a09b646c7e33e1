#pragma once
// The frame both Kalman observers share: block 1 (loads), the inputs and
// measurements of each step, the noise covariances, the bounds of the slow
// states, the consistency monitor, and the per-tire outputs with their
// variances. EKF and UKF implement only Predict and Correct.
//
// Consistency monitor: each correction's normalised innovation squared
// NIS = y' S^-1 y (chi-square with m dof for a consistent filter, m the
// measurements of the step) is clipped at monitor_clip and averaged per degree
// of freedom over the last monitor_window steps. When that mean exceeds
// monitor_threshold, the filter has stayed out of its own error bounds (a
// speed jump, a stitched log, a sensor glitch that pulled it away): it
// re-initialises from the measurements and says so (TireStates::reinitialised).
// The clip keeps a single outlier from triggering it on its own. The monitor
// knows nothing of a dataset's segments.
#include <algorithm>
#include <array>
#include <memory>
#include <string>

#include "core/observer.h"
#include "core/options.h"
#include "estimators/observers/filter_model.h"
#include "estimators/observers/load_transfer.h"

namespace mubench {

struct KalmanOptions {
  double q_vx = 0.05;        ///< process noise density of vx ((m/s^2)^2 s)
  double q_vy = 0.01;        ///< of vy ((m/s^2)^2 s)
  double q_r = 1e-4;         ///< of the yaw rate ((rad/s^2)^2 s)
  double q_force = 2e7;      ///< of each axle force about the nominal tire (N^2/s)
  double q_scale = 1e-6;     ///< of each cornering stiffness scale (1/s): a car's stiffness changes slowly
  double q_mu = 0.1;         ///< of each axle friction where its tire is beyond the linear range (1/s)
  double q_mu_idle = 1e-5;   ///< ... and where it is in the linear range, where nothing observes friction (1/s)
  double r_yaw = 1.5e-5;     ///< yaw-rate measurement variance ((rad/s)^2)
  double r_ay = 0.0025;      ///< lateral-acceleration measurement variance ((m/s^2)^2)
  double r_vx = 0.0025;      ///< speed measurement variance ((m/s)^2)
  double p0_vy = 0.25;       ///< initial variance of vy ((m/s)^2)
  double p0_force = 1e6;     ///< initial variance of the axle forces (N^2)
  double p0_scale = 0.04;    ///< initial variance of the stiffness scales (0.2 sd about the nominal)
  double p0_mu = 0.25;       ///< initial variance of the friction states (also their ceiling)
  double mu_init = 1.0;      ///< initial friction of the nominal tire (1)
  // Sensor biases as slow states (docs/observers.md, "Sensor biases"): random
  // walks whose densities cover a drift three times the realistic profile's
  // (2 sigma^2 / tau of its Gauss-Markov drift, x9), and initial variances
  // that cover its offsets.
  double q_bias_yaw = 5e-8;    ///< gyro bias ((rad/s)^2/s)
  double q_bias_ay = 5e-5;     ///< lateral accelerometer bias ((m/s^2)^2/s)
  double q_bias_ax = 5e-5;     ///< longitudinal accelerometer bias ((m/s^2)^2/s)
  double q_bias_steer = 1e-11; ///< steering offset (rad^2/s)
  double p0_bias_yaw = 4e-6;   ///< initial variance of the gyro bias ((rad/s)^2: 0.002 sd, the default profile's offset)
  double p0_bias_accel = 0.01; ///< of each accelerometer bias ((m/s^2)^2: 0.1 sd)
  double p0_bias_steer = 2.25e-6; ///< of the steering offset (rad^2: 0.086 deg sd)
  double ukf_alpha = 1.0;    ///< UKF sigma-point spread
  double ukf_beta = 2.0;     ///< UKF prior-distribution parameter (2: Gaussian)
  double ukf_kappa = 0.0;    ///< UKF secondary scaling
  TireModelOptions tire;     ///< the nominal tire in the process model
  bool monitor = true;              ///< consistency monitor on
  int monitor_window = 64;          ///< steps the NIS is averaged over
  double monitor_clip = 30.0;       ///< per-step NIS cap before averaging
  double monitor_threshold = 2.0;   ///< mean NIS per measurement that triggers a re-initialisation (1 when consistent)

  void Bind(OptionBinder& b);
  bool IsValid(std::string* error) const;
};

class FilterObserver : public Observer {
 public:
  explicit FilterObserver(const KalmanOptions& o) : o_(o) {}
  void Reset(const VehicleParams& vehicle) override;
  TireStates Update(const SensorSample& s) override;

  const FVec& state() const { return x_; }
  const FMat& covariance() const { return p_; }
  /// NIS of the last correction and its degrees of freedom (0 when none).
  double last_nis() const { return nis_; }
  int last_nis_dof() const { return nis_dof_; }
  long long reinitialisations() const { return reinits_; }
  /// Adds delta to state i and widens its variance to at least delta^2 (tests:
  /// a wrong start).
  void Perturb(int i, double delta) {
    x_(i) += delta;
    p_(i, i) = std::max(p_(i, i), delta * delta);
  }
  /// |nominal tire - axle force state| of the last step (N), front or rear axle.
  double tire_residual_n(bool front) const { return residual_[front ? 0 : 1]; }

 protected:
  /// The bias states learn where the nominal tire is right: beyond the
  /// linear range their rows of a gain K are scaled by 1 - the friction
  /// weight (a Schmidt-Kalman filter at the limit: the biases are then
  /// considered, not corrected), so that the tire model's error there does not
  /// pass into them. The longitudinal accelerometer's bias (seen through vx) is
  /// always corrected.
  template <class Gain>
  void GateBiasGain(Gain& K) const {
    const double g = 1.0 - std::max(mu_weight_[0], mu_weight_[1]);
    for (int i : {fx::kBr, fx::kBay, fx::kBd}) K.row(i) *= g;
  }
  /// x_, p_ -> prediction over u.dt. Returns false on numerical trouble.
  virtual bool Predict(const FilterInputs& u, std::string* message) = 0;
  /// Update with the measurements whose mask entry is true; sets nis_, nis_dof_.
  virtual bool Correct(const MVec& z, const std::array<bool, fx::kM>& mask, const FilterInputs& u, std::string* message) = 0;

  FMat ProcessNoise(double dt) const;
  MVec MeasurementVariance() const;

  KalmanOptions o_;
  std::unique_ptr<FilterModel> model_;
  FVec x_;
  FMat p_;
  double nis_ = 0;
  int nis_dof_ = 0;

 private:
  /// A fresh state from the measurements; the stiffness scales are kept.
  void Initialise(const SensorSample& s, const LoadEstimate& le, bool keep_scales);
  void Constrain(const FilterInputs& u);  ///< slow states within their bounds, P symmetric
  bool MonitorTrips();

  VehicleParams v_;
  LoadTransfer loads_;
  double t_prev_ = kNaN;
  std::vector<double> nis_ring_;
  double nis_sum_ = 0;
  int nis_dof_sum_ = 0;
  std::vector<int> dof_ring_;
  long long step_ = 0;
  long long reinits_ = 0;
  std::array<double, 2> mu_weight_{};  ///< share of q_mu per axle this step (0: linear range)
  std::array<double, 2> residual_{};
};

}  // namespace mubench
