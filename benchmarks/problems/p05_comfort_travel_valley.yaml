# Comfort against working space on ISO 8608 class B at 90 km/h: Wk r.m.s. plus 300 x the
# r.m.s. travel, a long curved valley between soft-and-damped and hard-and-light.
name: p05-comfort-travel-valley
vehicle: {model: quarter_car, sprung_mass: 1000.0, unsprung_mass: 40.0,
          tire_stiffness: 220000.0, tire_damping: 300.0}
road: {kind: iso8608, class: B, length: 250.0, spacing: 0.1, seed: 11}
speed: 25.0
simulation: {timestep: 0.001}
design: {ks: [10000, 120000], cs: [300, 10000]}
objective: {kind: weighted, weights: {wk_rms_body_accel: 1.0, rms_susp_travel: 300.0}}
