# A quarter of a mid-size car with the driver's seat over an ISO 8608 class C road at
# 72 km/h: suspension and seat cushion tuned together for ISO 2631 comfort at the seat,
# with the suspension and cushion travel they cost in the objective.
name: quarter-car-seat
description: Quarter car with a driver seat (3 bodies, 4 genes) on an ISO 8608 class C road
vehicle:
  model: quarter_car_seat
  sprung_mass: 350.0          # kg, the corner's share of the body
  unsprung_mass: 40.0         # kg
  tire_stiffness: 200000.0    # N/m
  tire_damping: 150.0         # N.s/m
  seat_mass: 75.0             # kg, seat and occupant
  seat_stiffness: 60000.0     # N/m (4.5 Hz with the occupant)
  seat_damping: 1200.0        # N.s/m
road:
  kind: iso8608
  class: C
  length: 200.0               # m
  spacing: 0.1                # m
  seed: 2631
  envelope: 0.2               # m, the tyre's contact length
speed: 20.0                   # m/s = 72 km/h
simulation:                   # every metric, jerk included, within 0.03 % of the exact
  timestep: 0.001             # solution here (implicitfast needs 0.25 ms for 0.5 %:
  integrator: rk4             # docs/design.md); the dampers are light enough for RK4
design:
  ks: [12000, 60000]          # N/m, suspension stiffness
  cs: [500, 5000]             # N.s/m, suspension damping
  ks_seat: [20000, 150000]    # N/m, cushion stiffness
  cs_seat: [200, 3000]        # N.s/m, cushion damping
objective:                    # seat comfort, with the travel it costs
  kind: weighted
  weights: {wk_rms_seat_accel: 1.0, rms_susp_travel: 40.0, rms_seat_travel: 200.0}
