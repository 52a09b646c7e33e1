time: Time
columns:
  ax: Car.ax
  ay: Car.ay
  yaw_rate: Car.YawRate
  steer: Vhcl.Steer.Ang
  vx: Car.vx
