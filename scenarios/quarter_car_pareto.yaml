# The report's two conflicting ride measures, max |z1''| (comfort) and mean |z1|
# (body motion), as a Pareto front over its Table 4 sine road (24.4 m at 24.4 m/s:
# 1 Hz, the body's resonance), with the report's constraints. The report's own answer,
# the weighted sum (objective: paper), is polished from the front and marked on it.
name: quarter-car-pareto
description: Report quarter car, sine road, NSGA-II front of max|z1''| vs mean|z1|
vehicle:
  model: quarter_car
  sprung_mass: 1500.0         # kg
  unsprung_mass: 50.0         # kg
  tire_stiffness: 200000.0    # N/m
  tire_damping: 876.0         # N.s/m
road:
  kind: sine
  wavelength: 24.4            # m
  amplitude: 0.051            # m
  length: 244.0               # m
  start: sin
speed: 24.4                   # m/s
simulation:
  timestep: 0.001             # s
design:
  ks: [40000, 170000]         # N/m
  cs: [10000, 140000]         # N.s/m
objective:                    # the weighted sum marked on the front
  kind: paper
  alpha: [3, 100, 100, 1000, 10000]
  limits: {body_accel: 9.8, body_freq: 1.0, susp_travel: 0.13}
algorithm: nsga2
objectives: [max_abs_body_accel, mean_abs_body_disp]
constraints:                  # the report's limits, as constraints instead of penalties
  body_freq_hz: {min: 1.0}
  max_abs_body_accel: {max: 9.8}
  max_abs_susp_travel: {max: 0.13}
nsga2:
  population: 40
  generations: 30
  seed: 1
