<!-- Quadruped for dmc-quadruped-walk, written for seer from the figures of the DeepMind Control
     Suite's quadruped as its walk task uses it: floor 10 x 10 m, no walls, ball, target, terrain
     or rangefinders (docs/envs/dmc.md). Lengths in metres, angles in degrees. Robot geoms are in
     visual group 1 and the floor in group 0, so a renderer can hide the robot. -->
<mujoco model="quadruped">
  <compiler angle="degree"/>
  <option timestep="0.005"/>

  <!-- Rendering scale: without it the long floor would push the near clip plane metres out. -->
  <statistic extent="2" center="0 0 0.5"/>

  <visual>
    <quality shadowsize="1024" offsamples="0"/>
    <headlight ambient="0.4 0.4 0.4" diffuse="0.8 0.8 0.8" specular="0.1 0.1 0.1"/>
  </visual>

  <asset>
    <texture name="sky" type="skybox" builtin="gradient" rgb1="0.4 0.6 0.8" rgb2="0 0 0"
             width="256" height="256"/>
    <texture name="checker" type="2d" builtin="checker" rgb1="0.2 0.3 0.4" rgb2="0.1 0.2 0.3"
             width="300" height="300" mark="edge" markrgb="0.2 0.3 0.4"/>
    <material name="floor" texture="checker" texrepeat="1 1" texuniform="true" reflectance="0.2"/>
    <material name="robot" rgba="0.7 0.5 0.3 1"/>
    <material name="eye" rgba="0.1 0.1 0.1 1"/>
  </asset>

  <!-- Soft contacts everywhere; limbs are frictionless (condim 1) capsules of density 500 on
       heavily damped, limited hinges; the toes grip. -->
  <default>
    <geom solimp="0.9 0.99 0.003" solref="0.01 1"/>
    <default class="body">
      <geom type="capsule" size="0.08" condim="1" density="500" material="robot" group="1"/>
      <joint type="hinge" damping="30" armature="0.01" limited="true"
             solimplimit="0 0.99 0.01"/>
      <default class="toe">
        <geom type="sphere" size="0.08" friction="1.5"/>
        <site type="sphere" size="0.084" group="4"/>
      </default>
    </default>
    <!-- The couplings are stiff tendon equalities. -->
    <equality solref="0.005 0.5" solimp="0.95 0.99 0.01"/>
    <!-- A position servo (kp 1000) on a first-order low-passed command (time constant 0.1 s). -->
    <general ctrllimited="true" gainprm="1000" biastype="affine" biasprm="0 -1000 0"
             dyntype="filter" dynprm="0.1"/>
  </default>

  <worldbody>
    <geom name="floor" type="plane" size="10 10 0.5" material="floor" group="0"/>
    <body name="torso" pos="0 0 0.57" childclass="body">
      <light name="light" pos="0 0 2.5" dir="0 0 -1" mode="trackcom" diffuse="0.6 0.6 0.6"/>
      <camera name="side" pos="0 -4 1" xyaxes="1 0 0 0 0.342 0.94" mode="trackcom"/>
      <camera name="back" pos="-3 -1.73 1.2" xyaxes="0.5 -0.866 0 0.296 0.171 0.94"
              mode="trackcom"/>
      <freejoint name="root"/>
      <geom name="torso" type="ellipsoid" size="0.3 0.27 0.2" density="1000"/>
      <geom name="eye_left" type="cylinder" size="0.05" fromto="0.1 0.07 0.12 0.31 0.07 0.08"
            mass="0" contype="0" conaffinity="0" material="eye"/>
      <geom name="eye_right" type="cylinder" size="0.05" fromto="0.1 -0.07 0.12 0.31 -0.07 0.08"
            mass="0" contype="0" conaffinity="0" material="eye"/>
      <site name="torso" size="0.05" group="4"/>

      <!-- Leg front left: hip, knee, ankle, toe. -->
      <body name="hip_front_left" pos="0.2 0.2 0" euler="0 0 45">
        <joint name="yaw_front_left" axis="0 0 1" range="-50 50"/>
        <joint name="pitch_front_left" axis="0 1 0" range="-20 60"/>
        <geom name="thigh_front_left" fromto="0 0 0 0.3 0 0.11"/>
        <body name="knee_front_left" pos="0.3 0 0.11">
          <joint name="knee_front_left" axis="0 1 0" range="-60 50"/>
          <geom name="shin_front_left" size="0.065" fromto="0 0 0 0.25 0 -0.25"/>
          <body name="ankle_front_left" pos="0.25 0 -0.25">
            <joint name="ankle_front_left" axis="0 1 0" range="-45 55"/>
            <geom name="foot_front_left" size="0.055" fromto="0 0 0 0 0 -0.25"/>
            <body name="toe_front_left" pos="0 0 -0.3" childclass="toe">
              <geom name="toe_front_left"/>
              <site name="toe_front_left"/>
            </body>
          </body>
        </body>
      </body>

      <!-- Leg front right: hip, knee, ankle, toe. -->
      <body name="hip_front_right" pos="0.2 -0.2 0" euler="0 0 -45">
        <joint name="yaw_front_right" axis="0 0 1" range="-50 50"/>
        <joint name="pitch_front_right" axis="0 1 0" range="-20 60"/>
        <geom name="thigh_front_right" fromto="0 0 0 0.3 0 0.11"/>
        <body name="knee_front_right" pos="0.3 0 0.11">
          <joint name="knee_front_right" axis="0 1 0" range="-60 50"/>
          <geom name="shin_front_right" size="0.065" fromto="0 0 0 0.25 0 -0.25"/>
          <body name="ankle_front_right" pos="0.25 0 -0.25">
            <joint name="ankle_front_right" axis="0 1 0" range="-45 55"/>
            <geom name="foot_front_right" size="0.055" fromto="0 0 0 0 0 -0.25"/>
            <body name="toe_front_right" pos="0 0 -0.3" childclass="toe">
              <geom name="toe_front_right"/>
              <site name="toe_front_right"/>
            </body>
          </body>
        </body>
      </body>

      <!-- Leg back right: hip, knee, ankle, toe. -->
      <body name="hip_back_right" pos="-0.2 -0.2 0" euler="0 0 -135">
        <joint name="yaw_back_right" axis="0 0 1" range="-50 50"/>
        <joint name="pitch_back_right" axis="0 1 0" range="-20 60"/>
        <geom name="thigh_back_right" fromto="0 0 0 0.3 0 0.11"/>
        <body name="knee_back_right" pos="0.3 0 0.11">
          <joint name="knee_back_right" axis="0 1 0" range="-60 50"/>
          <geom name="shin_back_right" size="0.065" fromto="0 0 0 0.25 0 -0.25"/>
          <body name="ankle_back_right" pos="0.25 0 -0.25">
            <joint name="ankle_back_right" axis="0 1 0" range="-45 55"/>
            <geom name="foot_back_right" size="0.055" fromto="0 0 0 0 0 -0.25"/>
            <body name="toe_back_right" pos="0 0 -0.3" childclass="toe">
              <geom name="toe_back_right"/>
              <site name="toe_back_right"/>
            </body>
          </body>
        </body>
      </body>

      <!-- Leg back left: hip, knee, ankle, toe. -->
      <body name="hip_back_left" pos="-0.2 0.2 0" euler="0 0 135">
        <joint name="yaw_back_left" axis="0 0 1" range="-50 50"/>
        <joint name="pitch_back_left" axis="0 1 0" range="-20 60"/>
        <geom name="thigh_back_left" fromto="0 0 0 0.3 0 0.11"/>
        <body name="knee_back_left" pos="0.3 0 0.11">
          <joint name="knee_back_left" axis="0 1 0" range="-60 50"/>
          <geom name="shin_back_left" size="0.065" fromto="0 0 0 0.25 0 -0.25"/>
          <body name="ankle_back_left" pos="0.25 0 -0.25">
            <joint name="ankle_back_left" axis="0 1 0" range="-45 55"/>
            <geom name="foot_back_left" size="0.055" fromto="0 0 0 0 0 -0.25"/>
            <body name="toe_back_left" pos="0 0 -0.3" childclass="toe">
              <geom name="toe_back_left"/>
              <site name="toe_back_left"/>
            </body>
          </body>
        </body>
      </body>
    </body>
  </worldbody>

  <!-- Per leg: the coupling (held at zero), the extension and the lift of the leg. -->
  <tendon>
    <fixed name="coupling_front_left">
      <joint joint="pitch_front_left" coef="0.333"/>
      <joint joint="knee_front_left" coef="0.333"/>
      <joint joint="ankle_front_left" coef="0.333"/>
    </fixed>
    <fixed name="extend_front_left">
      <joint joint="pitch_front_left" coef="0.25"/>
      <joint joint="knee_front_left" coef="-0.5"/>
      <joint joint="ankle_front_left" coef="0.25"/>
    </fixed>
    <fixed name="lift_front_left">
      <joint joint="pitch_front_left" coef="0.5"/>
      <joint joint="ankle_front_left" coef="-0.5"/>
    </fixed>
    <fixed name="coupling_front_right">
      <joint joint="pitch_front_right" coef="0.333"/>
      <joint joint="knee_front_right" coef="0.333"/>
      <joint joint="ankle_front_right" coef="0.333"/>
    </fixed>
    <fixed name="extend_front_right">
      <joint joint="pitch_front_right" coef="0.25"/>
      <joint joint="knee_front_right" coef="-0.5"/>
      <joint joint="ankle_front_right" coef="0.25"/>
    </fixed>
    <fixed name="lift_front_right">
      <joint joint="pitch_front_right" coef="0.5"/>
      <joint joint="ankle_front_right" coef="-0.5"/>
    </fixed>
    <fixed name="coupling_back_right">
      <joint joint="pitch_back_right" coef="0.333"/>
      <joint joint="knee_back_right" coef="0.333"/>
      <joint joint="ankle_back_right" coef="0.333"/>
    </fixed>
    <fixed name="extend_back_right">
      <joint joint="pitch_back_right" coef="0.25"/>
      <joint joint="knee_back_right" coef="-0.5"/>
      <joint joint="ankle_back_right" coef="0.25"/>
    </fixed>
    <fixed name="lift_back_right">
      <joint joint="pitch_back_right" coef="0.5"/>
      <joint joint="ankle_back_right" coef="-0.5"/>
    </fixed>
    <fixed name="coupling_back_left">
      <joint joint="pitch_back_left" coef="0.333"/>
      <joint joint="knee_back_left" coef="0.333"/>
      <joint joint="ankle_back_left" coef="0.333"/>
    </fixed>
    <fixed name="extend_back_left">
      <joint joint="pitch_back_left" coef="0.25"/>
      <joint joint="knee_back_left" coef="-0.5"/>
      <joint joint="ankle_back_left" coef="0.25"/>
    </fixed>
    <fixed name="lift_back_left">
      <joint joint="pitch_back_left" coef="0.5"/>
      <joint joint="ankle_back_left" coef="-0.5"/>
    </fixed>
  </tendon>

  <equality>
    <tendon name="coupling_front_left" tendon1="coupling_front_left"/>
    <tendon name="coupling_front_right" tendon1="coupling_front_right"/>
    <tendon name="coupling_back_right" tendon1="coupling_back_right"/>
    <tendon name="coupling_back_left" tendon1="coupling_back_left"/>
  </equality>

  <actuator>
    <general name="yaw_front_left" joint="yaw_front_left" ctrlrange="-1 1"/>
    <general name="lift_front_left" tendon="lift_front_left" ctrlrange="-1 1.1"/>
    <general name="extend_front_left" tendon="extend_front_left" ctrlrange="-0.8 0.8"/>
    <general name="yaw_front_right" joint="yaw_front_right" ctrlrange="-1 1"/>
    <general name="lift_front_right" tendon="lift_front_right" ctrlrange="-1 1.1"/>
    <general name="extend_front_right" tendon="extend_front_right" ctrlrange="-0.8 0.8"/>
    <general name="yaw_back_right" joint="yaw_back_right" ctrlrange="-1 1"/>
    <general name="lift_back_right" tendon="lift_back_right" ctrlrange="-1 1.1"/>
    <general name="extend_back_right" tendon="extend_back_right" ctrlrange="-0.8 0.8"/>
    <general name="yaw_back_left" joint="yaw_back_left" ctrlrange="-1 1"/>
    <general name="lift_back_left" tendon="lift_back_left" ctrlrange="-1 1.1"/>
    <general name="extend_back_left" tendon="extend_back_left" ctrlrange="-0.8 0.8"/>
  </actuator>

  <!-- 36 values: IMU at the torso site, contact loads at the toes, the centre of mass. -->
  <sensor>
    <accelerometer name="imu_accel" site="torso"/>
    <gyro name="imu_gyro" site="torso"/>
    <velocimeter name="velocimeter" site="torso"/>
    <force name="force_toe_front_left" site="toe_front_left"/>
    <force name="force_toe_front_right" site="toe_front_right"/>
    <force name="force_toe_back_right" site="toe_back_right"/>
    <force name="force_toe_back_left" site="toe_back_left"/>
    <torque name="torque_toe_front_left" site="toe_front_left"/>
    <torque name="torque_toe_front_right" site="toe_front_right"/>
    <torque name="torque_toe_back_right" site="toe_back_right"/>
    <torque name="torque_toe_back_left" site="toe_back_left"/>
    <subtreecom name="center_of_mass" body="torso"/>
  </sensor>
</mujoco>
