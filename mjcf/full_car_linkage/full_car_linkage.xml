<!--
  Full car on four linkage corners: the chassis with heave, pitch and roll, as the
  slide-joint full car, each wheel carried by a double wishbone or a MacPherson strut
  built from the scenario's hardpoints (vehicle.hardpoints: a Chrono::Vehicle
  suspension JSON or the same points in YAML): the file's (left) corner at the left
  wheels, its mirror in y at the right ones. No anti-roll bars.

  Units: SI (m, kg, s, N, rad). x forward, y left, z up; pitch is the rotation about
  +y (a positive pitch lowers the nose), roll about +x after it (a positive roll lifts
  the left side): a body point (x, y) from the CG moves z - x*pitch + y*roll. The
  chassis's origin is its CG. suspga attaches each corner under "<corner>_mount"
  (x = +a or -b, on the centreline), its wheel centre at the mount's x, at the file's
  track (y of the wheel centre, mirrored on the right) and at the CG's height (so the
  static tyre loads exert no moment as the body pitches and rolls), every name the
  corner adds prefixed "<corner>_" (front_left_, front_right_, rear_left_,
  rear_right_): the arms, upright and tie rod (or strut), their loop closures, the
  sites this file names ("<corner>_spring_top", "<corner>_spring_bottom",
  "<corner>_wheel_centre", "<corner>_spin") and "<corner>_hp_<point>". It then puts
  "<corner>_axle" over the wheel centre and "<corner>_tyre_ref" under it, raised per
  design by the static load over kt.

  Each spring and damper is the spatial tendon "<corner>_spring" (stiffness = ks,
  damping = cs along the spring's line; its free length solved per design so that the
  design position is the static equilibrium). Each tyre is the actuator
  "<corner>_tire" on the wheel centre's height above "<corner>_tyre_ref": with
  ctrl = kt*zg + ct*d(zg)/dt its force is kt*(zg - dz_w) + ct*(d(zg)/dt - dz_w/dt); the
  left tyres run the road's left path, the right ones its right path, the rears a + b
  behind the fronts.

  MuJoCo's equality constraints are soft: the loops close to 1e-7 m at a 0.2 ms step
  with the solver settings below (docs/linkage.md); a larger step opens them.
