#pragma once
// Sensor models: each measured column is the truth plus a constant bias plus
// white Gaussian noise drawn from the simulation's seeded generator.
// Defaults are those of a production-grade ESC sensor cluster (MEMS
// accelerometers and yaw gyro, steering-angle sensor, ABS tone wheels) plus an
// optical ground-speed sensor and dynamometric hubs for the tire-level columns,
// and the power steering's torque sensor; see docs/simulator.md. The noise of
// fx, mz, kappa and steer_torque is drawn from a second generator of the same
// seed, so adding these columns left every other column's draws unchanged.
#include <string>
#include <vector>

namespace mubench {

struct SensorNoise {
  double sigma = 0.0;  ///< standard deviation of the white noise (column's unit)
  double bias = 0.0;   ///< constant offset (column's unit)
  /// Slowly drifting part of the bias: a first-order Gauss-Markov process
  /// (stationary standard deviation drift, correlation time drift_tau_s),
  /// starting at zero. 0 = no drift (the default profile).
  double drift = 0.0;       ///< column's unit
  double drift_tau_s = 300.0;  ///< s
};

struct SensorOptions {
  SensorNoise ax{0.05, 0.03};          ///< m/s^2
  SensorNoise ay{0.05, 0.03};          ///< m/s^2
  SensorNoise yaw_rate{0.003, 0.002};  ///< rad/s (0.17 deg/s noise, 0.11 deg/s residual offset)
  SensorNoise steer{0.0002, 0.0};      ///< rad road-wheel (0.2 deg at a 16:1 steering wheel)
  SensorNoise vx{0.05, 0.0};           ///< m/s, optical ground speed
  SensorNoise omega{0.1, 0.0};         ///< rad/s, wheel speed (tone-wheel jitter)
  SensorNoise roll_rate{0.003, 0.002}; ///< rad/s
  SensorNoise defl{0.0005, 0.0};       ///< m, suspension deflection
  SensorNoise fy{50.0, 0.0};           ///< N, dynamometric hub
  SensorNoise fz{50.0, 0.0};           ///< N, dynamometric hub
  SensorNoise alpha{0.002, 0.0};       ///< rad, optical slip-angle sensor
  SensorNoise fx{50.0, 0.0};           ///< N, dynamometric hub
  SensorNoise mz{2.0, 0.0};            ///< N m, dynamometric hub (aligning moment channel)
  SensorNoise kappa{0.002, 0.0};       ///< 1, slip ratio from wheel speed and optical ground speed
  SensorNoise steer_torque{0.05, 0.0}; ///< N m, torsion-bar sensor of the electric power steering

  /// Every sensor perfect (`--noise none`).
  static SensorOptions None();
  /// `--noise realistic`: the default cluster plus what a car in service adds:
  /// larger constant biases of the inertial sensors (mounting tilt, road
  /// camber, temperature), their slow drift, and a steering-angle offset.
  static SensorOptions Realistic();
  /// A profile by name: default, realistic or none (InputError otherwise).
  static SensorOptions Profile(const std::string& name, const std::string& where);
  /// Names of the sensors above, for YAML keys and errors.
  static const std::vector<std::string>& Names();
  SensorNoise* Find(const std::string& name);
};

}  // namespace mubench
