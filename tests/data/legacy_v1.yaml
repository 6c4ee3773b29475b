# A version-1 log's scenario (written by suspga before the log recorded its kind)
name: legacy-v1
vehicle: {tire_damping: 850.0}
road: {kind: iso8608, class: C, length: 30.0, spacing: 0.1, seed: 3}
speed: 20.0
simulation: {timestep: 0.002}
design:
  ks: [20000, 170000]
  cs: [1000, 20000]
objective:
  kind: weighted
  weights: {rms_body_accel: 1.0, max_abs_susp_travel: 100.0}
ga: {population: 6, generations: 3, seed: 2}
