# Hrovat's trade-off, active: an LQR actuator's NSGA-II front of ISO 2631 comfort against
# travel, its spring and the gain's travel and tyre-load weights as genes (the gain
# solved per design); the same car, road and road-holding limit as
# quarter_car_tradeoff_passive.yaml (which says how to draw the three fronts on one figure).
name: quarter-car-tradeoff-lqr
description: Quarter car, LQR active suspension, NSGA-II front of Wk comfort against travel, ISO C
vehicle:
  model: quarter_car
  sprung_mass: 400.0          # kg, a corner's share of the body
  unsprung_mass: 40.0         # kg
  tire_stiffness: 200000.0    # N/m
  tire_damping: 100.0         # N.s/m
  control:
    law: lqr                  # full state feedback, its gain solved per design
    weights: {body_accel: 1.0, travel: 1.0e4, tire_load: 1.0e-6, force: 1.0e-6}
    force_limit: 3000.0       # N
    bandwidth_hz: 10.0        # Hz, the actuator's lag (in the gain's model)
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
  weight_travel: [1.0e3, 1.0e5]        # 1/m^2: from comfort first to travel first
  weight_tire_load: [1.0e-7, 1.0e-5]   # 1/N^2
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
