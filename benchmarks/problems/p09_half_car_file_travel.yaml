# A half car (four genes) over the measured Sorel profile at 54 km/h: seat comfort with
# each axle's peak travel weighted in (the unseen four-gene case of issue 18).
name: p09-half-car-file-travel
vehicle: {model: half_car, seat_position: 0.3}
road: {kind: file, path: ../../tests/data/sorel_profile_1.txt}
speed: 15.0
simulation: {timestep: 0.0005, duration: 8.0}
design: {ks_f: [15000, 80000], cs_f: [1000, 8000], ks_r: [15000, 80000], cs_r: [1000, 8000]}
objective:
  kind: weighted
  weights: {wk_rms_seat_accel: 1.0, max_abs_front_travel: 10.0, max_abs_rear_travel: 10.0}
