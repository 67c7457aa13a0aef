<!-- Planar walker for dmc-walker-walk, written for seer from the figures of the DeepMind Control
     Suite's walker (docs/envs/dmc.md). Lengths in metres, angles in degrees. Robot geoms are in
     visual group 1 and the floor in group 0, so a renderer can hide the robot. -->
<mujoco model="walker">
  <compiler angle="degree"/>
  <option timestep="0.0025"/>

  <!-- Rendering scale: without it the long floor would push the near clip plane metres out. -->
  <statistic extent="2" center="0 0 1"/>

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
  </asset>

  <!-- Geoms collide only with the floor (conaffinity 0); every hinge is limited and damped. -->
  <default>
    <joint damping="0.1" armature="0.01" limited="true" solimplimit="0 0.99 0.01"/>
    <geom contype="1" conaffinity="0" friction="0.7 0.1 0.1"/>
    <default class="walker">
      <joint type="hinge" axis="0 -1 0"/>
      <geom type="capsule" material="robot" group="1"/>
    </default>
    <motor ctrllimited="true" ctrlrange="-1 1"/>
  </default>

  <worldbody>
    <geom name="floor" type="plane" pos="248 0 0" size="250 0.8 0.2" conaffinity="1"
          material="floor" group="0"/>
    <body name="torso" pos="0 0 1.3" childclass="walker">
      <light name="light" pos="0 0 2" dir="0 0 -1" mode="trackcom" diffuse="0.6 0.6 0.6"/>
      <camera name="side" pos="0 -3 0" xyaxes="1 0 0 0 0.17 0.985" mode="trackcom"/>
      <camera name="back" pos="-2.2 -1.3 0.3" xyaxes="0.5 -0.866 0 0.1 0.06 1" mode="trackcom"/>
      <!-- The planar root: unlimited, undamped, no armature. -->
      <joint name="rootz" type="slide" axis="0 0 1" limited="false" damping="0" armature="0"/>
      <joint name="rootx" type="slide" axis="1 0 0" limited="false" damping="0" armature="0"/>
      <joint name="rooty" type="hinge" axis="0 1 0" limited="false" damping="0" armature="0"/>
      <geom name="torso" size="0.07 0.3"/>

      <body name="right_thigh" pos="0 -0.05 -0.3">
        <joint name="right_hip" range="-20 100"/>
        <geom name="right_thigh" pos="0 0 -0.225" size="0.05 0.225"/>
        <body name="right_leg" pos="0 0 -0.7">
          <joint name="right_knee" pos="0 0 0.25" range="-150 0"/>
          <geom name="right_leg" size="0.04 0.25"/>
          <body name="right_foot" pos="0.06 0 -0.25">
            <joint name="right_ankle" pos="-0.06 0 0" range="-45 45"/>
            <geom name="right_foot" zaxis="1 0 0" size="0.05 0.1"/>
          </body>
        </body>
      </body>

      <body name="left_thigh" pos="0 0.05 -0.3">
        <joint name="left_hip" range="-20 100"/>
        <geom name="left_thigh" pos="0 0 -0.225" size="0.05 0.225"/>
        <body name="left_leg" pos="0 0 -0.7">
          <joint name="left_knee" pos="0 0 0.25" range="-150 0"/>
          <geom name="left_leg" size="0.04 0.25"/>
          <body name="left_foot" pos="0.06 0 -0.25">
            <joint name="left_ankle" pos="-0.06 0 0" range="-45 45"/>
            <geom name="left_foot" zaxis="1 0 0" size="0.05 0.1"/>
          </body>
        </body>
      </body>
    </body>
  </worldbody>

  <actuator>
    <motor name="right_hip" joint="right_hip" gear="100"/>
    <motor name="right_knee" joint="right_knee" gear="50"/>
    <motor name="right_ankle" joint="right_ankle" gear="20"/>
    <motor name="left_hip" joint="left_hip" gear="100"/>
    <motor name="left_knee" joint="left_knee" gear="50"/>
    <motor name="left_ankle" joint="left_ankle" gear="20"/>
  </actuator>

  <sensor>
    <subtreelinvel name="torso_subtreelinvel" body="torso"/>
  </sensor>
</mujoco>
