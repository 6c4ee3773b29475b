# The report's measured-road study (Tables 2-3, Figs. 5-10), on a STAND-IN road.
#
# The report drove its quarter car over a measured interstate profile (UMTRI, "PA42",
# 0.152 m spacing, 500 m, IRI 170 in/mi = 2.68 m/km). That file is not public here, so
# this scenario synthesises an ISO 8608 road with the same spacing and length whose IRI
# is 2.68 m/km (printed by `suspga road scenarios/paper_pa42.yaml`). It is a statistical
# stand-in, not the measured profile: see docs/REPRODUCTION.md.
#
# To use the real profile instead (e.g. an LTPP section 42xxxx from InfoPave, or the
# UMTRI ERD file), replace the road section with:
#   road:
#     kind: file
#     path: roads/pa42.erd      # relative to this file; ERD or two-column text/CSV
#     channel: 1                # ERD: which profile channel (left/right wheel path)
#     units: in                 # only if the file does not say (ERD UNITSNAM/XUNITS)
name: paper-pa42
description: Report measured-road study on an ISO 8608 stand-in with IRI 2.68 m/km
vehicle:
  model: quarter_car
  sprung_mass: 1500.0         # kg
  unsprung_mass: 50.0         # kg
  tire_stiffness: 200000.0    # N/m
  tire_damping: 876.0         # N.s/m
road:
  kind: iso8608
  gd_n0: 25.35e-6             # m^3 at n0 = 0.1 cycle/m (class A); chosen for IRI 2.68 m/km
  length: 500.0               # m
  spacing: 0.152              # m, as UMTRI's profiler
  seed: 42
  band: [0.011, 2.83]         # cycle/m, ISO 8608's fitted range
speed: 22.2222                # m/s = 80 km/h, the IRI reference speed (the report gives none)
simulation:
  timestep: 0.0015            # s; worst metric 0.40 % off the exact solution here (2 ms: 0.51 %)
  integrator: implicitfast
design:
  ks: [40000, 170000]         # N/m
  cs: [10000, 140000]         # N.s/m
objective:
  kind: paper
  alpha: [3, 100, 100, 1000, 10000]
  limits: {body_accel: 9.8, body_freq: 1.0, susp_travel: 0.13}
