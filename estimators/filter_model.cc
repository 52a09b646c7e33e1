#include "estimators/filter_model.h"

#include <cmath>

#include <ceres/jet.h>

namespace mubench {

namespace {

using std::abs;
using std::atan;
using std::cos;
using std::sin;
using std::tan;

// Dugoff lateral force for any scalar type (seed eq. 2-4).
template <typename T>
T Dugoff(double c, const T& t, double fz, const T& mu) {
  const T demand = 2.0 * c * abs(t);
  const T linear = -c * t;
  if (demand <= mu * fz) return linear;
  const T lambda = mu * fz / demand;
  return linear * (2.0 - lambda) * lambda;
}

}  // namespace

FilterModel::FilterModel(const VehicleParams& v, bool mu_mode, double split_exponent)
    : v_(v), mu_mode_(mu_mode), split_exponent_(split_exponent) {}

template <typename T>
T FilterModel::SlipAngle(const Eigen::Matrix<T, fx::kN, 1>& x, const FilterInputs& u, int w) const {
  const T vxw = x(fx::kVx) - x(fx::kR) * v_.wheel_y_m(w);
  const T vyw = x(fx::kVy) + x(fx::kR) * v_.wheel_x_m(w);
  const double d = IsFront(w) ? u.steer : 0.0;
  const T v_long = vxw * cos(d) + vyw * sin(d);
  const T v_lat = -vxw * sin(d) + vyw * cos(d);
  // Same speed floor as the simulator's slip definition.
  const T denom = v_long > T(3.0) ? v_long : T(3.0);
  return atan(v_lat / denom);
}

template <typename T>
T FilterModel::TireForce(const Eigen::Matrix<T, fx::kN, 1>& x, const FilterInputs& u, int w) const {
  const bool front = IsFront(w);
  if (mu_mode_) {
    const T mu = x(front ? fx::kP1 : fx::kP2);
    return Dugoff(v_.cornering_stiffness_n_per_rad(w), tan(SlipAngle(x, u, w)), u.fz[w], mu);
  }
  const int other = front ? (w == kFL ? kFR : kFL) : (w == kRL ? kRR : kRL);
  const double mine = std::pow(u.fz[w], split_exponent_), theirs = std::pow(u.fz[other], split_exponent_);
  const double share = mine / (mine + theirs);
  return share * x(front ? fx::kP1 : fx::kP2);
}

template <typename T>
void FilterModel::AxleForces(const Eigen::Matrix<T, fx::kN, 1>& x, const FilterInputs& u, T* fyf, T* fyr) const {
  if (!mu_mode_) {
    *fyf = x(fx::kP1);
    *fyr = x(fx::kP2);
    return;
  }
  *fyf = TireForce(x, u, kFL) + TireForce(x, u, kFR);
  *fyr = TireForce(x, u, kRL) + TireForce(x, u, kRR);
}

template <typename T>
Eigen::Matrix<T, fx::kN, 1> FilterModel::fT(const Eigen::Matrix<T, fx::kN, 1>& x, const FilterInputs& u) const {
  T fyf, fyr;
  AxleForces(x, u, &fyf, &fyr);
  const double cd = std::cos(u.steer);
  Eigen::Matrix<T, fx::kN, 1> n = x;
  n(fx::kVx) += u.dt * (u.ax + x(fx::kR) * x(fx::kVy));
  n(fx::kVy) += u.dt * ((fyf * cd + fyr) / v_.mass_kg - x(fx::kR) * x(fx::kVx));
  n(fx::kR) += u.dt * (v_.cg_to_front_axle_m * fyf * cd - v_.cg_to_rear_axle_m * fyr) / v_.yaw_inertia_kgm2;
  return n;
}

template <typename T>
Eigen::Matrix<T, fx::kM, 1> FilterModel::hT(const Eigen::Matrix<T, fx::kN, 1>& x, const FilterInputs& u) const {
  T fyf, fyr;
  AxleForces(x, u, &fyf, &fyr);
  Eigen::Matrix<T, fx::kM, 1> z;
  z(fx::kMeasYaw) = x(fx::kR);
  z(fx::kMeasAy) = (fyf * std::cos(u.steer) + fyr) / v_.mass_kg;
  z(fx::kMeasVx) = x(fx::kVx);
  return z;
}

namespace {
using Jet = ceres::Jet<double, fx::kN>;
Eigen::Matrix<Jet, fx::kN, 1> Seed(const FVec& x) {
  Eigen::Matrix<Jet, fx::kN, 1> j;
  for (int i = 0; i < fx::kN; ++i) j(i) = Jet(x(i), i);
  return j;
}
}  // namespace

FVec FilterModel::f(const FVec& x, const FilterInputs& u) const { return fT<double>(x, u); }
MVec FilterModel::h(const FVec& x, const FilterInputs& u) const { return hT<double>(x, u); }

FMat FilterModel::F(const FVec& x, const FilterInputs& u) const {
  const auto y = fT<Jet>(Seed(x), u);
  FMat J;
  for (int i = 0; i < fx::kN; ++i) J.row(i) = y(i).v.transpose();
  return J;
}

HMat FilterModel::H(const FVec& x, const FilterInputs& u) const {
  const auto y = hT<Jet>(Seed(x), u);
  HMat J;
  for (int i = 0; i < fx::kM; ++i) J.row(i) = y(i).v.transpose();
  return J;
}

void FilterModel::Tire(const FVec& x, const FilterInputs& u, int w, double* fy, double* alpha, FVec* dfy, FVec* dalpha) const {
  const auto xj = Seed(x);
  const Jet f = TireForce(xj, u, w);
  const Jet a = SlipAngle(xj, u, w);
  *fy = f.a;
  *alpha = a.a;
  *dfy = f.v;
  *dalpha = a.v;
}

}  // namespace mubench
