# One corner of a light car (400 kg of body on it) with a real damper, bump and rebound
# stops and a tyre that cannot pull, over a pothole and a bump driven at three speeds.
# The GA trades comfort against keeping the wheel on the road: the damper's low-speed
# bump and rebound slopes, the spring and the bump-stop clearance are the genes; time in
# the air is bounded. docs/nonlinear.md explains what it finds against the linear car.
name: quarter-car-pothole
description: Quarter car with an asymmetric damper, stops and lift-off over a pothole and a bump at 8, 14 and 20 m/s
vehicle:
  model: quarter_car
  sprung_mass: 400.0              # kg, a quarter of a light car
  unsprung_mass: 40.0             # kg
  tire_stiffness: 200000.0        # N/m
  tire_damping: 200.0             # N.s/m
  damper:                         # a road damper: rebound stiffer than bump, a knee
    kind: bilinear
    bump_low: 2500.0              # N.s/m (a gene below)
    bump_high: 900.0              # N.s/m beyond the knee
    rebound_low: 6000.0           # N.s/m (a gene below)
    rebound_high: 2000.0          # N.s/m beyond the knee
    knee: 0.1                     # m/s
  bump_stop: {clearance: 0.04, stiffness: 300000.0}    # m from ride height; N/m
  rebound_stop: {clearance: 0.06, stiffness: 300000.0}
  tire: {lift_off: true}
road:
  kind: event
  length: 60.0                    # m
  background: flat
  events:
    - {shape: cosine_dip, start: 20.0, length: 0.8, depth: 0.06}   # a pothole, 6 cm
    - {shape: half_sine, start: 40.0, length: 0.5, height: 0.08}   # a bump, 8 cm
speed: [8.0, 14.0, 20.0]          # m/s, driven one after the other
speed_combine: max                # a design is as good as its worst speed
simulation:
  timestep: 0.0005                # s, RK4: docs/nonlinear.md has the timestep sweep
  integrator: rk4
design:
  ks: [15000, 60000]              # N/m
  bump_low: [500, 6000]           # N.s/m
  rebound_low: [1000, 12000]      # N.s/m
  bump_stop_clearance: [0.01, 0.08]   # m
algorithm: ga
objective:
  kind: metric
  metric: wk_rms_body_accel       # ISO 2631-1 comfort, m/s^2
  constraints:
    airborne_time_s: {max: 0.05}  # s in the air at the worst speed
ga:
  seed: 1
