<!--
  Half car (pitch plane) on two linkage corners: the chassis with heave and pitch, as
  the slide-joint half car, its front and rear wheels each carried by a double
  wishbone or a MacPherson strut built from the scenario's hardpoints
  (vehicle.hardpoints: a Chrono::Vehicle suspension JSON or the same points in YAML;
  the same corner at both axles).

  Units: SI (m, kg, s, N, rad). x forward, y left, z up; pitch is the rotation about
  +y, so a positive pitch lowers the nose (a point x ahead of the CG moves -x*pitch).
  The chassis's origin is its CG. suspga attaches each corner under "front_mount"
  (x = +a) and "rear_mount" (x = -b), with its wheel centre at the mount's x and at
  the CG's height (so that the static tyre loads exert no pitch moment as the body
  pitches: the textbook pitch-plane model), every name the corner adds prefixed
  "front_" or "rear_": the arms, upright and tie rod (or strut), their loop
  closures, and the sites this file names ("<axle>_spring_top",
  "<axle>_spring_bottom", "<axle>_wheel_centre", "<axle>_spin"). It then moves
  "<axle>_tyre_ref" under the wheel centre, raised per design by the static load
  over kt.

  Each spring and damper is the spatial tendon "<axle>_spring" (stiffness = ks, damping
  = cs along the spring's line; its free length solved per design so that the design
  position is the static equilibrium). Each tyre is the actuator "<axle>_tire" on the
  wheel centre's height above "<axle>_tyre_ref": with ctrl = kt*zg + ct*d(zg)/dt its
  force is kt*(zg - dz_w) + ct*(d(zg)/dt - dz_w/dt); the rear replays the front's road
  a + b behind.

  MuJoCo's equality constraints are soft: the loops close to 1e-7 m at a 0.2 ms step
  with the solver settings below (docs/linkage.md); a larger step opens them.
-->
<mujoco model="half_car_linkage">
  <compiler angle="radian" autolimits="true"/>

  <option timestep="0.0002" integrator="implicitfast" tolerance="1e-14" iterations="200"
          jacobian="dense" gravity="0 0 -9.81">
    <flag contact="disable" frictionloss="disable" limit="disable" midphase="disable"/>
  </option>

  <custom>
    <text name="suspga_kind" data="half_car_linkage"/>
  </custom>

  <default>
    <default class="half_car_linkage">
      <geom contype="0" conaffinity="0" group="1"/>
      <site group="3" size="0.01"/>
    </default>
  </default>

  <worldbody>
    <site name="front_tyre_ref" class="half_car_linkage"/>
    <site name="rear_tyre_ref" class="half_car_linkage"/>
    <body name="chassis" childclass="half_car_linkage">
      <joint name="heave" type="slide" axis="0 0 1"/>
      <joint name="pitch" type="hinge" axis="0 1 0"/>
      <!-- mass: sprung mass ms; diaginertia[1]: pitch inertia iy about the CG -->
      <inertial pos="0 0 0" mass="1200" diaginertia="400 1800 1900"/>
      <geom name="body_shell" type="box" size="2.1 0.8 0.3" pos="0 0 0.7" mass="0"
            rgba="0.55 0.6 0.7 1"/>
      <site name="cg"/>
      <site name="seat" pos="0.2 0 0"/>
      <!-- the corners' frames: x = a ahead of the CG, b behind it -->
      <!-- "<axle>_axle": the body's point above the axle, level with the wheel centre -->
      <body name="front_mount" pos="1.2 0 0"><site name="front_axle"/></body>
      <body name="rear_mount" pos="-1.5 0 0"><site name="rear_axle"/></body>
    </body>
  </worldbody>

  <tendon>
    <!-- stiffness = ks_f / ks_r (N/m), damping = cs_f / cs_r (N.s/m), along the line -->
    <spatial name="front_spring" stiffness="60000" damping="3000" width="0.02"
             rgba="0.8 0.15 0.15 1">
      <site site="front_spring_top"/>
      <site site="front_spring_bottom"/>
    </spatial>
    <spatial name="rear_spring" stiffness="60000" damping="3000" width="0.02"
             rgba="0.8 0.15 0.15 1">
      <site site="rear_spring_top"/>
      <site site="rear_spring_bottom"/>
    </spatial>
  </tendon>

  <actuator>
    <!-- force = ctrl - kt*h - ct*h' on the wheel centre's height h above its tyre_ref;
         biasprm = [0, -kt (N/m), -ct (N.s/m)] -->
    <general name="front_tire" site="front_wheel_centre" refsite="front_tyre_ref"
             gear="0 0 1 0 0 0" gainprm="1" biastype="affine" biasprm="0 -400000 -200"/>
    <general name="rear_tire" site="rear_wheel_centre" refsite="rear_tyre_ref"
             gear="0 0 1 0 0 0" gainprm="1" biastype="affine" biasprm="0 -400000 -200"/>
  </actuator>

  <sensor>
    <framepos name="cg_pos" objtype="site" objname="cg"/>
    <framelinvel name="cg_vel" objtype="site" objname="cg"/>
    <jointpos name="pitch_angle" joint="pitch"/>
    <frameangvel name="pitch_rate" objtype="site" objname="cg"/>
    <framelinvel name="seat_vel" objtype="site" objname="seat"/>
    <framepos name="front_axle_pos" objtype="site" objname="front_axle"/>
    <framepos name="rear_axle_pos" objtype="site" objname="rear_axle"/>
    <framepos name="front_wheel_pos" objtype="site" objname="front_wheel_centre"/>
    <framepos name="rear_wheel_pos" objtype="site" objname="rear_wheel_centre"/>
    <framepos name="front_spin_pos" objtype="site" objname="front_spin"/>
    <framepos name="rear_spin_pos" objtype="site" objname="rear_spin"/>
    <tendonpos name="front_spring_length" tendon="front_spring"/>
    <tendonpos name="rear_spring_length" tendon="rear_spring"/>
    <actuatorfrc name="front_tire_force" actuator="front_tire"/>
    <actuatorfrc name="rear_tire_force" actuator="rear_tire"/>
  </sensor>
</mujoco>
