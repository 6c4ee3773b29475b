# The HMMWV front double wishbone under a quarter car, tuned over the pothole of
# quarter_car_pothole.yaml: the spring and damper act along their own line, so the
# wheel feels the geometry's motion ratio (0.452 at design) and its change over the
# travel; the wheel cambers and moves across as it drops into the hole.
# Run: suspga optimize scenarios/quarter_car_linkage_pothole.yaml
name: quarter-car-linkage-pothole
vehicle:
  model: quarter_car_linkage
  hardpoints: ../tests/data/suspensions/HMMWV_DoubleWishboneFront.json
  sprung_mass: 400.0        # kg, the body's share over this corner
  unsprung_mass: 40.0       # kg, upright, wheel and brake
  tire_stiffness: 200000.0  # N/m
  tire_damping: 100.0       # N.s/m
road:
  kind: event
  length: 24.0                # m
  background: flat
  events:
    - {shape: cosine_dip, start: 8.0, length: 0.8, depth: 0.06}   # a pothole, 6 cm
speed: 8.0                    # m/s
design:
  ks: [100000, 600000]      # N/m along the spring's line (x MR^2 = 0.20 at the wheel)
  cs: [2000, 80000]         # N.s/m along the spring's line
objective:
  kind: metric
  metric: wk_rms_body_accel
  constraints:
    max_abs_susp_travel: {max: 0.05}
ga:
  seed: 1
