#include "datasets/vehicle_model.h"

#include <algorithm>
#include <cmath>

namespace mubench {

struct VehicleModel::Derivative {
  double x, y, psi, vx, vy, r, phi, phi_dot;
  std::array<double, kNumWheels> omega;
  double distance;
};

VehicleModel::VehicleModel(const VehicleParams& vehicle, const ChassisParams& chassis, const TireModel& tire_front,
                           const TireModel& tire_rear, const Road& road)
    : v_(vehicle), c_(chassis), tire_{&tire_front, &tire_rear}, road_(&road) {
  for (int w = 0; w < kNumWheels; ++w) {
    static_load_n_[w] = v_.static_load_n(w);
    x_m_[w] = v_.wheel_x_m(w);
    y_m_[w] = v_.wheel_y_m(w);
    track_m_[w] = v_.track_m(w);
  }
}

namespace {

inline double SmoothSign(double w) { return w / std::sqrt(w * w + 0.25); }

VehicleState Add(const VehicleState& s, const VehicleModel::Derivative& d, double h) {
  VehicleState o = s;
  o.x_m += h * d.x;
  o.y_m += h * d.y;
  o.psi_rad += h * d.psi;
  o.vx += h * d.vx;
  o.vy += h * d.vy;
  o.r += h * d.r;
  o.phi += h * d.phi;
  o.phi_dot += h * d.phi_dot;
  for (int w = 0; w < kNumWheels; ++w) o.omega[w] += h * d.omega[w];
  o.distance_m += h * d.distance;
  return o;
}

}  // namespace

VehicleModel::Derivative VehicleModel::Deriv(const VehicleState& s, const Controls& u, double cd, double sd,
                                             VehicleOutputs* out, bool wheels) const {
  const double m = v_.mass_kg, g = kGravity, h = v_.cg_height_m, hrc = v_.roll_axis_height_m;
  const double L = v_.wheelbase_m();
  const double k_total = v_.roll_stiffness_front_nm_per_rad + v_.roll_stiffness_rear_nm_per_rad;
  const double c_front = v_.roll_damping_nms_per_rad * v_.roll_stiffness_front_nm_per_rad / k_total;
  const double c_rear = v_.roll_damping_nms_per_rad - c_front;

  // Vertical loads.
  const double d_long = m * ax_lt_ * h / L;  // total, moves from front to rear
  const double m_front = m * v_.cg_to_rear_axle_m / L, m_rear = m - m_front;
  const double d_lat_f = (v_.roll_stiffness_front_nm_per_rad * s.phi + c_front * s.phi_dot + m_front * ay_lt_ * hrc) / v_.track_front_m;
  const double d_lat_r = (v_.roll_stiffness_rear_nm_per_rad * s.phi + c_rear * s.phi_dot + m_rear * ay_lt_ * hrc) / v_.track_rear_m;

  const double sin_phi = std::sin(s.phi);  // once: the roll moment and the deflections
  double sum_fx = 0, sum_fy = 0, sum_mz = 0;
  Derivative d{};
  const double v_floor = c_.min_slip_speed_mps;
  for (int w = 0; w < kNumWheels; ++w) {
    const bool front = IsFront(w), left = IsLeft(w);
    double fz = static_load_n_[w] + (front ? -0.5 : 0.5) * d_long + (left ? -1.0 : 1.0) * (front ? d_lat_f : d_lat_r);
    fz = std::max(fz, 0.0);  // a lifted wheel carries nothing
    const double xw = x_m_[w], yw = y_m_[w];
    // Contact-point velocity in the body frame, then in the wheel frame.
    const double vxw = s.vx - s.r * yw, vyw = s.vy + s.r * xw;
    const double c = front ? cd : 1.0, sn = front ? sd : 0.0;
    const double v_long = vxw * c + vyw * sn;
    const double v_lat = -vxw * sn + vyw * c;
    const double v_ref = std::max(std::abs(v_long), v_floor);
    // The tires need only tan(alpha); the angle itself is for the outputs.
    const double tan_alpha = v_lat / v_ref;
    const double kappa = (s.omega[w] * v_.wheel_radius_m - v_long) / v_ref;
    // Each wheel meets the road where it is: front wheels ahead of the cg.
    const double mu = road_->Mu(s.distance_m + xw, left);
    // The moment only where the outputs are asked for (the forces are the same).
    const TireModel& tire = *tire_[front ? 0 : 1];
    const TireForces f = out && wheels ? tire.ForcesMomentTan(fz, kappa, tan_alpha, mu) : tire.ForcesTan(fz, kappa, tan_alpha, mu);
    const double fxb = f.fx_n * c - f.fy_n * sn, fyb = f.fx_n * sn + f.fy_n * c;
    sum_fx += fxb;
    sum_fy += fyb;
    sum_mz += xw * fyb - yw * fxb;
    const double sgn = SmoothSign(s.omega[w]);
    d.omega[w] = (u.drive_nm[w] - u.brake_nm[w] * sgn - v_.wheel_radius_m * f.fx_n -
                  v_.wheel_radius_m * c_.rolling_resistance * fz * sgn) / c_.wheel_inertia_kgm2;
    if (out && wheels) {
      out->fx[w] = f.fx_n;
      out->fy[w] = f.fy_n;
      out->mz[w] = f.mz_nm;
      out->fz[w] = fz;
      out->alpha[w] = std::atan(tan_alpha);
      out->kappa[w] = kappa;
      out->mu[w] = mu;
      out->peak_mu[w] = tire_[front ? 0 : 1]->PeakFriction(fz, mu);
      const double track = track_m_[w];
      const double roll_part = (left ? -0.5 : 0.5) * track * sin_phi;
      const double pitch_part = (front ? -0.5 : 0.5) * d_long / c_.ride_rate_n_per_m;
      out->deflection_m[w] = roll_part + pitch_part;
    }
  }
  const double drag = 0.5 * c_.air_density_kg_m3 * c_.drag_area_m2 * s.vx * std::abs(s.vx);
  const double ax = (sum_fx - drag) / m;  // body-frame acceleration of the cg
  const double ay = sum_fy / m;
  d.vx = ax + s.r * s.vy;
  d.vy = ay - s.r * s.vx;
  d.r = sum_mz / v_.yaw_inertia_kgm2;
  d.phi = s.phi_dot;
  d.phi_dot = (m * ay * (h - hrc) + m * g * (h - hrc) * sin_phi - k_total * s.phi -
               v_.roll_damping_nms_per_rad * s.phi_dot) / v_.roll_inertia_kgm2;
  const double cp = std::cos(s.psi_rad), sp = std::sin(s.psi_rad);
  d.x = s.vx * cp - s.vy * sp;
  d.y = s.vx * sp + s.vy * cp;
  d.psi = s.r;
  d.distance = std::sqrt(s.vx * s.vx + s.vy * s.vy);
  if (out) {
    out->ax = ax;
    out->ay = ay;
  }
  return d;
}

void VehicleModel::Step(VehicleState& s, const Controls& u, double dt, VehicleOutputs* at_start) {
  VehicleOutputs local;
  VehicleOutputs& o = at_start ? *at_start : local;
  const double cd = std::cos(u.steer_rad), sd = std::sin(u.steer_rad);
  // The load transfer needs only the accelerations; the wheels' outputs when asked for.
  const Derivative k1 = Deriv(s, u, cd, sd, &o, at_start != nullptr);
  const Derivative k2 = Deriv(Add(s, k1, 0.5 * dt), u, cd, sd, nullptr);
  const Derivative k3 = Deriv(Add(s, k2, 0.5 * dt), u, cd, sd, nullptr);
  const Derivative k4 = Deriv(Add(s, k3, dt), u, cd, sd, nullptr);
  VehicleState n = s;
  auto comb = [dt](double a, double b, double c, double e) { return dt / 6.0 * (a + 2 * b + 2 * c + e); };
  n.x_m += comb(k1.x, k2.x, k3.x, k4.x);
  n.y_m += comb(k1.y, k2.y, k3.y, k4.y);
  n.psi_rad += comb(k1.psi, k2.psi, k3.psi, k4.psi);
  n.vx += comb(k1.vx, k2.vx, k3.vx, k4.vx);
  n.vy += comb(k1.vy, k2.vy, k3.vy, k4.vy);
  n.r += comb(k1.r, k2.r, k3.r, k4.r);
  n.phi += comb(k1.phi, k2.phi, k3.phi, k4.phi);
  n.phi_dot += comb(k1.phi_dot, k2.phi_dot, k3.phi_dot, k4.phi_dot);
  for (int w = 0; w < kNumWheels; ++w) n.omega[w] += comb(k1.omega[w], k2.omega[w], k3.omega[w], k4.omega[w]);
  n.distance_m += comb(k1.distance, k2.distance, k3.distance, k4.distance);
  s = n;
  // The next step's load transfer uses this step's start accelerations (one step of lag).
  ax_lt_ = o.ax;
  ay_lt_ = o.ay;
}

VehicleOutputs VehicleModel::Evaluate(const VehicleState& s, const Controls& u) const {
  VehicleOutputs o;
  Deriv(s, u, std::cos(u.steer_rad), std::sin(u.steer_rad), &o);
  return o;
}

}  // namespace mubench
