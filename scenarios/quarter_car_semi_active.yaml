# A semi-active quarter car co-designed with its spring: the spring rate and the
# continuous skyhook damper's softest and hardest settings and its gain are genes, over
# an ISO 8608 class C road at 72 km/h, for ISO 2631 comfort under travel and road-holding
# limits (the same limits a passive design of this car would meet). The controller runs
# at 500 Hz, its command held between samples; RK4 at 0.2 ms holds every metric within
# 0.5 % of the exact reference (tests/control/test_control.py, docs/control.md).
name: quarter-car-semi-active
description: Quarter car, skyhook semi-active damper co-designed with the spring, ISO C road
vehicle:
  model: quarter_car
  sprung_mass: 400.0          # kg, a corner's share of the body
  unsprung_mass: 40.0         # kg
  tire_stiffness: 200000.0    # N/m
  tire_damping: 100.0         # N.s/m
  control:
    law: skyhook              # continuous, clipped to [c_min, c_max]
    c_min: 600.0              # N.s/m
    c_max: 5200.0             # N.s/m
    c_sky: 4000.0             # N.s/m
    rate_hz: 500.0            # controller samples; the command is held between them
road:
  kind: iso8608
  class: C
  length: 100.0               # m
  spacing: 0.05               # m
  seed: 8608
speed: 20.0                   # m/s
simulation:
  timestep: 0.0002            # s
  integrator: rk4
design:
  ks: [15000, 40000]          # N/m
  c_min: [200, 1500]          # N.s/m
  c_max: [2000, 9000]         # N.s/m
  c_sky: [500, 8000]          # N.s/m
objective:
  kind: metric
  metric: wk_rms_body_accel
  constraints:
    max_abs_susp_travel: {max: 0.06}           # m, to the bump stops
    rms_dynamic_tire_load_ratio: {max: 0.3}    # road holding
ga:
  seed: 1
