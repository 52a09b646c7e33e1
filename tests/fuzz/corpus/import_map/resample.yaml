time: Time
columns:
  ax: Car.ax
  ay: Car.ay
  yaw_rate: Car.YawRate
  steer: Vhcl.Steer.Ang
  vx: Car.vx
resample: {rate_hz: 50, passband: 0.8, stopband: 1.0}
vehicle: {mass_kg: 1500}
vehicle_preset: suv
