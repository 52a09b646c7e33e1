# A run folder of the MBDS sideslip-estimation repository
# (github.com/MBDS/sideslip-angle-vehicle-estimation, MIT licence): one NAME.txt per
# signal, one value per line, SI units (s, m/s, m/s^2, rad, rad/s), ISO 8855 signs
# (checked on data/real/mbds-race-20140222: ay, yaw rate x speed and steer all agree
# in sign, and beta_true matches atan2(vy, vx)). Import the folder itself:
#
#   mubench import data/real/mbds-race-20140222 --map mbds --out DIR/NAME
#
# The car is the one of data/real/mbds-race-20140222/README.md (the source's own
# estimator's parameters): mass, axle distances, tracks, yaw inertia m/12 (1.7^2 +
# 4.09^2) and the axles' cornering stiffnesses halved per tire. The CG height is not
# given: 0.35 m is assumed (a race car's); the roll stiffness and damping are the
# midsize preset's. Neither is measured: they set the observers' load transfer, not
# the sideslip kinematics.
format: mubench.import-map/1
name: mbds
description: "MBDS race-car run (one .txt per signal); CG height assumed 0.35 m and roll parameters the midsize preset's (not in the source); no friction truth"
time: t
columns:
  ax: axCG
  ay: ayCG
  yaw_rate: yawRate
  steer: delta
  vx: vx
  true_vx: vx
  true_vy: vy
  true_beta: beta_true
vehicle_preset: midsize
vehicle:
  mass_kg: 982
  cg_to_front_axle_m: 1.33
  cg_to_rear_axle_m: 1.07
  track_front_m: 1.35
  track_rear_m: 1.35
  yaw_inertia_kgm2: 1605.4
  cg_height_m: 0.35
  cornering_stiffness_front_n_per_rad: 35000
  cornering_stiffness_rear_n_per_rad: 60000
