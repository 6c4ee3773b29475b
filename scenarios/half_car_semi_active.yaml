# The mid-size car of half_car_iso.yaml with a semi-active skyhook damper on each axle:
# both springs and both skyhook gains are genes (the settings' range fixed), for seat
# comfort under travel and road-holding limits, over an ISO 8608 class B road at
# 90 km/h. Each axle's controller reads the body's velocity above its axle and the
# axle's extension rate at 500 Hz and holds its command between samples; RK4 at
# 0.25 ms (8 steps a sample) holds the continuous laws within 0.5 % of the exact
# half-car reference (tests/control/test_half_car_control.py, docs/control.md).
name: half-car-semi-active
description: Half car, skyhook semi-active damper per axle co-designed with the springs, ISO B
vehicle:
  model: half_car
  sprung_mass: 1200.0             # kg, the body
  pitch_inertia: 1800.0           # kg.m^2 about the CG
  cg_to_front: 1.2                # m
  cg_to_rear: 1.5                 # m (wheelbase 2.7 m)
  front_unsprung_mass: 80.0       # kg, both front wheels lumped
  rear_unsprung_mass: 70.0        # kg
  front_tire_stiffness: 400000.0  # N/m, two tyres
  rear_tire_stiffness: 400000.0   # N/m
  front_tire_damping: 200.0       # N.s/m
  rear_tire_damping: 200.0        # N.s/m
  seat_position: 0.3              # m ahead of the CG: the driver
  front_control:
    law: skyhook                  # continuous, clipped to [c_min, c_max]
    c_min: 500.0                  # N.s/m
    c_max: 8000.0                 # N.s/m
    c_sky: 4000.0                 # N.s/m
    rate_hz: 500.0
  rear_control:
    law: skyhook
    c_min: 500.0                  # N.s/m
    c_max: 8000.0                 # N.s/m
    c_sky: 4000.0                 # N.s/m
    rate_hz: 500.0
road:
  kind: iso8608
  class: B
  length: 100.0                   # m
  spacing: 0.25                   # m
  seed: 8608
speed: 25.0                       # m/s = 90 km/h
simulation:
  integrator: rk4
  timestep: 0.00025               # s
design:
  ks_f: [15000, 80000]            # N/m
  ks_r: [15000, 80000]            # N/m
  front_c_sky: [500, 12000]       # N.s/m
  rear_c_sky: [500, 12000]        # N.s/m
objective:
  kind: metric
  metric: wk_rms_seat_accel
  constraints:
    max_abs_front_travel: {max: 0.08}              # m, to the bump stops
    max_abs_rear_travel: {max: 0.08}               # m
    rms_front_dynamic_tire_load_ratio: {max: 0.3}  # road holding
    rms_rear_dynamic_tire_load_ratio: {max: 0.3}
    body_freq_hz: {min: 0.9}                       # Hz
ga:
  seed: 1
