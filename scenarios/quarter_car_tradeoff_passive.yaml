# Hrovat's trade-off, passive: the NSGA-II front of ISO 2631 comfort against travel for
# the semi-active study's corner on its ISO 8608 class C road, under the same
# road-holding limit. With quarter_car_tradeoff_on_off.yaml and
# quarter_car_tradeoff_lqr.yaml, `suspga report` draws the three fronts on one figure:
#   suspga optimize scenarios/quarter_car_tradeoff_passive.yaml --log logs/passive.mcap
#   suspga optimize scenarios/quarter_car_tradeoff_on_off.yaml --log logs/on_off.mcap
#   suspga optimize scenarios/quarter_car_tradeoff_lqr.yaml --log logs/lqr.mcap
#   suspga report logs/passive.mcap --against logs/on_off.mcap logs/lqr.mcap
name: quarter-car-tradeoff-passive
description: Quarter car, passive damper, NSGA-II front of Wk comfort against travel, ISO C
vehicle:
  model: quarter_car
  sprung_mass: 400.0          # kg, a corner's share of the body
  unsprung_mass: 40.0         # kg
  tire_stiffness: 200000.0    # N/m
  tire_damping: 100.0         # N.s/m
road:
  kind: iso8608
  class: C
  length: 60.0                # m
  spacing: 0.05               # m
  seed: 8608
speed: 20.0                   # m/s
simulation:
  timestep: 0.0002            # s
  integrator: rk4
design:
  ks: [15000, 40000]          # N/m
  cs: [200, 9000]             # N.s/m
objective:                    # the single-objective optimum marked on the front
  kind: metric
  metric: wk_rms_body_accel
algorithm: nsga2
objectives: [wk_rms_body_accel, rms_susp_travel]
constraints:
  rms_dynamic_tire_load_ratio: {max: 0.3}    # road holding
nsga2:
  population: 24
  generations: 20
  seed: 1
