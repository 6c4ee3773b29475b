# The report's objective with its weights moved (frequency penalty 10 x heavier, the
# displacement term lighter) on ISO 8608 class C at 90 km/h, a 1,200 kg corner.
name: p07-paper-alpha-c
vehicle: {model: quarter_car, sprung_mass: 1200.0, unsprung_mass: 45.0,
          tire_stiffness: 250000.0, tire_damping: 500.0}
road: {kind: iso8608, class: C, length: 250.0, spacing: 0.1, seed: 7}
speed: 25.0
simulation: {timestep: 0.0005}
design: {ks: [20000, 160000], cs: [1000, 15000]}
objective: {kind: paper, alpha: [1, 100, 1000, 1000, 10000]}
