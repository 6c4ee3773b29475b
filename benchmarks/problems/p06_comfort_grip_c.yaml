# Comfort and grip on ISO 8608 class C at 54 km/h: Wk r.m.s. plus 5 x the r.m.s. dynamic
# tyre load ratio for a light 500 kg corner.
name: p06-comfort-grip-c
vehicle: {model: quarter_car, sprung_mass: 500.0, unsprung_mass: 50.0,
          tire_stiffness: 200000.0, tire_damping: 200.0}
road: {kind: iso8608, class: C, length: 200.0, spacing: 0.1, seed: 21}
speed: 15.0
simulation: {timestep: 0.001}
design: {ks: [8000, 80000], cs: [300, 8000]}
objective: {kind: weighted, weights: {wk_rms_body_accel: 1.0, rms_dynamic_tire_load_ratio: 5.0}}
