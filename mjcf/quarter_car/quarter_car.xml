<!--
  Quarter car: a sprung mass on a suspension over an unsprung mass on a tyre.

  Units: SI (m, kg, s, N). Positions of the two slide joints are measured from
  the unloaded spring lengths; suspga starts every run at static equilibrium and
  reports responses from there.

  The sprung body is nested in the unsprung body, so the coordinate of joint
  "suspension" is the suspension deflection z1 - z2 and its stiffness/damping
  are the design's Ks and Cs. The tyre is the actuator "tire": with
  ctrl = kt*zg + ct*d(zg)/dt its force is kt*(zg - z2) + ct*(d(zg)/dt - dz2/dt).
  suspga rewrites masses, Ks, Cs, kt and ct by name per design.
-->
<mujoco model="quarter_car">
  <compiler angle="radian" autolimits="true"/>

  <!-- nothing here collides or is constrained: those stages are skipped (cheaper steps,
       docs/performance.md) -->
  <option timestep="0.001" integrator="implicitfast">
    <flag contact="disable" constraint="disable" equality="disable" frictionloss="disable"
          limit="disable" warmstart="disable" midphase="disable" filterparent="disable"
          island="disable"/>
  </option>

  <default>
    <default class="quarter_car">
      <joint type="slide" axis="0 0 1" armature="0" frictionloss="0"/>
      <geom contype="0" conaffinity="0" group="1"/>
      <site group="3" size="0.02"/>
      <default class="wheel">
        <geom type="cylinder" size="0.3 0.1" zaxis="0 1 0" rgba="0.15 0.15 0.15 1"/>
      </default>
      <default class="body_shell">
        <geom type="box" size="0.6 0.4 0.15" rgba="0.55 0.6 0.7 1"/>
      </default>
      <default class="spring">
        <geom type="cylinder" size="0.05" rgba="0.8 0.6 0.2 1"/>
      </default>
    </default>
  </default>

  <worldbody>
    <!-- wheel centre 0.3 m above the road datum (tyre radius) -->
    <body name="unsprung" pos="0 0 0.3" childclass="quarter_car">
      <joint name="wheel_hop"/>
      <!-- mass: unsprung mass Mus; inertia is irrelevant on a slide joint -->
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
  </sensor>

  <keyframe>
    <!-- unloaded springs; suspga computes the static equilibrium per design -->
    <key name="home" qpos="0 0"/>
  </keyframe>
</mujoco>
