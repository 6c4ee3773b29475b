# The HMMWV front's roll centre against its bump steer: the tie rod's two ends and the
# upper arm's two chassis pivots move up or down by up to 25 mm (as in
# hmmwv_front_bump_steer.yaml), NSGA-II finds the designs for which a lower roll centre
# costs bump steer, the camber gain kept at -10 deg/m or stronger.
# Run: suspga hardpoints scenarios/hardpoints/hmmwv_front_roll_centre.yaml
name: hmmwv-front-roll-centre
hardpoints: ../../tests/data/suspensions/HMMWV_DoubleWishboneFront.json
tyre_radius: 0.47                     # m
design:                               # m, in the suspension's frame (z up)
  tierod_chassis.z: [0.029, 0.079]    # the file's 0.054
  tierod_upright.z: [-0.041, 0.009]   # -0.016
  upper_arm_front.z: [0.220, 0.270]   # 0.245
  upper_arm_back.z: [0.171, 0.221]    # 0.196
objective:
  targets:                            # defines bump_steer_deg_per_m_deviation
    bump_steer_deg_per_m: {value: 0.0, scale: 0.5}
algorithm: nsga2
objectives: [bump_steer_deg_per_m_deviation, roll_centre_height_design_m]
constraints:
  camber_gain_deg_per_m: {max: -10.0}   # deg/m
nsga2: {population: 24, generations: 15, seed: 1}
