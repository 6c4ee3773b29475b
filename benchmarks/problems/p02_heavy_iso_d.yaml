# A heavy corner (2,500 kg, a truck axle end) on an ISO 8608 class D road at 54 km/h:
# Wk comfort with the travel held to 10 cm (a constraint, a penalty kink).
name: p02-heavy-iso-d
vehicle: {model: quarter_car, sprung_mass: 2500.0, unsprung_mass: 120.0,
          tire_stiffness: 800000.0, tire_damping: 1000.0}
road: {kind: iso8608, class: D, length: 150.0, spacing: 0.1, seed: 3}
speed: 15.0
simulation: {timestep: 0.001}
design: {ks: [50000, 400000], cs: [2000, 30000]}
objective:
  kind: metric
  metric: wk_rms_body_accel
  constraints: {max_abs_susp_travel: {max: 0.1}}
