time: Time
columns:
  ax: Car.ax
  ay: Car.ay
  yaw_rate: Car.YawRate
  steer: Vhcl.Steer.Ang
  vx: Car.vx
  fy_fl: {expr: Car.CFL.Tire.FrcC.y, sign: -1}
  fz_fl: {expr: Car.CFL.Tire.FrcC.z, scale: 1}
  alpha_fl: {expr: Car.SlipAngleFL, flip: true}
  vy: [Car.vy, Car.ay * 0]
  fy_fr: {expr: Missing.col, optional: true}
