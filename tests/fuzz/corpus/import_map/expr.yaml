name: m
csv: {delimiter: ",", decimal: ".", units_row: true}
constants: {k: 2}
time: Time
columns:
  ax: Car.ax * k
  ay: "`Car.ay` / k"
  yaw_rate: Car.YawRate
  steer: Vhcl.Steer.Ang / 16
  vx: max(Car.vx, 1)
