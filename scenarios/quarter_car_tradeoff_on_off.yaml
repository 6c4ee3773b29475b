# Hrovat's trade-off, semi-active: the on-off skyhook damper's NSGA-II front of ISO 2631
# comfort against travel, its spring and both settings as genes; the same car, road and
# road-holding limit as quarter_car_tradeoff_passive.yaml (which says how to draw the
# three fronts on one figure).
name: quarter-car-tradeoff-on-off
description: Quarter car, on-off skyhook damper, NSGA-II front of Wk comfort against travel, ISO C
vehicle:
  model: quarter_car
  sprung_mass: 400.0          # kg, a corner's share of the body
  unsprung_mass: 40.0         # kg
  tire_stiffness: 200000.0    # N/m
  tire_damping: 100.0         # N.s/m
  control:
    law: on_off_skyhook       # c_max when v_body v_rel > 0, else c_min
    c_min: 600.0              # N.s/m
    c_max: 5200.0             # N.s/m
    rate_hz: 500.0            # controller samples; the command is held between them
road:
  kind: iso8608
  class: C
  length: 60.0                # m
  spacing: 0.05               # m
  seed: 8608
speed: 20.0                   # m/s
simulation:
  timestep: 0.0002            # s
  integrator: rk4
design:
  ks: [15000, 40000]          # N/m
  c_min: [200, 1500]          # N.s/m
  c_max: [1500, 9000]         # N.s/m
objective:                    # the single-objective optimum marked on the front
  kind: metric
  metric: wk_rms_body_accel
algorithm: nsga2
objectives: [wk_rms_body_accel, rms_susp_travel]
constraints:
  rms_dynamic_tire_load_ratio: {max: 0.3}    # road holding
nsga2:
  population: 24
  generations: 20
  seed: 1
