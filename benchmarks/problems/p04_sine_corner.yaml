# Wk comfort over a 10 m sine at 72 km/h (2 Hz), with bounds that leave the softest
# corner of the box as the optimum.
name: p04-sine-corner
vehicle: {model: quarter_car, sprung_mass: 800.0, unsprung_mass: 60.0,
          tire_stiffness: 250000.0, tire_damping: 500.0}
road: {kind: sine, wavelength: 10.0, amplitude: 0.01, length: 100.0, start: one_minus_cos}
speed: 20.0
simulation: {timestep: 0.001}
design: {ks: [60000, 150000], cs: [5000, 20000]}
objective: {kind: metric, metric: wk_rms_body_accel}
