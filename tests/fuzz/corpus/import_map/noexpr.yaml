time: {rate_hz: 100, start_s: 5}
columns:
  ax: {scale: 2}
  ay: Car.ay
