#pragma once
// The steering system behind the `steer_torque` column: an electric power
// steering (EPS) whose torsion-bar sensor measures the driver's torque at the
// steering column. The front tires' moments about their steering axes,
//   M_axis = sum over fl, fr of (Mz - n_mech Fy)
// (the aligning moment plus the lateral force on the caster trail n_mech; both
// positive turn the wheels left), reach the column through the steering ratio
// i; the assist motor adds A times the driver's torque, and the rack and column
// friction opposes the steering motion smoothly (a tanh, no stick-slip):
//   T_column (1 + A) = -M_axis / i + T_f tanh(i delta' / w_f).
// Positive T_column turns the wheels left (dataset-format.md). Steering and
// column inertia and damping are left out (a few per cent at these rates).
#include <string>

namespace mubench {

struct SteeringSystem {
  double assist_gain = 2.0;          ///< A (1): assist torque over the driver's torque; 0 = manual steering
  double friction_nm = 0.4;          ///< T_f (N m at the column): Coulomb friction of rack, column and motor
  double friction_rate_rad_s = 0.1;  ///< w_f (rad/s of the steering wheel): friction reaches tanh(1) = 76 % of T_f
  bool IsValid(std::string* error) const;
};

/// The column torque (N m) for the front-left and front-right moments and
/// lateral forces (tire frame, N m and N), the road-wheel steering rate (rad/s),
/// the steering ratio (1) and the mechanical trail (m).
double SteerColumnTorque(const SteeringSystem& s, double steering_ratio, double mechanical_trail_m, double mz_fl, double mz_fr,
                         double fy_fl, double fy_fr, double steer_rate_rad_s);

}  // namespace mubench
