name: tiny
description: one short run
datasets:
  - {label: c, scenario: chicane, roads: [ice], mode: single, params: {duration_s: 1}}
  - {label: s, scenario: chicane, roads: [dry, wet, snow, ice], mode: concat, seed: 3, noise: realistic, params: {speed_kmh: [60, 60, 40, 30]}, vehicle_mismatch: {mass: 0.1}}
  - {label: f, file: logs/track-day}
forces: [truth, linear_kf, ukf]
wheels: [fl, rl]
estimators:
  - {name: rls}
  - {name: lm, label: lm-seed, options: {excitation: "false", window: "1000"}}
