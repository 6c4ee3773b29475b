# A half car with six genes (springs, dampers and unsprung masses per axle) on ISO 8608
# class B at 72 km/h: seat comfort plus road holding at both axles.
name: p10-half-car-six-genes
vehicle: {model: half_car, seat_position: 0.3}
road: {kind: iso8608, class: B, length: 160.0, spacing: 0.1, seed: 17}
speed: 20.0
simulation: {timestep: 0.0005}
design:
  ks_f: [15000, 80000]
  cs_f: [1000, 8000]
  ks_r: [15000, 80000]
  cs_r: [1000, 8000]
  mus_f: [50, 110]
  mus_r: [50, 110]
objective:
  kind: weighted
  weights: {wk_rms_seat_accel: 1.0, rms_front_dynamic_tire_load_ratio: 2.0,
            rms_rear_dynamic_tire_load_ratio: 2.0}
