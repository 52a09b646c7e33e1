#include "estimators/observers/filter_model.h"

#include <algorithm>
#include <cmath>

#include <ceres/jet.h>
#include <fmt/format.h>

namespace mubench {

namespace {

using std::abs;
using std::atan;
using std::cos;
using std::exp;
using std::pow;
using std::sin;
using std::tan;

template <typename T>
T Clamp(const T& v, double lo, double hi) {
  if (v < T(lo)) return T(lo);
  if (v > T(hi)) return T(hi);
  return v;
}

// Brush (Fiala) lateral force, tire frame (positive alpha gives negative Fy):
// theta = C tan(alpha) / (3 mu Fz); Fy = -3 mu Fz theta (1 - |theta| + theta^2/3)
// up to full sliding at |theta| = 1, then -mu Fz sign(alpha).
template <typename T>
T Brush(const T& c, const T& t, double fz, const T& mu) {
  const T limit = mu * fz;
  const T th = c * t / (3.0 * limit);
  if (abs(th) >= T(1.0)) return th > T(0.0) ? T(-limit) : T(limit);
  return -3.0 * limit * th * (1.0 - abs(th) + th * th / 3.0);
}

// Dugoff lateral force (seed eq. 2-4): linear while the demand 2 C |tan(alpha)|
// is below mu Fz (half the grip), then (2 - lambda) lambda of it. C1 at the knee.
template <typename T>
T Dugoff(const T& c, const T& t, double fz, const T& mu) {
  const T demand = 2.0 * c * abs(t);
  const T linear = -c * t;
  if (demand <= mu * fz) return linear;
  const T lambda = mu * fz / demand;
  return linear * (2.0 - lambda) * lambda;
}

}  // namespace

void TireModelOptions::Bind(OptionBinder& b) {
  b.Add("relaxation_length_m", &relaxation_length_m, "relaxation length of the axle forces towards the nominal tire (m)");
  b.Add("load_exponent", &load_exponent, "e in C_i ~ Fz_i^e, the nominal tire's load elasticity of cornering stiffness");
  b.Add("split_epsilon_rad", &split_epsilon_rad, "below this slip the left/right share tends to the stiffness ratio (rad)");
  b.Add("nominal_tire", &nominal_tire, "the filter's tire: dugoff (linear below half the grip, so friction cannot explain a soft linear range) or brush",
        {"dugoff", "brush"});
}

bool TireModelOptions::IsValid(std::string* error) const {
  if (!(relaxation_length_m > 0) || !(load_exponent >= 0 && load_exponent <= 2) || !(split_epsilon_rad > 0)) {
    if (error)
      *error = fmt::format("relaxation_length_m and split_epsilon_rad must be positive, load_exponent in [0, 2]; found {}, {}, {}",
                           relaxation_length_m, split_epsilon_rad, load_exponent);
    return false;
  }
  return true;
}

FilterModel::FilterModel(const VehicleParams& v, const TireModelOptions& o) : v_(v), o_(o), brush_(o.nominal_tire == "brush") {
  for (int w = 0; w < kNumWheels; ++w) {
    c_nominal_[w] = v.cornering_stiffness_n_per_rad(w);
    fz_static_[w] = v.static_load_n(w);
  }
}

template <typename T>
T FilterModel::SlipAngle(const Eigen::Matrix<T, fx::kN, 1>& x, const FilterInputs& u, int w) const {
  return atan(TanSlip(x, u, w));
}

template <typename T>
void FilterModel::Steer(const Eigen::Matrix<T, fx::kN, 1>& x, const FilterInputs& u, T* c, T* s) const {
  // cos(dm - b) = cos dm cos b + sin dm sin b, sin(dm - b) = sin dm cos b - cos dm sin b.
  const double cm = u.prepared ? u.cos_steer : std::cos(u.steer), sm = u.prepared ? u.sin_steer : std::sin(u.steer);
  const T cb = cos(x(fx::kBd)), sb = sin(x(fx::kBd));
  *c = cm * cb + sm * sb;
  *s = sm * cb - cm * sb;
}

template <typename T>
T FilterModel::TanSlip(const Eigen::Matrix<T, fx::kN, 1>& x, const FilterInputs& u, int w) const {
  const T vxw = x(fx::kVx) - x(fx::kR) * v_.wheel_y_m(w);
  const T vyw = x(fx::kVy) + x(fx::kR) * v_.wheel_x_m(w);
  const bool front = IsFront(w);
  T cd(1.0), sd(0.0);
  if (front) Steer(x, u, &cd, &sd);
  const T v_long = vxw * cd + vyw * sd;
  const T v_lat = -vxw * sd + vyw * cd;
  // Same speed floor as the simulator's slip definition.
  const T denom = v_long > T(3.0) ? v_long : T(3.0);
  return v_lat / denom;
}

double FilterModel::CLoad(const FilterInputs& u, int w) const {
  if (u.c_load[w] > 0) return u.c_load[w];
  return c_nominal_[w] * std::pow(std::max(u.fz[w], 1.0) / fz_static_[w], o_.load_exponent);
}

void FilterModel::Prepare(FilterInputs* u) const {
  u->c_load = {};
  for (int w = 0; w < kNumWheels; ++w) u->c_load[w] = CLoad(*u, w);
  u->cos_steer = std::cos(u->steer);
  u->sin_steer = std::sin(u->steer);
  u->prepared = true;
}

template <typename T>
T FilterModel::NominalTire(const Eigen::Matrix<T, fx::kN, 1>& x, const FilterInputs& u, int w) const {
  const bool front = IsFront(w);
  const T s = Clamp(x(front ? fx::kSf : fx::kSr), kMinScale, kMaxScale);
  const T mu = Clamp(x(front ? fx::kMuf : fx::kMur), kMinMu, kMaxMu);
  const double fz = std::max(u.fz[w], 1.0);
  const T c = s * CLoad(u, w);
  const T t = TanSlip(x, u, w);  // tan(alpha), without the atan and tan
  return brush_ ? Brush(c, t, fz, mu) : Dugoff(c, t, fz, mu);
}

template <typename T>
Eigen::Matrix<T, fx::kN, 1> FilterModel::fT(const Eigen::Matrix<T, fx::kN, 1>& x, const FilterInputs& u) const {
  const T fyf = x(fx::kFyf), fyr = x(fx::kFyr);
  T cd, sd;
  Steer(x, u, &cd, &sd);
  Eigen::Matrix<T, fx::kN, 1> n = x;
  n(fx::kVx) += u.dt * (u.ax - x(fx::kBax) + x(fx::kR) * x(fx::kVy));
  n(fx::kVy) += u.dt * ((fyf * cd + fyr) / v_.mass_kg - x(fx::kR) * x(fx::kVx));
  n(fx::kR) += u.dt * (v_.cg_to_front_axle_m * fyf * cd - v_.cg_to_rear_axle_m * fyr) / v_.yaw_inertia_kgm2;
  // First-order relaxation towards the nominal tire, stepped exactly over dt.
  const T speed = x(fx::kVx) > T(1.0) ? x(fx::kVx) : T(1.0);
  const T gain = 1.0 - exp(-u.dt * speed / o_.relaxation_length_m);
  const T tf = NominalTire(x, u, kFL) + NominalTire(x, u, kFR);
  const T tr = NominalTire(x, u, kRL) + NominalTire(x, u, kRR);
  n(fx::kFyf) += gain * (tf - fyf);
  n(fx::kFyr) += gain * (tr - fyr);
  return n;
}

template <typename T>
Eigen::Matrix<T, fx::kM, 1> FilterModel::hT(const Eigen::Matrix<T, fx::kN, 1>& x, const FilterInputs& u) const {
  Eigen::Matrix<T, fx::kM, 1> z;
  T cd, sd;
  Steer(x, u, &cd, &sd);
  z(fx::kMeasYaw) = x(fx::kR) + x(fx::kBr);
  z(fx::kMeasAy) = (x(fx::kFyf) * cd + x(fx::kFyr)) / v_.mass_kg + x(fx::kBay);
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
  // Linear in the state but for the steering offset (through cos(delta)).
  HMat J = HMat::Zero();
  const double cb = std::cos(x(fx::kBd)), sb = std::sin(x(fx::kBd));
  const double cm = u.prepared ? u.cos_steer : std::cos(u.steer), sm = u.prepared ? u.sin_steer : std::sin(u.steer);
  const double cd = cm * cb + sm * sb, sd = sm * cb - cm * sb;  // d cos(dm - b) / db = sin(dm - b)
  J(fx::kMeasYaw, fx::kR) = 1.0;
  J(fx::kMeasYaw, fx::kBr) = 1.0;
  J(fx::kMeasAy, fx::kFyf) = cd / v_.mass_kg;
  J(fx::kMeasAy, fx::kFyr) = 1.0 / v_.mass_kg;
  J(fx::kMeasAy, fx::kBay) = 1.0;
  J(fx::kMeasAy, fx::kBd) = x(fx::kFyf) * sd / v_.mass_kg;
  J(fx::kMeasVx, fx::kVx) = 1.0;
  return J;
}

std::array<FilterModel::TireOutput, kNumWheels> FilterModel::Tires(const FVec& x, const FilterInputs& u) const {
  // One pass: the four nominal tires once, then each axle force shared as the
  // nominal tire shares it: (|F_i| + eps C_i) / (|F_l| + |F_r| + eps (C_l + C_r)).
  const auto xj = Seed(x);
  std::array<Jet, kNumWheels> weight, alpha;
  for (int w = 0; w < kNumWheels; ++w) {
    alpha[w] = SlipAngle(xj, u, w);
    weight[w] = abs(NominalTire(xj, u, w)) + Jet(o_.split_epsilon_rad * CLoad(u, w));
  }
  std::array<TireOutput, kNumWheels> out;
  for (int w = 0; w < kNumWheels; ++w) {
    const bool front = IsFront(w);
    const int other = front ? (w == kFL ? kFR : kFL) : (w == kRL ? kRR : kRL);
    const Jet f = weight[w] / (weight[w] + weight[other]) * xj(front ? fx::kFyf : fx::kFyr);
    out[w] = {f.a, alpha[w].a, f.v, alpha[w].v};
  }
  return out;
}

double FilterModel::SecantRatio(const FVec& x, const FilterInputs& u, bool front) const {
  const double s = std::clamp(x(front ? fx::kSf : fx::kSr), kMinScale, kMaxScale);
  double linear = 0, slip = 0;
  for (int w : front ? std::array<int, 2>{kFL, kFR} : std::array<int, 2>{kRL, kRR}) {
    const double t = std::abs(TanSlip<double>(x, u, w));
    linear += s * CLoad(u, w) * t;
    slip = std::max(slip, t);
  }
  if (slip < 0.005 || !(linear > 0)) return 1.0;
  return std::abs(x(front ? fx::kFyf : fx::kFyr)) / linear;
}

double FilterModel::NominalAxleForce(const FVec& x, const FilterInputs& u, bool front) const {
  return front ? NominalTire(x, u, kFL) + NominalTire(x, u, kFR) : NominalTire(x, u, kRL) + NominalTire(x, u, kRR);
}

}  // namespace mubench
