<!--
  A test quadruped for the robot-leg binding (written for legval): knee axis offset from the thigh's
  line, lateral offsets of the thigh and the knee, a site as the foot, motor actuators (torque =
  ctrl x gear) and a joint actuatorfrcrange that binds; the knee axis is -y (opposite the hip's).
-->
<mujoco model="quadruped_offset">
  <compiler angle="radian" autolimits="true"/>
  <option timestep="0.001"/>
  <default>
    <joint damping="1" frictionloss="0.1"/>
    <geom contype="0" conaffinity="0"/>
    <default class="visual"><geom mass="0"/></default>
  </default>
  <worldbody>
    <geom name="ground" type="plane" size="0 0 0.1" contype="1" conaffinity="1"/>
    <body name="base" pos="0 0 0.4">
      <freejoint/>
      <inertial pos="0.02 0 0.01" mass="8" diaginertia="0.05 0.1 0.12"/>
      <geom class="visual" type="box" size="0.25 0.08 0.05"/>
    <body name="LF_hip" pos="0.25 0.08 0">
      <inertial pos="0.004 0.01 0.002" mass="0.9" diaginertia="0.001 0.001 0.001"/>
      <joint name="LF_abad" axis="1 0 0" range="-0.6 0.6"/>
      <!-- the thigh hangs 0.09 m to the side of the abduction axis -->
      <body name="LF_thigh" pos="0 0.09 0">
        <inertial pos="0.012 0.02 -0.06" mass="1.4" diaginertia="0.008 0.008 0.002"/>
        <joint name="LF_hfe" axis="0 1 0" range="-1.5 3.0"/>
        <geom class="visual" type="capsule" fromto="0 0 0 0.03 0 -0.22" size="0.02"/>
        <!-- knee axis 30 mm in front of the thigh's line, 15 mm further out; its axis is -y -->
        <body name="LF_shank" pos="0.03 0.015 -0.22">
          <inertial pos="-0.01 0.005 -0.09" mass="0.35" diaginertia="0.002 0.002 0.0002"/>
          <joint name="LF_kfe" axis="0 -1 0" range="0.5 2.6" actuatorfrcrange="-30 33"/>
          <geom class="visual" type="capsule" fromto="0 0 0 0 0 -0.23" size="0.012"/>
          <site name="LF_toe" pos="0.005 0 -0.24" size="0.01"/>
        </body>
      </body>
    </body>
    <body name="RF_hip" pos="0.25 -0.08 0">
      <inertial pos="0.004 -0.01 0.002" mass="0.9" diaginertia="0.001 0.001 0.001"/>
      <joint name="RF_abad" axis="1 0 0" range="-0.6 0.6"/>
      <!-- the thigh hangs 0.09 m to the side of the abduction axis -->
      <body name="RF_thigh" pos="0 -0.09 0">
        <inertial pos="0.012 -0.02 -0.06" mass="1.4" diaginertia="0.008 0.008 0.002"/>
        <joint name="RF_hfe" axis="0 1 0" range="-1.5 3.0"/>
        <geom class="visual" type="capsule" fromto="0 0 0 0.03 0 -0.22" size="0.02"/>
        <!-- knee axis 30 mm in front of the thigh's line, 15 mm further out; its axis is -y -->
        <body name="RF_shank" pos="0.03 -0.015 -0.22">
          <inertial pos="-0.01 -0.005 -0.09" mass="0.35" diaginertia="0.002 0.002 0.0002"/>
          <joint name="RF_kfe" axis="0 -1 0" range="0.5 2.6" actuatorfrcrange="-30 33"/>
          <geom class="visual" type="capsule" fromto="0 0 0 0 0 -0.23" size="0.012"/>
          <site name="RF_toe" pos="0.005 0 -0.24" size="0.01"/>
        </body>
      </body>
    </body>
    <body name="LH_hip" pos="-0.25 0.08 0">
      <inertial pos="0.004 0.01 0.002" mass="0.9" diaginertia="0.001 0.001 0.001"/>
      <joint name="LH_abad" axis="1 0 0" range="-0.6 0.6"/>
      <!-- the thigh hangs 0.09 m to the side of the abduction axis -->
      <body name="LH_thigh" pos="0 0.09 0">
        <inertial pos="0.012 0.02 -0.06" mass="1.4" diaginertia="0.008 0.008 0.002"/>
        <joint name="LH_hfe" axis="0 1 0" range="-1.5 3.0"/>
        <geom class="visual" type="capsule" fromto="0 0 0 0.03 0 -0.22" size="0.02"/>
        <!-- knee axis 30 mm in front of the thigh's line, 15 mm further out; its axis is -y -->
        <body name="LH_shank" pos="0.03 0.015 -0.22">
          <inertial pos="-0.01 0.005 -0.09" mass="0.35" diaginertia="0.002 0.002 0.0002"/>
          <joint name="LH_kfe" axis="0 -1 0" range="0.5 2.6" actuatorfrcrange="-30 33"/>
          <geom class="visual" type="capsule" fromto="0 0 0 0 0 -0.23" size="0.012"/>
          <site name="LH_toe" pos="0.005 0 -0.24" size="0.01"/>
        </body>
      </body>
    </body>
    <body name="RH_hip" pos="-0.25 -0.08 0">
      <inertial pos="0.004 -0.01 0.002" mass="0.9" diaginertia="0.001 0.001 0.001"/>
      <joint name="RH_abad" axis="1 0 0" range="-0.6 0.6"/>
      <!-- the thigh hangs 0.09 m to the side of the abduction axis -->
      <body name="RH_thigh" pos="0 -0.09 0">
        <inertial pos="0.012 -0.02 -0.06" mass="1.4" diaginertia="0.008 0.008 0.002"/>
        <joint name="RH_hfe" axis="0 1 0" range="-1.5 3.0"/>
        <geom class="visual" type="capsule" fromto="0 0 0 0.03 0 -0.22" size="0.02"/>
        <!-- knee axis 30 mm in front of the thigh's line, 15 mm further out; its axis is -y -->
        <body name="RH_shank" pos="0.03 -0.015 -0.22">
          <inertial pos="-0.01 -0.005 -0.09" mass="0.35" diaginertia="0.002 0.002 0.0002"/>
          <joint name="RH_kfe" axis="0 -1 0" range="0.5 2.6" actuatorfrcrange="-30 33"/>
          <geom class="visual" type="capsule" fromto="0 0 0 0 0 -0.23" size="0.012"/>
          <site name="RH_toe" pos="0.005 0 -0.24" size="0.01"/>
        </body>
      </body>
    </body>
    </body>
  </worldbody>
  <actuator>
    <motor name="LF_abad" joint="LF_abad" gear="10" ctrlrange="-2 2"/>
    <motor name="LF_hfe" joint="LF_hfe" gear="8" ctrlrange="-3 2.5"/>
    <motor name="LF_kfe" joint="LF_kfe" gear="10" ctrlrange="-3.5 3.5"/>
    <motor name="RF_abad" joint="RF_abad" gear="10" ctrlrange="-2 2"/>
    <motor name="RF_hfe" joint="RF_hfe" gear="8" ctrlrange="-3 2.5"/>
    <motor name="RF_kfe" joint="RF_kfe" gear="10" ctrlrange="-3.5 3.5"/>
    <motor name="LH_abad" joint="LH_abad" gear="10" ctrlrange="-2 2"/>
    <motor name="LH_hfe" joint="LH_hfe" gear="8" ctrlrange="-3 2.5"/>
    <motor name="LH_kfe" joint="LH_kfe" gear="10" ctrlrange="-3.5 3.5"/>
    <motor name="RH_abad" joint="RH_abad" gear="10" ctrlrange="-2 2"/>
    <motor name="RH_hfe" joint="RH_hfe" gear="8" ctrlrange="-3 2.5"/>
    <motor name="RH_kfe" joint="RH_kfe" gear="10" ctrlrange="-3.5 3.5"/>
  </actuator>
  <keyframe>
    <key name="stand" qpos="0 0 0.4 0.9961947 0 0.0871557 0 0 0.7 1.5 0 0.7 1.5 0 0.7 1.5 0 0.7 1.5"/>
  </keyframe>
</mujoco>
