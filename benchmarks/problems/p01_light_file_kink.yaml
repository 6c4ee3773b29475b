# A light car (250 kg corner) over the measured Sorel profile at 72 km/h, the report's
# objective with a heavy 1 Hz body-frequency penalty (a3 = 10,000): a kink at
# ks = (2 pi)^2 ms = 9.87 kN/m,
# and the damping wants its lower bound.
name: p01-light-file-kink
vehicle: {model: quarter_car, sprung_mass: 250.0, unsprung_mass: 30.0,
          tire_stiffness: 150000.0, tire_damping: 300.0}
road: {kind: file, path: ../../tests/data/sorel_profile_1.txt}
speed: 20.0
simulation: {timestep: 0.0005, duration: 10.0}
design: {ks: [6000, 40000], cs: [300, 3000]}
objective: {kind: paper, alpha: [3, 100, 10000, 1000, 10000]}
