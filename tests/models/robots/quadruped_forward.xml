<!--
  A test quadruped for the robot-leg binding (written for legval): no abduction joint, the knee
  bends the other way (foot behind the knee), a massive body fixed between hip and knee, a capsule
  sole found from the calf body's name, an asymmetric position actuator at the hip and a motor at
  the knee.
-->
<mujoco model="quadruped_forward">
  <compiler angle="radian" autolimits="true"/>
  <worldbody>
    <geom name="ground" type="plane" size="0 0 0.1"/>
    <body name="torso" pos="0 0 0.5">
      <freejoint/>
      <inertial pos="0 0 0" mass="10" diaginertia="0.1 0.2 0.2"/>
      <geom type="box" size="0.3 0.1 0.05" contype="0" conaffinity="0" mass="0"/>
    <body name="FL_thigh" pos="0.3 0.12 -0.02">
      <inertial pos="-0.01 0.015 -0.08" mass="1.2" diaginertia="0.006 0.006 0.001"/>
      <joint name="FL_hip" axis="0 1 0" range="-2.0 1.0"/>
      <geom class="visual" type="box" size="0.015 0.015 0.1" pos="0 0 -0.1"/>
      <!-- a motor housing fixed to the thigh: part of link 1 -->
      <body name="FL_housing" pos="0 0.03 -0.1">
        <inertial pos="0 0 0" mass="0.4" diaginertia="0.0003 0.0003 0.0003"/>
      </body>
      <body name="FL_calf" pos="0 0 -0.2">
        <inertial pos="0.004 0 -0.1" mass="0.25" diaginertia="0.001 0.001 0.0001"/>
        <joint name="FL_knee" axis="0 1 0" range="0.2 2.4"/>
        <geom class="visual" type="box" size="0.01 0.01 0.09" pos="0 0 -0.09"/>
        <!-- the foot: a capsule whose far end is the contact; the calf body is named as the foot -->
        <geom name="FL_sole" type="capsule" fromto="0 0 -0.17 0 0 -0.22" size="0.018" mass="0"/>
        <geom name="FL_bumper" type="sphere" pos="0 0 -0.05" size="0.012" mass="0"/>
      </body>
    </body>
    <body name="FR_thigh" pos="0.3 -0.12 -0.02">
      <inertial pos="-0.01 -0.015 -0.08" mass="1.2" diaginertia="0.006 0.006 0.001"/>
      <joint name="FR_hip" axis="0 1 0" range="-2.0 1.0"/>
      <geom class="visual" type="box" size="0.015 0.015 0.1" pos="0 0 -0.1"/>
      <!-- a motor housing fixed to the thigh: part of link 1 -->
      <body name="FR_housing" pos="0 -0.03 -0.1">
        <inertial pos="0 0 0" mass="0.4" diaginertia="0.0003 0.0003 0.0003"/>
      </body>
      <body name="FR_calf" pos="0 0 -0.2">
        <inertial pos="0.004 0 -0.1" mass="0.25" diaginertia="0.001 0.001 0.0001"/>
        <joint name="FR_knee" axis="0 1 0" range="0.2 2.4"/>
        <geom class="visual" type="box" size="0.01 0.01 0.09" pos="0 0 -0.09"/>
        <!-- the foot: a capsule whose far end is the contact; the calf body is named as the foot -->
        <geom name="FR_sole" type="capsule" fromto="0 0 -0.17 0 0 -0.22" size="0.018" mass="0"/>
        <geom name="FR_bumper" type="sphere" pos="0 0 -0.05" size="0.012" mass="0"/>
      </body>
    </body>
    <body name="HL_thigh" pos="-0.3 0.12 -0.02">
      <inertial pos="-0.01 0.015 -0.08" mass="1.2" diaginertia="0.006 0.006 0.001"/>
      <joint name="HL_hip" axis="0 1 0" range="-2.0 1.0"/>
      <geom class="visual" type="box" size="0.015 0.015 0.1" pos="0 0 -0.1"/>
      <!-- a motor housing fixed to the thigh: part of link 1 -->
      <body name="HL_housing" pos="0 0.03 -0.1">
        <inertial pos="0 0 0" mass="0.4" diaginertia="0.0003 0.0003 0.0003"/>
      </body>
      <body name="HL_calf" pos="0 0 -0.2">
        <inertial pos="0.004 0 -0.1" mass="0.25" diaginertia="0.001 0.001 0.0001"/>
        <joint name="HL_knee" axis="0 1 0" range="0.2 2.4"/>
        <geom class="visual" type="box" size="0.01 0.01 0.09" pos="0 0 -0.09"/>
        <!-- the foot: a capsule whose far end is the contact; the calf body is named as the foot -->
        <geom name="HL_sole" type="capsule" fromto="0 0 -0.17 0 0 -0.22" size="0.018" mass="0"/>
        <geom name="HL_bumper" type="sphere" pos="0 0 -0.05" size="0.012" mass="0"/>
      </body>
    </body>
    <body name="HR_thigh" pos="-0.3 -0.12 -0.02">
      <inertial pos="-0.01 -0.015 -0.08" mass="1.2" diaginertia="0.006 0.006 0.001"/>
      <joint name="HR_hip" axis="0 1 0" range="-2.0 1.0"/>
      <geom class="visual" type="box" size="0.015 0.015 0.1" pos="0 0 -0.1"/>
      <!-- a motor housing fixed to the thigh: part of link 1 -->
      <body name="HR_housing" pos="0 -0.03 -0.1">
        <inertial pos="0 0 0" mass="0.4" diaginertia="0.0003 0.0003 0.0003"/>
      </body>
      <body name="HR_calf" pos="0 0 -0.2">
        <inertial pos="0.004 0 -0.1" mass="0.25" diaginertia="0.001 0.001 0.0001"/>
        <joint name="HR_knee" axis="0 1 0" range="0.2 2.4"/>
        <geom class="visual" type="box" size="0.01 0.01 0.09" pos="0 0 -0.09"/>
        <!-- the foot: a capsule whose far end is the contact; the calf body is named as the foot -->
        <geom name="HR_sole" type="capsule" fromto="0 0 -0.17 0 0 -0.22" size="0.018" mass="0"/>
        <geom name="HR_bumper" type="sphere" pos="0 0 -0.05" size="0.012" mass="0"/>
      </body>
    </body>
    </body>
  </worldbody>
  <default><default class="visual"><geom contype="0" conaffinity="0" mass="0"/></default></default>
  <actuator>
    <position name="FL_hip" joint="FL_hip" kp="100" forcerange="-30 25"/>
    <motor name="FL_knee" joint="FL_knee" ctrlrange="-40 40"/>
    <position name="FR_hip" joint="FR_hip" kp="100" forcerange="-30 25"/>
    <motor name="FR_knee" joint="FR_knee" ctrlrange="-40 40"/>
    <position name="HL_hip" joint="HL_hip" kp="100" forcerange="-30 25"/>
    <motor name="HL_knee" joint="HL_knee" ctrlrange="-40 40"/>
    <position name="HR_hip" joint="HR_hip" kp="100" forcerange="-30 25"/>
    <motor name="HR_knee" joint="HR_knee" ctrlrange="-40 40"/>
  </actuator>
</mujoco>
