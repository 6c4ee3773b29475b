# A held-out problem for the GA on a half car on linkage corners (not a shipped study):
# one side of a compact car on Chrono's generic MacPherson strut at both axles, over an
# ISO 8608 class C road at 15 m/s; the front and rear dampers along the struts tuned
# for comfort at the seat, each tyre's r.m.s. dynamic load at most 25 % of its static.
# Run: python benchmarks/bench_defaults.py benchmarks/linkage/half_car_strut_dampers.yaml
name: half-car-strut-dampers
vehicle:
  model: half_car_linkage
  hardpoints: ../../tests/data/suspensions/Generic_MacPhersonStrut.json
  sprung_mass: 700.0              # kg, one side's share
  pitch_inertia: 1000.0           # kg.m^2
  cg_to_front: 1.1                # m
  cg_to_rear: 1.5                 # m
  seat_position: -0.2             # m, behind the CG
  front_unsprung_mass: 35.0       # kg
  rear_unsprung_mass: 30.0
  front_tire_stiffness: 250000.0  # N/m
  rear_tire_stiffness: 250000.0
  front_tire_damping: 100.0       # N.s/m
  rear_tire_damping: 100.0
  front_suspension_stiffness: 32000.0   # N/m along the strut (x MR^2 = 0.85 at the wheel)
  rear_suspension_stiffness: 24000.0
road:
  kind: iso8608
  class: C
  length: 30.0                    # m
  spacing: 0.25
  seed: 2024
speed: 15.0                       # m/s
design:
  cs_f: [300, 8000]               # N.s/m along the strut
  cs_r: [300, 8000]
objective:
  kind: metric
  metric: wk_rms_seat_accel
  constraints:
    rms_front_dynamic_tire_load_ratio: {max: 0.25}
    rms_rear_dynamic_tire_load_ratio: {max: 0.25}
ga:
  seed: 1
