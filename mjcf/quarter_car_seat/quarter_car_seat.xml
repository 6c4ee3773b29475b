<!--
  Quarter car with a driver seat: the report's quarter car plus a seat-and-occupant
  mass on a cushion spring and damper over the body. Three bodies on vertical slides.

  Units: SI (m, kg, s, N). Nested bodies, so each joint's coordinate is a deflection:
    unsprung   wheel on joint "wheel_hop" (z2), mass Mus
    sprung     body on joint "suspension" (z1 - z2): stiffness/damping = Ks/Cs, mass Ms
    seat       seat and occupant on joint "cushion" (z3 - z1): stiffness/damping =
               the cushion's, mass = seat + occupant
  The tyre is the actuator "tire": with ctrl = kt*zg + ct*d(zg)/dt its force is
  kt*(zg - z2) + ct*(d(zg)/dt - dz2/dt). suspga rewrites every mass, stiffness and
  damping by name per design and starts each run at static equilibrium.
-->
<mujoco model="quarter_car_seat">
  <compiler angle="radian" autolimits="true"/>

  <option timestep="0.001" integrator="implicitfast">
    <flag contact="disable" constraint="disable" equality="disable" frictionloss="disable"
          limit="disable" warmstart="disable" midphase="disable" filterparent="disable"
          island="disable"/>
  </option>

  <custom>
    <!-- tells suspga which vehicle kind this MJCF is -->
    <text name="suspga_kind" data="quarter_car_seat"/>
  </custom>

  <default>
    <default class="quarter_car_seat">
      <joint type="slide" axis="0 0 1" armature="0" frictionloss="0"/>
      <geom contype="0" conaffinity="0" group="1"/>
      <site group="3" size="0.02"/>
      <default class="wheel">
        <geom type="cylinder" size="0.3 0.1" zaxis="0 1 0" rgba="0.15 0.15 0.15 1"/>
      </default>
      <default class="body_shell">
        <geom type="box" size="0.6 0.4 0.15" rgba="0.55 0.6 0.7 1"/>
      </default>
      <default class="seat_shell">
        <geom type="box" size="0.25 0.25 0.1" rgba="0.7 0.35 0.3 1"/>
      </default>
      <default class="spring">
        <geom type="cylinder" size="0.05" rgba="0.8 0.6 0.2 1"/>
      </default>
    </default>
  </default>

  <worldbody>
    <!-- wheel centre 0.3 m above the road datum (tyre radius) -->
    <body name="unsprung" pos="0 0 0.3" childclass="quarter_car_seat">
      <joint name="wheel_hop"/>
      <inertial pos="0 0 0" mass="50" diaginertia="1 1 1"/>
      <geom name="wheel" class="wheel"/>
      <geom name="spring" class="spring" fromto="0 0 0 0 0 0.45"/>
      <site name="wheel_center"/>
      <body name="sprung" pos="0 0 0.6">
        <!-- stiffness = Ks (N/m), damping = Cs (N.s/m) -->
        <joint name="suspension" stiffness="71744" damping="48774"/>
        <inertial pos="0 0 0" mass="1500" diaginertia="100 100 100"/>
        <geom name="body_shell" class="body_shell"/>
        <site name="body_imu"/>
        <body name="seat" pos="0 0 0.45">
          <!-- the cushion: stiffness (N/m) and damping (N.s/m) of seat and occupant -->
          <joint name="cushion" stiffness="60000" damping="1500"/>
          <!-- mass: seat and occupant -->
          <inertial pos="0 0 0" mass="80" diaginertia="1 1 1"/>
          <geom name="seat_shell" class="seat_shell"/>
          <site name="seat_imu"/>
        </body>
      </body>
    </body>
  </worldbody>

  <actuator>
    <!-- force = ctrl - kt*q - ct*qdot; biasprm = [0, -kt (N/m), -ct (N.s/m)] -->
    <general name="tire" joint="wheel_hop" gainprm="1" biastype="affine"
             biasprm="0 -200000 -876"/>
  </actuator>

  <sensor>
    <framepos name="body_pos" objtype="site" objname="body_imu"/>
    <framelinvel name="body_vel" objtype="site" objname="body_imu"/>
    <jointpos name="wheel_pos" joint="wheel_hop"/>
    <jointpos name="susp_travel" joint="suspension"/>
    <jointvel name="wheel_vel" joint="wheel_hop"/>
    <!-- the tyre's force on the wheel, N: the dynamic tyre load, whatever bodies ride above -->
    <actuatorfrc name="tire_force" actuator="tire"/>
    <framepos name="seat_pos" objtype="site" objname="seat_imu"/>
    <framelinvel name="seat_vel" objtype="site" objname="seat_imu"/>
    <jointpos name="seat_travel" joint="cushion"/>
  </sensor>

  <keyframe>
    <!-- unloaded springs; suspga computes the static equilibrium per design -->
    <key name="home" qpos="0 0 0"/>
  </keyframe>
</mujoco>