-->
<mujoco model="full_car_linkage">
  <compiler angle="radian" autolimits="true"/>

  <option timestep="0.0002" integrator="implicitfast" tolerance="1e-14" iterations="200"
          jacobian="dense" gravity="0 0 -9.81">
    <flag contact="disable" frictionloss="disable" limit="disable" midphase="disable"/>
  </option>

  <custom>
    <text name="suspga_kind" data="full_car_linkage"/>
  </custom>

  <default>
    <default class="full_car_linkage">
      <geom contype="0" conaffinity="0" group="1"/>
      <site group="3" size="0.01"/>
    </default>
  </default>

  <worldbody>
    <site name="front_left_tyre_ref" class="full_car_linkage"/>
    <site name="front_right_tyre_ref" class="full_car_linkage"/>
    <site name="rear_left_tyre_ref" class="full_car_linkage"/>
    <site name="rear_right_tyre_ref" class="full_car_linkage"/>
    <body name="chassis" childclass="full_car_linkage">
      <joint name="heave" type="slide" axis="0 0 1"/>
      <joint name="pitch" type="hinge" axis="0 1 0"/>
      <joint name="roll" type="hinge" axis="1 0 0"/>
      <!-- mass: sprung mass ms; diaginertia: roll ix, pitch iy (about the CG), yaw -->
      <inertial pos="0 0 0" mass="1400" diaginertia="500 2100 2300"/>
      <geom name="body_shell" type="box" size="2.1 0.9 0.3" pos="0 0 0.7" mass="0"
            rgba="0.55 0.6 0.7 1"/>
      <site name="cg"/>
      <site name="seat" pos="0.1 0.35 0"/>
      <!-- the roll axis below the CG by hr (the roll gradient's moment arm) -->
      <site name="roll_axis" pos="0 0 -0.5"/>
      <!-- the corners' frames: x = a ahead of the CG, b behind it; "<corner>_axle": the
           body's point over the wheel centre (placed by suspga) -->
      <body name="front_left_mount" pos="1.2 0 0"><site name="front_left_axle"/></body>
      <body name="front_right_mount" pos="1.2 0 0"><site name="front_right_axle"/></body>
      <body name="rear_left_mount" pos="-1.5 0 0"><site name="rear_left_axle"/></body>
      <body name="rear_right_mount" pos="-1.5 0 0"><site name="rear_right_axle"/></body>
    </body>
  </worldbody>

  <tendon>
    <!-- stiffness = ks_f / ks_r (N/m), damping = cs_f / cs_r (N.s/m), along the line -->
    <spatial name="front_left_spring" stiffness="60000" damping="3000" width="0.02"
             rgba="0.8 0.15 0.15 1">
      <site site="front_left_spring_top"/>
      <site site="front_left_spring_bottom"/>
    </spatial>
    <spatial name="front_right_spring" stiffness="60000" damping="3000" width="0.02"
             rgba="0.8 0.15 0.15 1">
      <site site="front_right_spring_top"/>
      <site site="front_right_spring_bottom"/>
    </spatial>
    <spatial name="rear_left_spring" stiffness="60000" damping="3000" width="0.02"
             rgba="0.8 0.15 0.15 1">
      <site site="rear_left_spring_top"/>
      <site site="rear_left_spring_bottom"/>
    </spatial>
    <spatial name="rear_right_spring" stiffness="60000" damping="3000" width="0.02"
             rgba="0.8 0.15 0.15 1">
      <site site="rear_right_spring_top"/>
      <site site="rear_right_spring_bottom"/>
    </spatial>
  </tendon>

  <actuator>
    <!-- force = ctrl - kt*h - ct*h' on the wheel centre's height h above its tyre_ref;
         biasprm = [0, -kt (N/m), -ct (N.s/m)] -->
    <general name="front_left_tire" site="front_left_wheel_centre" refsite="front_left_tyre_ref"
             gear="0 0 1 0 0 0" gainprm="1" biastype="affine" biasprm="0 -200000 -100"/>
    <general name="front_right_tire" site="front_right_wheel_centre" refsite="front_right_tyre_ref"
             gear="0 0 1 0 0 0" gainprm="1" biastype="affine" biasprm="0 -200000 -100"/>
    <general name="rear_left_tire" site="rear_left_wheel_centre" refsite="rear_left_tyre_ref"
             gear="0 0 1 0 0 0" gainprm="1" biastype="affine" biasprm="0 -200000 -100"/>
    <general name="rear_right_tire" site="rear_right_wheel_centre" refsite="rear_right_tyre_ref"
             gear="0 0 1 0 0 0" gainprm="1" biastype="affine" biasprm="0 -200000 -100"/>
  </actuator>

  <sensor>
    <framepos name="cg_pos" objtype="site" objname="cg"/>
    <framelinvel name="cg_vel" objtype="site" objname="cg"/>
    <jointpos name="pitch_angle" joint="pitch"/>
    <jointvel name="pitch_rate" joint="pitch"/>
    <jointpos name="roll_angle" joint="roll"/>
    <jointvel name="roll_rate" joint="roll"/>
    <framelinvel name="seat_vel" objtype="site" objname="seat"/>
    <framepos name="front_left_axle_pos" objtype="site" objname="front_left_axle"/>
    <framepos name="front_right_axle_pos" objtype="site" objname="front_right_axle"/>
    <framepos name="rear_left_axle_pos" objtype="site" objname="rear_left_axle"/>
    <framepos name="rear_right_axle_pos" objtype="site" objname="rear_right_axle"/>
    <framepos name="front_left_wheel_pos" objtype="site" objname="front_left_wheel_centre"/>
    <framepos name="front_right_wheel_pos" objtype="site" objname="front_right_wheel_centre"/>
    <framepos name="rear_left_wheel_pos" objtype="site" objname="rear_left_wheel_centre"/>
    <framepos name="rear_right_wheel_pos" objtype="site" objname="rear_right_wheel_centre"/>
    <framepos name="front_left_spin_pos" objtype="site" objname="front_left_spin"/>
    <framepos name="front_right_spin_pos" objtype="site" objname="front_right_spin"/>
    <framepos name="rear_left_spin_pos" objtype="site" objname="rear_left_spin"/>
    <framepos name="rear_right_spin_pos" objtype="site" objname="rear_right_spin"/>
    <tendonpos name="front_left_spring_length" tendon="front_left_spring"/>
    <tendonpos name="front_right_spring_length" tendon="front_right_spring"/>
    <tendonpos name="rear_left_spring_length" tendon="rear_left_spring"/>
    <tendonpos name="rear_right_spring_length" tendon="rear_right_spring"/>
    <actuatorfrc name="front_left_tire_force" actuator="front_left_tire"/>
    <actuatorfrc name="front_right_tire_force" actuator="front_right_tire"/>
    <actuatorfrc name="rear_left_tire_force" actuator="rear_left_tire"/>
    <actuatorfrc name="rear_right_tire_force" actuator="rear_right_tire"/>
  </sensor>
</mujoco>
