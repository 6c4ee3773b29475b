# The report's objective on ISO 8608 class B at 72 km/h for a 600 kg corner whose
# damping bounds start above what the objective wants: the optimum on the cs bound.
name: p08-paper-damping-bound
vehicle: {model: quarter_car, sprung_mass: 600.0, unsprung_mass: 40.0,
          tire_stiffness: 200000.0, tire_damping: 300.0}
road: {kind: iso8608, class: B, length: 200.0, spacing: 0.1, seed: 13}
speed: 20.0
simulation: {timestep: 0.001}
design: {ks: [20000, 100000], cs: [2500, 12000]}
objective: {kind: paper}
