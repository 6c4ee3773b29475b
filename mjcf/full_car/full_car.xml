<!--
  Full car: a chassis with heave, pitch and roll over four wheels, each on its own
  suspension slide joint and its own tyre, which replays its wheel path of the road;
  front and rear anti-roll bars as fixed tendons across each axle.

  Units: SI (m, kg, s, N, rad). x points forward, y to the left, z up. Pitch is the
  rotation about +y (positive: nose down, a point x ahead of the CG moves by -x*pitch);
  roll the rotation about +x (positive: left side up, a point y to the left moves by
  +y*roll).

  Structure (every element named; suspga writes parameters into them by name):
    chassis               body at the CG: mass = sprung mass, diaginertia[0] = roll
                          inertia, [1] = pitch inertia (about the CG)
      heave, pitch, roll  slide z, hinge y and hinge x joints of the chassis
      seat                site on the chassis at (x, y) from the CG
      roll_axis           site on the chassis below the CG at the roll axis's height
                          (the body's roll in steady cornering: roll_gradient_rad_per_g;
                          the ride model itself rolls about the CG)
      <corner>_unsprung   body at (+a, +tf/2) front_left, (+a, -tf/2) front_right,
                          (-b, +tr/2) rear_left, (-b, -tr/2) rear_right; mass =
                          that axle's unsprung mass per wheel
        <corner>_suspension  slide joint: stiffness/damping = that axle's Ks/Cs per
                          wheel; its coordinate is the wheel relative to the body
                          (minus the travel)
        <corner>_contact  site where the tyre force acts: the wheel centre, level with
                          the CG (the textbook model: the static loads exert no
                          moment as the body pitches or rolls)
    road                  world site at the road datum
    tire_<corner>         actuators between the contact sites and the road datum:
                          force kt*(zg - zc) + ct*(d(zg)/dt - d(zc)/dt) with
                          ctrl = kt*zg + ct*d(zg)/dt; left tyres replay the left
                          wheel path, right tyres the right one, rear tyres delayed
                          by wheelbase / speed
    front_anti_roll_bar, rear_anti_roll_bar
                          fixed tendons: length = left minus right suspension
                          coordinate, stiffness = the bar's rate (N/m of travel
                          difference): it resists only the two sides' difference

  The exact 7-DOF linear reference in suspga.vehicles.full_car solves this model. To
  extend: add bodies under the chassis (an engine on its mounts, a seat on a cushion)
  and sensors; keep the names above.
