<!--
  Half car (pitch plane): a chassis with heave and pitch over a front and a rear
  wheel, each on its own suspension slide joint, each on a tyre that replays the road.

  Units: SI (m, kg, s, N, rad). x points forward, z up; pitch is the rotation about
  +y, so a positive pitch lowers the nose (a point x ahead of the CG moves by -x*pitch).

  Structure (every element named; suspga writes parameters into them by name):
    chassis          body at the CG, mass = sprung mass, inertia[1] = pitch inertia
      heave, pitch   slide z and hinge y joints of the chassis
      seat           site on the chassis, x = seat distance from the CG
      front_unsprung body at x = +a (CG to front axle), mass = front unsprung mass
        front_suspension  slide joint: stiffness/damping = front Ks/Cs; its coordinate
                          is the wheel's position relative to the body (minus the travel)
        front_contact     site where the tyre force acts: the wheel centre, level with
                          the CG, so that the static tyre load exerts no pitch moment
                          as the body pitches (below the CG it would add a geometric
                          stiffness of load x height)
      rear_unsprung  body at x = -b (CG to rear axle), the same for the rear
    road             world site at the road datum
    tire_front/rear  actuators between the contact sites and the road datum: with
                     ctrl = kt*zg + ct*d(zg)/dt their force is kt*(zg - zc) + ct*(d(zg)/dt - d(zc)/dt),
                     zc the wheel centre's height; the rear replays the road delayed
                     by wheelbase / speed.

  The CG sits at wheel-centre height, so the wheels' weight exerts no pitch moment as
  the body pitches: the textbook pitch-plane model, which the exact linear reference
  in suspga.vehicles.half_car solves. To extend: add bodies under the chassis (an engine on
  its mounts, a seat on a cushion) and sensors; keep the names above.
-->
<mujoco model="half_car">
  <compiler angle="radian" autolimits="true"/>

  <option timestep="0.0005" integrator="implicitfast">
    <flag contact="disable" constraint="disable" equality="disable" frictionloss="disable"
          limit="disable" warmstart="disable" midphase="disable" filterparent="disable"
          island="disable"/>
  </option>

  <custom>
    <!-- tells suspga which vehicle kind this MJCF is (quarter_car if absent) -->
    <text name="suspga_kind" data="half_car"/>
  </custom>

  <default>
    <default class="half_car">
      <joint armature="0" frictionloss="0"/>
      <geom contype="0" conaffinity="0" group="1"/>
      <site group="3" size="0.02"/>
      <default class="suspension">
        <joint type="slide" axis="0 0 1"/>
      </default>
      <default class="wheel">
        <geom type="cylinder" size="0.3 0.1" zaxis="0 1 0" rgba="0.15 0.15 0.15 1"/>
      </default>
      <default class="tire">
        <general gainprm="1" biastype="affine" gear="0 0 1 0 0 0"/>
      </default>
    </default>
  </default>

  <worldbody>
    <!-- the road datum, one tyre radius below the wheel centres: the tyres' length is
         the wheel centre's height above it -->
    <site name="road" pos="0 0 0.3" group="3"/>
    <!-- CG at the wheel-centre height (tyre radius 0.3 m) -->
    <body name="chassis" pos="0 0 0.3" childclass="half_car">
      <joint name="heave" type="slide" axis="0 0 1"/>
      <joint name="pitch" type="hinge" axis="0 1 0"/>
      <!-- mass: sprung mass; diaginertia[1]: pitch inertia about the CG, kg.m^2 -->
      <inertial pos="0 0 0" mass="1200" diaginertia="400 1800 1900"/>
      <geom name="body_shell" type="box" pos="0 0 0.4" size="2.1 0.8 0.3" rgba="0.55 0.6 0.7 1"/>
      <site name="cg"/>
      <site name="seat" pos="0.2 0 0"/>
      <body name="front_unsprung" pos="1.2 0 0">
        <joint name="front_suspension" class="suspension" stiffness="30000" damping="2500"/>
        <inertial pos="0 0 0" mass="40" diaginertia="0.001 0.001 0.001"/>
        <geom name="front_wheel" class="wheel"/>
        <site name="front_contact"/>
      </body>
      <body name="rear_unsprung" pos="-1.5 0 0">
        <joint name="rear_suspension" class="suspension" stiffness="28000" damping="2300"/>
        <inertial pos="0 0 0" mass="40" diaginertia="0.001 0.001 0.001"/>
        <geom name="rear_wheel" class="wheel"/>
        <site name="rear_contact"/>
      </body>
    </body>
  </worldbody>

  <actuator>
    <!-- force = ctrl - kt*length - ct*velocity; biasprm = [0, -kt (N/m), -ct (N.s/m)] -->
    <general name="tire_front" class="tire" site="front_contact" refsite="road"
             biasprm="0 -200000 -100"/>
    <general name="tire_rear" class="tire" site="rear_contact" refsite="road"
             biasprm="0 -200000 -100"/>
  </actuator>

  <sensor>
    <framepos name="cg_pos" objtype="site" objname="cg"/>
    <framelinvel name="cg_vel" objtype="site" objname="cg"/>
    <jointpos name="pitch_angle" joint="pitch"/>
    <frameangvel name="pitch_rate" objtype="site" objname="cg"/>
    <framelinvel name="seat_vel" objtype="site" objname="seat"/>
    <jointpos name="front_travel" joint="front_suspension"/>
    <jointpos name="rear_travel" joint="rear_suspension"/>
    <framepos name="front_wheel_pos" objtype="site" objname="front_contact"/>
    <framepos name="rear_wheel_pos" objtype="site" objname="rear_contact"/>
    <actuatorfrc name="tire_front_force" actuator="tire_front"/>
    <actuatorfrc name="tire_rear_force" actuator="tire_rear"/>
  </sensor>
</mujoco>
