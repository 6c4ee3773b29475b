# A mid-size passenger car on four wheels over a two-track ISO 8608 class B road at
# 90 km/h: per-axle springs, dampers and anti-roll bars traded between seat comfort,
# roll control and road holding (NSGA-II, six genes). The bars' trade-off: stiffer bars
# hold the body up in corners (roll_gradient_rad_per_g, from the roll stiffness) but
# pass each wheel's bumps across to the other side (seat comfort, tyre loads). The two wheel paths, 1.56 m apart,
# are synthesised with the isotropic coherence model (suspga/roads/iso8608.py); the rear
# wheels run the front wheels' paths (a + b)/v later.
name: full-car-iso
description: Full car (heave, pitch, roll; 6 genes) on a two-track ISO 8608 class B road, NSGA-II
vehicle:
  model: full_car
  sprung_mass: 1400.0             # kg, the body
  pitch_inertia: 2100.0           # kg.m^2 about the CG
  roll_inertia: 500.0             # kg.m^2 about the CG
  cg_to_front: 1.2                # m
  cg_to_rear: 1.5                 # m (wheelbase 2.7 m)
  front_track: 1.56               # m
  rear_track: 1.56                # m
  front_unsprung_mass: 40.0       # kg per wheel
  rear_unsprung_mass: 35.0        # kg per wheel
  front_tire_stiffness: 200000.0  # N/m per tyre
  rear_tire_stiffness: 200000.0   # N/m
  front_tire_damping: 100.0       # N.s/m
  rear_tire_damping: 100.0        # N.s/m
  seat_position: 0.1              # m ahead of the CG: the driver's seat
  seat_lateral_position: 0.35     # m left of the CG
  cg_above_roll_axis: 0.5         # m, the roll moment arm in cornering
road:
  kind: iso8608
  class: B
  length: 250.0                   # m
  spacing: 0.25                   # m
  seed: 8608
  tracks: {width: 1.56, coherence: isotropic}
speed: 25.0                       # m/s = 90 km/h
simulation:
  timestep: 0.00025               # s: the cheapest that holds 0.5 % of the exact solution
  integrator: euler               # (benchmarks/bench_full_car.py: implicitfast needs 0.125 ms)
design:                           # per wheel; both axles' springs, dampers and bars free
  ks_f: [10000, 40000]            # N/m
  cs_f: [500, 4000]               # N.s/m
  ks_r: [10000, 40000]            # N/m
  cs_r: [500, 4000]               # N.s/m
  karb_f: [0, 40000]              # N/m of left-right travel difference
  karb_r: [0, 20000]              # N/m
algorithm: nsga2
objectives:                       # all minimised
  - wk_rms_seat_accel             # ISO 2631-1 vertical comfort at the seat
  - roll_gradient_rad_per_g       # roll control: body roll per g in steady cornering
  - max_rms_dynamic_tire_load_ratio   # road holding at the worst corner
constraints:
  max_abs_travel: {max: 0.08}     # m, to the bump stops, any corner
  body_freq_hz: {min: 0.9}        # Hz
nsga2:
  population: 40
  generations: 25
  seed: 1
