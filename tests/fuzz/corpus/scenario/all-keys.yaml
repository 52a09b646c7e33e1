scenario: chicane
params: {speed_kmh: [70, 50]}
roads: [dry, snow]
mode: concat
mu_right: [0.2, 0.2]
seed: 3
rate_hz: 426
internal_rate_hz: 2000
noise: realistic
name: my-dataset
vehicle: {mass_kg: 1650}
vehicle_mismatch: {mass: 0.1, cornering_stiffness: -0.2}
chassis: {drag_area_m2: 0.7}
tire: {model: magic_formula, stiffness_scale: 0.9}
driver: {preview_time_s: 0.8}
sensors: {ay: {sigma: 0.1, bias: 0.05, drift: 0.02, drift_tau_s: 100}}
