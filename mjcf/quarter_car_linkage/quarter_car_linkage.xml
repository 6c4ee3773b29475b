<!--
  Quarter car on a linkage corner: the body on a vertical slide joint (as the
  slide-joint quarter car), its wheel carried by a double wishbone or a MacPherson
  strut built from the scenario's hardpoints (vehicle.hardpoints: a Chrono::Vehicle
  suspension JSON or the same points in YAML).

  Units: SI (m, kg, s, N). The body's frame is the hardpoints' frame (x forward, y
  left, z up) at the design position. suspga adds under "body" the arms, upright and
  tie rod (or strut) with their joints and loop closures, and the sites this file
  names: "spring_top" and "spring_bottom" (the spring's line), "wheel_centre" and
  "spin" (on the upright), and one "hp_<point>" per hardpoint (sensors "hp_<point>"),
  then moves "tyre_ref" under the wheel centre (raised per design by the static
  load over kt, so that the tyre carries it at the design position).

  The spring and damper are the spatial tendon "spring": its stiffness and damping
  are the design's ks and cs along the spring's line, and its free length is solved
  per design so that the design position is the static equilibrium. The tyre is the
  actuator "tire" on the wheel centre's height above "tyre_ref": with
  ctrl = kt*zg + ct*d(zg)/dt its force is kt*(zg - dz_w) + ct*(d(zg)/dt - dz_w/dt).

  MuJoCo's equality constraints are soft: the loops close to 1e-7 m at a 0.2 ms step
  with the solver settings below (docs/linkage.md); a larger step opens them.
-->
<mujoco model="quarter_car_linkage">
  <compiler angle="radian" autolimits="true"/>

  <option timestep="0.0002" integrator="implicitfast" tolerance="1e-14" iterations="200"
          jacobian="dense" gravity="0 0 -9.81">
    <flag contact="disable" frictionloss="disable" limit="disable" midphase="disable"/>
  </option>

  <custom>
    <text name="suspga_kind" data="quarter_car_linkage"/>
  </custom>

  <default>
    <default class="quarter_car_linkage">
      <geom contype="0" conaffinity="0" group="1"/>
      <site group="3" size="0.01"/>
    </default>
  </default>

  <worldbody>
    <site name="tyre_ref" class="quarter_car_linkage"/>
    <body name="body" childclass="quarter_car_linkage">
      <joint name="heave" type="slide" axis="0 0 1"/>
      <!-- mass: the sprung mass ms; on a slide joint its inertia is irrelevant -->
      <inertial pos="0 0 0.3" mass="400" diaginertia="10 10 10"/>
      <geom name="body_shell" type="box" size="0.3 0.3 0.05" pos="0 0 0.6" mass="0"
            rgba="0.55 0.6 0.7 1"/>
      <site name="body_imu"/>
    </body>
  </worldbody>

  <tendon>
    <!-- stiffness = ks (N/m), damping = cs (N.s/m), along the spring's line -->
    <spatial name="spring" stiffness="60000" damping="3000" width="0.02" rgba="0.8 0.15 0.15 1">
      <site site="spring_top"/>
      <site site="spring_bottom"/>
    </spatial>
  </tendon>

  <actuator>
    <!-- force = ctrl - kt*h - ct*h' on the wheel centre's height h above tyre_ref;
         biasprm = [0, -kt (N/m), -ct (N.s/m)] -->
    <general name="tire" site="wheel_centre" refsite="tyre_ref" gear="0 0 1 0 0 0"
             gainprm="1" biastype="affine" biasprm="0 -200000 -100"/>
  </actuator>

  <sensor>
    <framepos name="body_pos" objtype="site" objname="body_imu"/>
    <framelinvel name="body_vel" objtype="site" objname="body_imu"/>
    <framepos name="wheel_pos" objtype="site" objname="wheel_centre"/>
    <framelinvel name="wheel_vel" objtype="site" objname="wheel_centre"/>
    <framepos name="spin_pos" objtype="site" objname="spin"/>
    <tendonpos name="spring_length" tendon="spring"/>
    <tendonvel name="spring_velocity" tendon="spring"/>
    <actuatorfrc name="tire_force" actuator="tire"/>
  </sensor>
</mujoco>
