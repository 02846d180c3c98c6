<!--
  Six-actuator kneeless biped of "Design and adaptive balance control of a biped robot with fewer
  actuators for slope walking" (Section 2). The robot only: the floor lives in scene.xml.

  Overall dimensions (Section 2.3): height 290 mm, width 270 mm, mass 4.12 kg, feet 160 mm long.

  Geometry (the paper gives totals only; these values make a kneeless, parallel-legged robot able to
  unload a foot with less than 30 degrees of sway):
    hip axes 0.24 m above the sole; hip structure 0.05 m above the hip axes (top at 0.29 m)
    leg, hip axis to ankle axis, L = 0.20 m; ankle axis 0.04 m above the sole
    hip spacing 2 l_B = 0.14 m; ankle spacing 2 x_f = 0.14 m (a parallelogram in double support)
    feet 0.16 x 0.13 m, 10 mm apart: 0.14 + 0.13 = 0.27 m overall width

  Mass split (sums to 4.12 kg). The hip structure carries the two hip motors with their 111:1
  gearheads, the differential and the timing belts, so it holds more than half the mass; each leg
  carries its ankle-pitch motor at mid-leg (Section 2.3), each foot its ankle-roll motor:
    torso (hip structure) 2.22 kg, CoM 0.02 m above the hip axis
    leg                   0.60 kg each, CoM 0.08 m above the ankle (0.12 m below the hip)
    foot                  0.35 kg each, CoM 0.016 m above the sole
  Inertias are those of solid boxes of the bodies' outer dimensions.

  Joints. Hip: roll (x, the U-shaped base of Fig. 2) then pitch (y, the side bevel gear of Fig. 1);
  ankle: pitch (y, motor in the leg) then roll (x, motor in the foot). Positive angles follow the
  right-hand rule about the body axes (x forward, y left, z up): positive pitch moves the foot
  backward under the leg / puts the toe down; positive roll moves the foot to the left / raises the
  foot's left edge.

  Hip couplings (Section 2.2), each driven by one actuator on a fixed tendon:
    differential   hip_pitch_L = -hip_pitch_R         (tendon hip_differential = -hip_pitch_L)
    parallel sway  hip_roll_L  =  hip_roll_R          (tendon hip_sway = hip_roll_L)
  The tendon coefficients are +-0.5, so a tendon's length is the motor-axis angle and its force the
  motor-axis torque.

  Motors: maxon RE25 (24 V winding 118752) with 111:1 (hip), 28:1 (ankle pitch) and 66:1 (ankle roll)
  gearheads, on voltage-mode drivers with a current limit (the default drive of
  biped_slope_env/model/motor.py, which derives every number below from the RE25 data sheet: k_t 23.5
  mNm/A, R 2.32 ohm, J_rotor 10.7 gcm^2, T_cont 28.8 mNm, I_0 31.9 mA at 9660 rpm; gearhead efficiency
  eta 0.70 for 3 stages, 0.75 for 2 stages; peak current 2 x continuous; supply 24 V). Each actuator is
  the data sheet's torque-speed envelope, tau = clip(G u - b omega, +-tau_peak), u in [-1, 1] the
  normalised terminal voltage: a <general> actuator of gear 1 (its force is the joint-side torque in N m),
  gain G, an affine velocity bias -b, and forcerange +-tau_peak, which MuJoCo applies after the bias:
    axis          G = eta N k_t V/R   b = eta N^2 (k_t^2/R + k_t I_0/w_0)   tau_peak   armature (J N^2)
    hip (motor)   18.889 N m          2.0594 N m s/rad                      4.4755     0.013183 kg m^2
    ankle pitch    5.1052             0.14040                               1.2096     0.00083888
    ankle roll    11.231              0.72809                               2.6611     0.0046609
  The joints carry no damping of their own: the back-EMF damping is the actuators' bias. A hip motor's
  armature acts on its motor axis, which moves both coupled joints, so each of the two joints carries
  half of it. The env's drive="current" and supply_voltage arguments rewrite these actuators at
  construction (motor.Drive).

  Sensors as on the robot (Section 4.1): the six motor encoders (angle and velocity), eight load cells
  (the normal force under each sole corner: a touch sensor over a contact pad), and an IMU on the hip
  structure (gyro, accelerometer, orientation) for learned policies.