-->
<mujoco model="full_car">
  <compiler angle="radian" autolimits="true"/>

  <option timestep="0.0005" integrator="implicitfast">
    <flag contact="disable" constraint="disable" equality="disable" frictionloss="disable"
          limit="disable" warmstart="disable" midphase="disable" filterparent="disable"
          island="disable"/>
  </option>

  <custom>
    <!-- tells suspga which vehicle kind this MJCF is (quarter_car if absent) -->
    <text name="suspga_kind" data="full_car"/>
  </custom>

  <default>
    <default class="full_car">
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
    <!-- the road datum under the wheel centres -->
    <site name="road" pos="0 0 0.3" group="3"/>
    <!-- CG at the wheel-centre height (tyre radius 0.3 m) -->
    <body name="chassis" pos="0 0 0.3" childclass="full_car">
      <joint name="heave" type="slide" axis="0 0 1"/>
      <joint name="pitch" type="hinge" axis="0 1 0"/>
      <joint name="roll" type="hinge" axis="1 0 0"/>
      <!-- mass: sprung mass; diaginertia: roll, pitch, yaw inertia about the CG, kg.m^2 -->
      <inertial pos="0 0 0" mass="1400" diaginertia="500 2100 2300"/>
      <geom name="body_shell" type="box" pos="0 0 0.4" size="2.2 0.85 0.3" rgba="0.55 0.6 0.7 1"/>
      <site name="cg"/>
      <site name="seat" pos="0.1 0.35 0"/>
      <site name="roll_axis" pos="0 0 -0.5"/>
      <body name="front_left_unsprung" pos="1.2 0.78 0">
        <joint name="front_left_suspension" class="suspension" stiffness="25000" damping="2000"/>
        <inertial pos="0 0 0" mass="40" diaginertia="0.001 0.001 0.001"/>
        <geom name="front_left_wheel" class="wheel"/>
        <site name="front_left_contact"/>
      </body>
      <body name="front_right_unsprung" pos="1.2 -0.78 0">
        <joint name="front_right_suspension" class="suspension" stiffness="25000" damping="2000"/>
        <inertial pos="0 0 0" mass="40" diaginertia="0.001 0.001 0.001"/>
        <geom name="front_right_wheel" class="wheel"/>
        <site name="front_right_contact"/>
      </body>
      <body name="rear_left_unsprung" pos="-1.5 0.78 0">
        <joint name="rear_left_suspension" class="suspension" stiffness="22000" damping="1800"/>
        <inertial pos="0 0 0" mass="40" diaginertia="0.001 0.001 0.001"/>
        <geom name="rear_left_wheel" class="wheel"/>
        <site name="rear_left_contact"/>
      </body>
      <body name="rear_right_unsprung" pos="-1.5 -0.78 0">
        <joint name="rear_right_suspension" class="suspension" stiffness="22000" damping="1800"/>
        <inertial pos="0 0 0" mass="40" diaginertia="0.001 0.001 0.001"/>
        <geom name="rear_right_wheel" class="wheel"/>
        <site name="rear_right_contact"/>
      </body>
    </body>
  </worldbody>

  <tendon>
    <!-- anti-roll bars: force -k (q_left - q_right) on the left, the opposite on the right -->
    <fixed name="front_anti_roll_bar" stiffness="10000" springlength="0 0">
      <joint joint="front_left_suspension" coef="1"/>
      <joint joint="front_right_suspension" coef="-1"/>
    </fixed>
    <fixed name="rear_anti_roll_bar" stiffness="5000" springlength="0 0">
      <joint joint="rear_left_suspension" coef="1"/>
      <joint joint="rear_right_suspension" coef="-1"/>
    </fixed>
  </tendon>

  <actuator>
    <!-- force = ctrl - kt*length - ct*velocity; biasprm = [0, -kt (N/m), -ct (N.s/m)] -->
    <general name="tire_front_left" class="tire" site="front_left_contact" refsite="road"
             biasprm="0 -200000 -100"/>
    <general name="tire_front_right" class="tire" site="front_right_contact" refsite="road"
             biasprm="0 -200000 -100"/>
    <general name="tire_rear_left" class="tire" site="rear_left_contact" refsite="road"
             biasprm="0 -200000 -100"/>
    <general name="tire_rear_right" class="tire" site="rear_right_contact" refsite="road"
             biasprm="0 -200000 -100"/>
  </actuator>

  <sensor>
    <framepos name="cg_pos" objtype="site" objname="cg"/>
    <framelinvel name="cg_vel" objtype="site" objname="cg"/>
    <jointpos name="pitch_angle" joint="pitch"/>
    <jointvel name="pitch_rate" joint="pitch"/>
    <jointpos name="roll_angle" joint="roll"/>
    <jointvel name="roll_rate" joint="roll"/>
    <framelinvel name="seat_vel" objtype="site" objname="seat"/>
    <jointpos name="front_left_travel" joint="front_left_suspension"/>
    <jointpos name="front_right_travel" joint="front_right_suspension"/>
    <jointpos name="rear_left_travel" joint="rear_left_suspension"/>
    <jointpos name="rear_right_travel" joint="rear_right_suspension"/>
    <framepos name="front_left_wheel_pos" objtype="site" objname="front_left_contact"/>
    <framepos name="front_right_wheel_pos" objtype="site" objname="front_right_contact"/>
    <framepos name="rear_left_wheel_pos" objtype="site" objname="rear_left_contact"/>
    <framepos name="rear_right_wheel_pos" objtype="site" objname="rear_right_contact"/>
    <actuatorfrc name="tire_front_left_force" actuator="tire_front_left"/>
    <actuatorfrc name="tire_front_right_force" actuator="tire_front_right"/>
    <actuatorfrc name="tire_rear_left_force" actuator="tire_rear_left"/>
    <actuatorfrc name="tire_rear_right_force" actuator="tire_rear_right"/>
  </sensor>
</mujoco>
