# A generic vehicle data logger's CSV export (VBOX-, MoTeC- or DEWESoft-style): one
# header row with each unit in the column's name, then the rows. Units deg, km/h and
# g; signs as SAE J670 (y right, z down): lateral acceleration positive to the right,
# yaw rate positive clockwise seen from above, steering-wheel angle positive
# clockwise (a right turn). The format wants ISO 8855 (y left, z up), so those three
# are flipped. The layout this map reads:
#
#   Time (s), Speed (km/h), Long Accel (g), Lat Accel (g), Yaw Rate (deg/s),
#   Steering Wheel Angle (deg), Wheel Speed FL (km/h) ... Wheel Speed RR (km/h)
#
# (the wheel speeds are optional). Copy it (mubench import --show-map logger >
# mine.yaml) and adapt the names, units and signs to your logger.
format: mubench.import-map/1
name: logger
description: generic data logger CSV (deg, km/h, g; SAE signs, y right)
csv:
  delimiter: auto
  units_row: false
time: "`Time (s)`"
constants:
  g: 9.80665                  # m/s^2 per g
  deg: 0.017453292519943295   # rad per degree
  kmh: 0.2777777777777778     # m/s per km/h
  steering_ratio: 15.0        # steering-wheel angle / road-wheel angle
  wheel_radius_m: 0.31        # rolling radius, km/h of wheel speed -> rad/s
columns:
  ax: "`Long Accel (g)` * g"
  ay: {expr: "`Lat Accel (g)` * g", flip: true}
  yaw_rate: {expr: "`Yaw Rate (deg/s)`", scale: 0.017453292519943295, sign: -1}
  steer: {expr: "`Steering Wheel Angle (deg)` * deg / steering_ratio", flip: true}
  vx: {expr: "`Speed (km/h)`", scale: 0.2777777777777778}
  omega_fl: {expr: "`Wheel Speed FL (km/h)` * kmh / wheel_radius_m", optional: true}
  omega_fr: {expr: "`Wheel Speed FR (km/h)` * kmh / wheel_radius_m", optional: true}
  omega_rl: {expr: "`Wheel Speed RL (km/h)` * kmh / wheel_radius_m", optional: true}
  omega_rr: {expr: "`Wheel Speed RR (km/h)` * kmh / wheel_radius_m", optional: true}
