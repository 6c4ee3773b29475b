# A mid-size car in the pitch plane with measured-style damper curves (a dyno table
# per axle, scaled by its motion ratio), bump stops and tyres that cannot pull, over a
# speed table and a pothole on an ISO 8608 class B road at two speeds. The GA tunes
# the springs and how hard each axle's damper works (its motion ratio) for comfort at
# the driver's seat, keeping both tyres on the road. docs/nonlinear.md.
name: half-car-dampers
description: Half car with tabulated dampers, bump stops and lift-off over a speed table and a pothole
vehicle:
  model: half_car
  sprung_mass: 1200.0             # kg
  pitch_inertia: 1800.0           # kg.m^2
  cg_to_front: 1.2                # m
  cg_to_rear: 1.5                 # m
  front_unsprung_mass: 80.0       # kg, both front wheels
  rear_unsprung_mass: 70.0        # kg
  front_tire_stiffness: 400000.0  # N/m, two tyres
  rear_tire_stiffness: 400000.0
  front_tire_damping: 200.0       # N.s/m
  rear_tire_damping: 200.0
  seat_position: 0.3              # m ahead of the CG
  front_damper: {kind: table, path: dampers/mid_size_axle.csv, motion_ratio: 1.0}
  rear_damper: {kind: table, path: dampers/mid_size_axle.csv, motion_ratio: 1.0}
  front_bump_stop: {clearance: 0.05, stiffness: 500000.0}   # m from ride height; N/m
  rear_bump_stop: {clearance: 0.05, stiffness: 500000.0}
  front_tire: {lift_off: true}
  rear_tire: {lift_off: true}
road:
  kind: event
  length: 80.0                    # m
  background: {kind: iso8608, class: B, length: 80.0, spacing: 0.5, seed: 8608}
  events:
    - {shape: flat_top, start: 30.0, length: 4.0, height: 0.06, ramp: 1.0}   # a speed table
    - {shape: cosine_dip, start: 60.0, length: 0.8, depth: 0.04}             # a pothole
speed: [8.0, 14.0]                # m/s
speed_combine: max
simulation:
  timestep: 0.0005                # s: implicitfast and Euler hold 0.5 % here, RK4 not even at 0.25 ms
  integrator: implicitfast
design:
  ks_f: [15000, 80000]            # N/m
  ks_r: [15000, 80000]            # N/m
  front_motion_ratio: [0.5, 1.5]  # damper velocity / wheel velocity: its force scales by its square
  rear_motion_ratio: [0.5, 1.5]
algorithm: ga
objective:
  kind: metric
  metric: wk_rms_seat_accel       # ISO 2631-1 comfort at the driver's seat, m/s^2
  constraints:
    front_airborne_time_s: {max: 0.06}   # s at the worst speed
    rear_airborne_time_s: {max: 0.06}
ga:
  seed: 1
