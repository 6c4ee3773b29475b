# One side of an HMMWV-sized vehicle in the pitch plane, its front and rear wheels each
# on the HMMWV front double wishbone (the same corner at both axles), over a speed
# table and a pothole. Each spring and damper acts along its own line, so each axle's
# wheel feels the geometry's motion ratio (0.452 at design) and its change over the
# travel; the GA tunes both axles for comfort at the driver's seat within the travel.
# Run: suspga optimize scenarios/half_car_linkage_bump.yaml
name: half-car-linkage-bump
vehicle:
  model: half_car_linkage
  hardpoints: ../tests/data/suspensions/HMMWV_DoubleWishboneFront.json
  sprung_mass: 1200.0             # kg, one side's share of the body
  pitch_inertia: 1800.0           # kg.m^2, its share
  cg_to_front: 1.6                # m
  cg_to_rear: 1.7                 # m
  seat_position: 0.3              # m ahead of the CG
  front_unsprung_mass: 60.0       # kg, upright, wheel and brake
  rear_unsprung_mass: 60.0
  front_tire_stiffness: 300000.0  # N/m, one tyre
  rear_tire_stiffness: 300000.0
  front_tire_damping: 150.0       # N.s/m
  rear_tire_damping: 150.0
road:
  kind: event
  length: 24.0                    # m
  background: flat
  events:
    - {shape: flat_top, start: 4.0, length: 3.0, height: 0.05, ramp: 0.8}   # a speed table
    - {shape: cosine_dip, start: 14.0, length: 0.8, depth: 0.04}           # a pothole
speed: 8.0                        # m/s
design:
  ks_f: [100000, 600000]          # N/m along the spring's line (x MR^2 = 0.20 at the wheel)
  cs_f: [2000, 60000]             # N.s/m along the spring's line
  ks_r: [100000, 600000]
  cs_r: [2000, 60000]
objective:
  kind: metric
  metric: wk_rms_seat_accel       # ISO 2631-1 comfort at the driver's seat, m/s^2
  constraints:
    max_abs_front_travel: {max: 0.05}   # m
    max_abs_rear_travel: {max: 0.05}
ga:
  seed: 1
