# Road holding: a 400 kg corner on a smooth ISO 8608 class A road at 108 km/h, the r.m.s.
# dynamic tyre load alone (an interior optimum in damping).
name: p03-iso-a-tyre-load
vehicle: {model: quarter_car, sprung_mass: 400.0, unsprung_mass: 45.0,
          tire_stiffness: 180000.0, tire_damping: 200.0}
road: {kind: iso8608, class: A, length: 300.0, spacing: 0.1, seed: 5}
speed: 30.0
simulation: {timestep: 0.0005}
design: {ks: [10000, 80000], cs: [500, 6000]}
objective: {kind: metric, metric: rms_dynamic_tire_load_ratio}