-->
<mujoco model="biped">
  <compiler angle="radian" autolimits="true"/>

  <option timestep="0.001" integrator="implicitfast" solver="Newton" cone="pyramidal"
          iterations="50" ls_iterations="20"/>

  <default>
    <default class="biped">
      <geom contype="0" conaffinity="0" group="2" rgba="0.75 0.75 0.78 1"/>
      <joint limited="true"/>
      <equality solref="0.004 1"/>
      <default class="hip">
        <joint armature="0.006591735" range="-0.6 0.6"/>
      </default>
      <default class="ankle_pitch">
        <joint armature="0.00083888" range="-0.8 0.8"/>
        <general ctrlrange="-1 1" gainprm="5.1051724" biastype="affine" biasprm="0 0 -0.14040255"
                 forcerange="-1.2096 1.2096"/>
      </default>
      <default class="ankle_roll">
        <joint armature="0.00466092" range="-0.8 0.8"/>
        <general ctrlrange="-1 1" gainprm="11.231379" biastype="affine" biasprm="0 0 -0.72808753"
                 forcerange="-2.66112 2.66112"/>
      </default>
      <default class="hip_motor">
        <general ctrlrange="-1 1" gainprm="18.889138" biastype="affine" biasprm="0 0 -2.0594046"
                 forcerange="-4.47552 4.47552"/>
      </default>
      <default class="visual">
        <geom contype="0" conaffinity="0" group="2"/>
      </default>
      <default class="collision">
        <!-- Collides with the floor only (the floor has conaffinity 1); used to detect falls. -->
        <geom contype="1" conaffinity="0" group="3" rgba="0.8 0.3 0.3 0.4"/>
      </default>
      <default class="pad">
        <!-- One contact pad per sole corner: the only geoms meant to touch the floor. -->
        <geom type="sphere" size="0.005" contype="1" conaffinity="0" group="3" condim="3"
              friction="0.9 0.005 0.0001" solref="0.004 1" rgba="0.2 0.2 0.2 1"/>
      </default>
      <default class="load_cell">
        <site type="sphere" size="0.008" group="4" rgba="0.9 0.6 0.1 0.5"/>
      </default>
    </default>
  </default>

  <worldbody>
    <body name="torso" pos="0 0 0.24" childclass="biped">
      <freejoint name="root"/>
      <inertial pos="0 0 0.02" mass="2.22" diaginertia="0.00858 0.00185 0.00807"/>
      <geom name="torso_visual" class="visual" type="box" size="0.03 0.1 0.035" pos="0 0 0.015"
            rgba="0.25 0.35 0.55 1"/>
      <geom name="torso_collision" class="collision" type="box" size="0.03 0.1 0.035"
            pos="0 0 0.015"/>
      <site name="imu" pos="0 0 0.02" size="0.01" group="4"/>

      <body name="leg_L" pos="0 0.07 0">
        <inertial pos="0 0 -0.12" mass="0.6" diaginertia="0.00208 0.00208 0.000125"/>
        <joint name="hip_roll_L" class="hip" axis="1 0 0"/>
        <joint name="hip_pitch_L" class="hip" axis="0 1 0"/>
        <geom name="leg_L_visual" class="visual" type="capsule" fromto="0 0 0 0 0 -0.2"
              size="0.015"/>
        <geom name="ankle_motor_L" class="visual" type="cylinder" fromto="0 -0.02 -0.11 0 0.02 -0.11"
              size="0.0125" rgba="0.3 0.3 0.3 1"/>
        <geom name="leg_L_collision" class="collision" type="capsule" fromto="0 0 -0.02 0 0 -0.175"
              size="0.015"/>
        <body name="foot_L" pos="0 0 -0.2">
          <inertial pos="0 0 -0.024" mass="0.35" diaginertia="0.000505 0.000758 0.00124"/>
          <joint name="ankle_pitch_L" class="ankle_pitch" axis="0 1 0"/>
          <joint name="ankle_roll_L" class="ankle_roll" axis="1 0 0"/>
          <geom name="foot_L_visual" class="visual" type="box" size="0.08 0.065 0.01"
                pos="0 0 -0.024" rgba="0.25 0.35 0.55 1"/>
          <site name="sole_L" pos="0 0 -0.04" size="0.005" group="4"/>
          <geom name="pad_L_front_outer" class="pad" pos="0.075 0.06 -0.035"/>
          <geom name="pad_L_front_inner" class="pad" pos="0.075 -0.06 -0.035"/>
          <geom name="pad_L_rear_outer" class="pad" pos="-0.075 0.06 -0.035"/>
          <geom name="pad_L_rear_inner" class="pad" pos="-0.075 -0.06 -0.035"/>
          <site name="load_L_front_outer" class="load_cell" pos="0.075 0.06 -0.035"/>
          <site name="load_L_front_inner" class="load_cell" pos="0.075 -0.06 -0.035"/>
          <site name="load_L_rear_outer" class="load_cell" pos="-0.075 0.06 -0.035"/>
          <site name="load_L_rear_inner" class="load_cell" pos="-0.075 -0.06 -0.035"/>
        </body>
      </body>

      <body name="leg_R" pos="0 -0.07 0">
        <inertial pos="0 0 -0.12" mass="0.6" diaginertia="0.00208 0.00208 0.000125"/>
        <joint name="hip_roll_R" class="hip" axis="1 0 0"/>
        <joint name="hip_pitch_R" class="hip" axis="0 1 0"/>
        <geom name="leg_R_visual" class="visual" type="capsule" fromto="0 0 0 0 0 -0.2"
              size="0.015"/>
        <geom name="ankle_motor_R" class="visual" type="cylinder" fromto="0 -0.02 -0.11 0 0.02 -0.11"
              size="0.0125" rgba="0.3 0.3 0.3 1"/>
        <geom name="leg_R_collision" class="collision" type="capsule" fromto="0 0 -0.02 0 0 -0.175"
              size="0.015"/>
        <body name="foot_R" pos="0 0 -0.2">
          <inertial pos="0 0 -0.024" mass="0.35" diaginertia="0.000505 0.000758 0.00124"/>
          <joint name="ankle_pitch_R" class="ankle_pitch" axis="0 1 0"/>
          <joint name="ankle_roll_R" class="ankle_roll" axis="1 0 0"/>
          <geom name="foot_R_visual" class="visual" type="box" size="0.08 0.065 0.01"
                pos="0 0 -0.024" rgba="0.25 0.35 0.55 1"/>
          <site name="sole_R" pos="0 0 -0.04" size="0.005" group="4"/>
          <geom name="pad_R_front_outer" class="pad" pos="0.075 -0.06 -0.035"/>
          <geom name="pad_R_front_inner" class="pad" pos="0.075 0.06 -0.035"/>
          <geom name="pad_R_rear_outer" class="pad" pos="-0.075 -0.06 -0.035"/>
          <geom name="pad_R_rear_inner" class="pad" pos="-0.075 0.06 -0.035"/>
          <site name="load_R_front_outer" class="load_cell" pos="0.075 -0.06 -0.035"/>
          <site name="load_R_front_inner" class="load_cell" pos="0.075 0.06 -0.035"/>
          <site name="load_R_rear_outer" class="load_cell" pos="-0.075 -0.06 -0.035"/>
          <site name="load_R_rear_inner" class="load_cell" pos="-0.075 0.06 -0.035"/>
        </body>
      </body>
    </body>
  </worldbody>

  <tendon>
    <fixed name="hip_differential" class="biped">
      <joint joint="hip_pitch_L" coef="-0.5"/>
      <joint joint="hip_pitch_R" coef="0.5"/>
    </fixed>
    <fixed name="hip_sway" class="biped">
      <joint joint="hip_roll_L" coef="0.5"/>
      <joint joint="hip_roll_R" coef="0.5"/>
    </fixed>
  </tendon>

  <equality>
    <joint name="differential" class="biped" joint1="hip_pitch_L" joint2="hip_pitch_R"
           polycoef="0 -1 0 0 0"/>
    <joint name="parallel_sway" class="biped" joint1="hip_roll_L" joint2="hip_roll_R"
           polycoef="0 1 0 0 0"/>
  </equality>

  <actuator>
    <general name="hip_differential" class="hip_motor" tendon="hip_differential"/>
    <general name="hip_sway" class="hip_motor" tendon="hip_sway"/>
    <general name="ankle_pitch_L" class="ankle_pitch" joint="ankle_pitch_L"/>
    <general name="ankle_roll_L" class="ankle_roll" joint="ankle_roll_L"/>
    <general name="ankle_pitch_R" class="ankle_pitch" joint="ankle_pitch_R"/>
    <general name="ankle_roll_R" class="ankle_roll" joint="ankle_roll_R"/>
  </actuator>

  <sensor>
    <!-- Encoders read the motor axes (joint side of the gears): the two hip tendons and the ankles. -->
    <tendonpos name="enc_hip_differential" tendon="hip_differential"/>
    <tendonpos name="enc_hip_sway" tendon="hip_sway"/>
    <jointpos name="enc_ankle_pitch_L" joint="ankle_pitch_L"/>
    <jointpos name="enc_ankle_roll_L" joint="ankle_roll_L"/>
    <jointpos name="enc_ankle_pitch_R" joint="ankle_pitch_R"/>
    <jointpos name="enc_ankle_roll_R" joint="ankle_roll_R"/>
    <tendonvel name="encvel_hip_differential" tendon="hip_differential"/>
    <tendonvel name="encvel_hip_sway" tendon="hip_sway"/>
    <jointvel name="encvel_ankle_pitch_L" joint="ankle_pitch_L"/>
    <jointvel name="encvel_ankle_roll_L" joint="ankle_roll_L"/>
    <jointvel name="encvel_ankle_pitch_R" joint="ankle_pitch_R"/>
    <jointvel name="encvel_ankle_roll_R" joint="ankle_roll_R"/>
    <touch name="load_L_front_outer" site="load_L_front_outer"/>
    <touch name="load_L_front_inner" site="load_L_front_inner"/>
    <touch name="load_L_rear_outer" site="load_L_rear_outer"/>
    <touch name="load_L_rear_inner" site="load_L_rear_inner"/>
    <touch name="load_R_front_outer" site="load_R_front_outer"/>
    <touch name="load_R_front_inner" site="load_R_front_inner"/>
    <touch name="load_R_rear_outer" site="load_R_rear_outer"/>
    <touch name="load_R_rear_inner" site="load_R_rear_inner"/>
    <gyro name="imu_gyro" site="imu"/>
    <accelerometer name="imu_accel" site="imu"/>
    <framequat name="imu_quat" objtype="site" objname="imu"/>
    <!-- Not part of the observation: how many contacts the parts that must never touch the floor
         have (a fall). -->
    <contact name="contact_torso" geom1="torso_collision" data="found"/>
    <contact name="contact_leg_L" geom1="leg_L_collision" data="found"/>
    <contact name="contact_leg_R" geom1="leg_R_collision" data="found"/>
  </sensor>

  <keyframe>
    <!-- Standing in double support on flat ground, legs vertical, pads just touching. -->
    <key name="home" qpos="0 0 0.24 1 0 0 0  0 0 0 0  0 0 0 0"/>
  </keyframe>
</mujoco>
