# A held-out problem for the GA on a linkage corner (not a shipped study): Chrono's
# generic MacPherson strut under a lighter quarter car (300 kg body, 35 kg wheel) over
# a 5 cm bump at 12 m/s, spring and damper along the strut, travel at most 40 mm.
# Run: python benchmarks/bench_defaults.py benchmarks/linkage/strut_bump.yaml --seeds 10
name: strut-bump
vehicle:
  model: quarter_car_linkage
  hardpoints: ../../tests/data/suspensions/Generic_MacPhersonStrut.json
  sprung_mass: 300.0        # kg
  unsprung_mass: 35.0       # kg
  tire_stiffness: 200000.0  # N/m
  tire_damping: 100.0       # N.s/m
road:
  kind: event
  length: 20.0              # m
  background: flat
  events:
    - {shape: half_sine, start: 6.0, length: 0.5, height: 0.05}
speed: 12.0                 # m/s
design:
  ks: [15000, 90000]        # N/m along the strut (x MR^2 = 0.85 at the wheel)
  cs: [500, 10000]          # N.s/m along the strut
objective:
  kind: metric
  metric: wk_rms_body_accel
  constraints:
    max_abs_susp_travel: {max: 0.04}
ga:
  seed: 1
