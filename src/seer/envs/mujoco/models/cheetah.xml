<!-- Planar cheetah for dmc-cheetah-run, written for seer from the figures of the DeepMind Control
     Suite's cheetah (docs/envs/dmc.md). Lengths in metres, angles in degrees. Robot geoms are in
     visual group 1 and the floor in group 0, so a renderer can hide the robot. -->
<mujoco model="cheetah">
  <compiler angle="degree" settotalmass="14"/>
  <option timestep="0.01"/>

  <!-- Rendering scale: without it the long floor would push the near clip plane metres out. -->
  <statistic extent="2" center="0 0 0.7"/>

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

  <default>
    <!-- Everything below the torso: limited, sprung y hinges and capsule limbs. -->
    <default class="cheetah">
      <joint type="hinge" axis="0 1 0" limited="true" armature="0.1" damping="0.01"
             stiffness="8"/>
      <geom type="capsule" size="0.046" contype="1" conaffinity="1" condim="3"
            friction="0.4 0.1 0.1" material="robot" group="1"/>
    </default>
    <!-- The planar root: free of limits, springs, damping and armature. -->
    <default class="root">
      <joint limited="false" armature="0" damping="0" stiffness="0"/>
    </default>
    <motor ctrllimited="true" ctrlrange="-1 1"/>
  </default>

  <worldbody>
    <geom name="ground" type="plane" pos="98 0 0" size="100 0.8 0.5" material="floor"
          group="0"/>
    <body name="torso" pos="0 0 0.7" childclass="cheetah">
      <light name="light" pos="0 0 2" dir="0 0 -1" mode="trackcom" diffuse="0.6 0.6 0.6"/>
      <camera name="side" pos="0 -3 0" xyaxes="1 0 0 0 0 1" mode="trackcom"/>
      <camera name="back" pos="-2.5 -1.5 0.3" xyaxes="0.5 -0.866 0 0.1 0.06 1" mode="trackcom"/>
      <joint name="rootx" type="slide" axis="1 0 0" class="root"/>
      <joint name="rootz" type="slide" axis="0 0 1" class="root"/>
      <joint name="rooty" type="hinge" axis="0 1 0" class="root"/>
      <geom name="torso" fromto="-0.5 0 0 0.5 0 0"/>
      <geom name="head" pos="0.6 0 0.1" euler="0 50 0" size="0.046 0.15"/>

      <!-- Back leg. -->
      <body name="bthigh" pos="-0.5 0 0">
        <joint name="bthigh" range="-30 60" stiffness="240" damping="6"/>
        <geom name="bthigh" pos="0.1 0 -0.13" euler="0 -218 0" size="0.046 0.145"/>
        <body name="bshin" pos="0.16 0 -0.25">
          <joint name="bshin" range="-50 50" stiffness="180" damping="4.5"/>
          <geom name="bshin" pos="-0.14 0 -0.07" euler="0 -116 0" size="0.046 0.15"/>
          <body name="bfoot" pos="-0.28 0 -0.14">
            <joint name="bfoot" range="-230 50" stiffness="120" damping="3"/>
            <geom name="bfoot" pos="0.03 0 -0.097" euler="0 -15 0" size="0.046 0.094"/>
          </body>
        </body>
      </body>

      <!-- Front leg. -->
      <body name="fthigh" pos="0.5 0 0">
        <joint name="fthigh" range="-57 0.4" stiffness="180" damping="4.5"/>
        <geom name="fthigh" pos="-0.07 0 -0.12" euler="0 30 0" size="0.046 0.133"/>
        <body name="fshin" pos="-0.14 0 -0.24">
          <joint name="fshin" range="-70 50" stiffness="120" damping="3"/>
          <geom name="fshin" pos="0.065 0 -0.09" euler="0 -34 0" size="0.046 0.106"/>
          <body name="ffoot" pos="0.13 0 -0.18">
            <joint name="ffoot" range="-28 28" stiffness="60" damping="1.5"/>
            <geom name="ffoot" pos="0.045 0 -0.07" euler="0 -34 0" size="0.046 0.07"/>
          </body>
        </body>
      </body>
    </body>
  </worldbody>

  <actuator>
    <motor name="bthigh" joint="bthigh" gear="120"/>
    <motor name="bshin" joint="bshin" gear="90"/>
    <motor name="bfoot" joint="bfoot" gear="60"/>
    <motor name="fthigh" joint="fthigh" gear="90"/>
    <motor name="fshin" joint="fshin" gear="60"/>
    <motor name="ffoot" joint="ffoot" gear="30"/>
  </actuator>

  <sensor>
    <subtreelinvel name="torso_subtreelinvel" body="torso"/>
  </sensor>
</mujoco>
