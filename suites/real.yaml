# The public race-car log of data/real/mbds-race-20140222 (MIT licence; its README gives
# the source, the units and the car): imported through the shipped map `mbds`, run on
# every observer force source and the vehicle-level estimators, all four wheels.
# There is no friction truth: the rows show what each estimator claims (claimed_share,
# the claim guard's shares) and the share of the time a wheel's claim lies wholly below
# the car's bound sqrt(ax^2 + ay^2) / g - 0.05 (below_car_bound; |a|/g reaches 1.7).
#   mubench run --suite suites/real.yaml --out results/real
name: real
description: a real race-car log (data/real/mbds-race-20140222, 550 s at 100 Hz, measured sideslip, no friction truth) on linear_kf, ekf and ukf forces, eleven estimators, all four wheels - the claims and the share of the time below the car's bound
datasets:
  - {label: mbds-race-20140222, file: ../data/real/mbds-race-20140222, map: mbds}
forces: [linear_kf, ekf, ukf]
wheels: [fl, fr, rl, rr]
estimators:
  - {name: lm}
  - {name: lm, label: lm-seed, options: {excitation: "false", change_detection: "false"}}
  - {name: exact}
  - {name: exact_incremental}
  - {name: lm_joint}
  - {name: brush_lm}
  - {name: gradient_descent}
  - {name: rls}
  - {name: imm}
  - {name: ekf_mu}
  - {name: ukf_mu}
