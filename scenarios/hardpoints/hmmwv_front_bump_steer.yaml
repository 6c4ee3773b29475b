# The HMMWV front double wishbone (Project Chrono::Vehicle's hardpoints) re-pointed for
# no bump steer and a milder camber gain: the tie rod's two ends and the upper arm's two
# chassis pivots move up or down by up to 25 mm; the roll centre stays within a window
# and the motion ratio above a floor. At the file's points: bump steer -5.95 deg/m,
# camber gain -23.1 deg/m, roll centre 352 mm, motion ratio 0.452 (docs/linkage.md).
# Run: suspga hardpoints scenarios/hardpoints/hmmwv_front_bump_steer.yaml
name: hmmwv-front-bump-steer
hardpoints: ../../tests/data/suspensions/HMMWV_DoubleWishboneFront.json
tyre_radius: 0.47                     # m, the HMMWV's 37-inch tyre loaded
design:                               # m, in the suspension's frame (z up)
  tierod_chassis.z: [0.029, 0.079]    # the file's 0.054
  tierod_upright.z: [-0.041, 0.009]   # -0.016
  upper_arm_front.z: [0.220, 0.270]   # 0.245
  upper_arm_back.z: [0.171, 0.221]    # 0.196
objective:
  targets:                            # ((metric - value) / scale)^2, summed
    bump_steer_deg_per_m: {value: 0.0, scale: 0.5}
    camber_gain_deg_per_m: {value: -15.0, scale: 0.5}
  constraints:
    roll_centre_height_design_m: {min: 0.25, max: 0.40}
    motion_ratio_design: {min: 0.40}
ga:
  seed: 1
