# IPG CarMaker: a CSV export of a simulation's results (IPGControl: File > Export as
# CSV, or erg2csv). Names are CarMaker's User Accessible Quantities (UAQ); units are
# SI (s, m, m/s, m/s^2, rad, rad/s, N); frame Fr1 is x forward, y left, z up, as
# ISO 8855, so no sign is flipped. The tire quantities are in the tire's contact
# frame C (x along the wheel's heading, y left, z up: FrcC.z is the load, positive).
# Quantities a particular export lacks are optional (left out with one warning);
# the sensor columns the format requires are not.
#
# Check before trusting: the slip-angle sign. The format wants positive slip angle
# with negative lateral force (dataset-format.md); `mubench import` warns when a
# wheel's fy and alpha show the opposite, and `flip: true` on alpha_* corrects it.
# The road-wheel angle is the steering-wheel angle (the vehicle's, else the driver's,
# else the manoeuvre's command) over `steering_ratio`
# (set yours: mubench import --map carmaker --set steering_ratio=15.8 ...).
# The vehicle is not in a CarMaker export: give --vehicle PRESET and/or
# --vehicle-set KEY=VALUE (mass_kg, cg_to_front_axle_m, ...; dataset-format.md).
format: mubench.import-map/1
name: carmaker
description: IPG CarMaker CSV export (UAQ names, SI units, frame Fr1)
csv:
  delimiter: auto   # the most frequent of , ; and tab in the header
  units_row: auto   # a line of units under the names is recognised and skipped
time: Time
constants:
  steering_ratio: 16.0   # steering-wheel angle / road-wheel angle
columns:
  ax: Car.ax
  ay: Car.ay
  yaw_rate: Car.YawRate
  steer: [Vhcl.Steer.Ang / steering_ratio, Driver.Steer.Ang / steering_ratio, DM.Steer.Ang / steering_ratio]
  vx: [Car.vx, Car.v]
  roll_rate: {expr: [Car.RollVel, Car.RollRate], optional: true}
  omega_fl: {expr: [Car.WheelSpd_FL, Car.CFL.rotv], optional: true}
  omega_fr: {expr: [Car.WheelSpd_FR, Car.CFR.rotv], optional: true}
  omega_rl: {expr: [Car.WheelSpd_RL, Car.CRL.rotv], optional: true}
  omega_rr: {expr: [Car.WheelSpd_RR, Car.CRR.rotv], optional: true}
  fx_fl: {expr: Car.CFL.Tire.FrcC.x, optional: true}
  fx_fr: {expr: Car.CFR.Tire.FrcC.x, optional: true}
  fx_rl: {expr: Car.CRL.Tire.FrcC.x, optional: true}
  fx_rr: {expr: Car.CRR.Tire.FrcC.x, optional: true}
  fy_fl: {expr: Car.CFL.Tire.FrcC.y, optional: true}
  fy_fr: {expr: Car.CFR.Tire.FrcC.y, optional: true}
  fy_rl: {expr: Car.CRL.Tire.FrcC.y, optional: true}
  fy_rr: {expr: Car.CRR.Tire.FrcC.y, optional: true}
  fz_fl: {expr: Car.CFL.Tire.FrcC.z, optional: true}
  fz_fr: {expr: Car.CFR.Tire.FrcC.z, optional: true}
  fz_rl: {expr: Car.CRL.Tire.FrcC.z, optional: true}
  fz_rr: {expr: Car.CRR.Tire.FrcC.z, optional: true}
  alpha_fl: {expr: Car.SlipAngleFL, optional: true}
  alpha_fr: {expr: Car.SlipAngleFR, optional: true}
  alpha_rl: {expr: Car.SlipAngleRL, optional: true}
  alpha_rr: {expr: Car.SlipAngleRR, optional: true}
  kappa_fl: {expr: Car.LongSlipFL, optional: true}
  kappa_fr: {expr: Car.LongSlipFR, optional: true}
  kappa_rl: {expr: Car.LongSlipRL, optional: true}
  kappa_rr: {expr: Car.LongSlipRR, optional: true}
  # What only the simulator knows: the body's velocity and attitude.
  true_vx: {expr: Car.vx, optional: true}
  true_vy: {expr: Car.vy, optional: true}
  true_beta: {expr: Car.SideSlipAngle, optional: true}
  true_roll: {expr: [Car.Roll, Car.RollAngle], optional: true}
  true_yaw_rate: {expr: Car.YawRate, optional: true}
