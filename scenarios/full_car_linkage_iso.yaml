# An HMMWV-sized vehicle on four linkage corners (the HMMWV front double wishbone at
# every wheel, mirrored on the right) over a two-track ISO 8608 class C road at 15 m/s:
# each axle's spring and damper act along their own line, so each wheel feels the
# geometry's motion ratio (0.452 at design), and as the wheels scrub across, the loads
# through the linkages turn with the body's roll. The GA tunes both axles for comfort
# at the driver's seat, keeping the tyres' dynamic loads and the travel in bounds.
# Run: suspga optimize scenarios/full_car_linkage_iso.yaml
name: full-car-linkage-iso
vehicle:
  model: full_car_linkage
  hardpoints: ../tests/data/suspensions/HMMWV_DoubleWishboneFront.json
  sprung_mass: 2400.0             # kg, the body
  pitch_inertia: 3600.0           # kg.m^2 about the CG
  roll_inertia: 900.0             # kg.m^2 about the CG
  cg_to_front: 1.6                # m
  cg_to_rear: 1.7                 # m (wheelbase 3.3 m; track 1.82 m from the file)
  seat_position: 0.3              # m ahead of the CG: the driver's seat
  seat_lateral_position: 0.45     # m left of the CG
  cg_above_roll_axis: 0.4         # m, the roll moment arm in cornering
  front_unsprung_mass: 60.0       # kg per wheel: upright, wheel and brake
  rear_unsprung_mass: 60.0
  front_tire_stiffness: 300000.0  # N/m per tyre
  rear_tire_stiffness: 300000.0
  front_tire_damping: 150.0       # N.s/m
  rear_tire_damping: 150.0
road:
  kind: iso8608
  class: C
  length: 45.0                    # m
  spacing: 0.25                   # m
  seed: 8608
  tracks: {width: 1.82, coherence: isotropic}
speed: 15.0                       # m/s
design:                           # per wheel, along the spring's line (x MR^2 = 0.20 at the wheel)
  ks_f: [100000, 600000]          # N/m
  cs_f: [2000, 60000]             # N.s/m
  ks_r: [100000, 600000]
  cs_r: [2000, 60000]
objective:
  kind: metric
  metric: wk_rms_seat_accel       # ISO 2631-1 comfort at the driver's seat, m/s^2
  constraints:
    max_rms_dynamic_tire_load_ratio: {max: 0.25}
    max_abs_travel: {max: 0.05}   # m, the largest of the four
ga:
  seed: 1
