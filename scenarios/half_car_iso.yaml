# A mid-size passenger car in the pitch plane over an ISO 8608 class B road at 90 km/h:
# front and rear springs and dampers traded between seat comfort and road holding
# (NSGA-II, four genes). The rear wheel runs the front wheel's road (a + b)/v later.
name: half-car-iso
description: Half car (heave + pitch, 4 genes) on an ISO 8608 class B road, NSGA-II
vehicle:
  model: half_car
  sprung_mass: 1200.0             # kg, the body
  pitch_inertia: 1800.0           # kg.m^2 about the CG (radius of gyration 1.22 m)
  cg_to_front: 1.2                # m
  cg_to_rear: 1.5                 # m (wheelbase 2.7 m)
  front_unsprung_mass: 80.0       # kg, both front wheels lumped
  rear_unsprung_mass: 70.0        # kg
  front_tire_stiffness: 400000.0  # N/m, two tyres
  rear_tire_stiffness: 400000.0   # N/m
  front_tire_damping: 200.0       # N.s/m
  rear_tire_damping: 200.0        # N.s/m
  seat_position: 0.3              # m ahead of the CG: the driver
road:
  kind: iso8608
  class: B
  length: 250.0                   # m
  spacing: 0.25                   # m
  seed: 8608
speed: 25.0                       # m/s = 90 km/h
simulation:                       # RK4 replays the road's mean over each step: second order
  integrator: rk4                 # (benchmarks/bench_integrators.py, docs/performance.md)
  timestep: 0.00125               # s: 0.22 % off the exact solution at the bounds' corners
design:                           # per axle; both axles' springs and dampers are free
  ks_f: [15000, 80000]            # N/m
  cs_f: [1000, 8000]              # N.s/m
  ks_r: [15000, 80000]            # N/m
  cs_r: [1000, 8000]              # N.s/m
algorithm: nsga2
objectives:                       # all minimised
  - wk_rms_seat_accel             # ISO 2631-1 comfort at the seat
  - rms_front_dynamic_tire_load_ratio   # road holding
constraints:                      # metric: {max: ...} and/or {min: ...}
  max_abs_front_travel: {max: 0.08}     # m, to the bump stops
  max_abs_rear_travel: {max: 0.08}      # m
  body_freq_hz: {min: 0.9}              # Hz
nsga2:
  population: 40
  generations: 25
  seed: 1
