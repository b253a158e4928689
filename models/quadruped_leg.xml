<!--
  A quadruped written for legval from published figures of a 12 kg-class quadruped (thigh and
  calf 0.213 m, a 0.023 m sphere foot, thigh 1.01 kg, calf with foot 0.196 kg, joint torque limits
  of 23.7 and 35.55 N*m): not a copy of any model file. Its legs carry what the robot-leg
  analysis must handle: a round foot, mass centres off the link lines, an asymmetric torque limit
  (the knee's position actuator gives -35.55 ... +28 N*m: a weaker extension direction), joint
  friction loss and damping, and its own solver options.

  Frames: trunk x forward, y left, z up. Hip pitch (thigh) and knee (calf) axes are the trunk's +y;
  at zero angles the leg hangs straight down. The keyframe "home" stands with thigh 0.9 rad and
  calf -1.8 rad: each foot's sphere centre is right under its hip pitch axis, 0.2648 m below it.
  Units: SI (m, kg, s, N, N*m), angles in radians.
-->
<mujoco model="quadruped_leg">
  <compiler angle="radian" autolimits="true"/>
  <option timestep="0.002" integrator="implicitfast" cone="elliptic" impratio="100"/>

  <default>
    <joint damping="2" frictionloss="0.2" armature="0.01"/>
    <geom contype="0" conaffinity="0" condim="3" friction="0.6 0.02 0.01"/>
    <default class="abduction">
      <joint axis="1 0 0" range="-0.80 0.80"/>
      <position kp="60" kv="2" forcerange="-23.7 23.7" ctrlrange="-0.80 0.80"/>
    </default>
    <default class="hip_pitch">
      <joint axis="0 1 0" range="-1.05 3.40"/>
      <position kp="60" kv="2" forcerange="-23.7 23.7" ctrlrange="-1.05 3.40"/>
    </default>
    <default class="knee">
      <joint axis="0 1 0" range="-2.70 -0.85"/>
      <position kp="60" kv="2" forcerange="-35.55 28.0" ctrlrange="-2.70 -0.85"/>
    </default>
    <default class="visual">
      <geom contype="0" conaffinity="0" mass="0" rgba="0.25 0.25 0.3 1"/>
    </default>
    <default class="foot">
      <geom type="sphere" size="0.023" mass="0" contype="1" conaffinity="1" condim="3"
            solref="0.02 1" solimp="0.9 0.95 0.001" rgba="0.1 0.1 0.1 1"/>
    </default>
  </default>

  <worldbody>
    <light name="sun" pos="0 0 2" dir="0 0 -1" directional="true"/>
    <geom name="floor" type="plane" size="0 0 0.05" contype="1" conaffinity="1" rgba="0.7 0.7 0.65 1"/>
    <body name="trunk" pos="0 0 0.30">
      <freejoint name="root"/>
      <!-- trunk 5.2 kg; the whole robot 12.75 kg (125 N) -->
      <inertial pos="0.0112 0.0042 -0.0010" mass="5.2" diaginertia="0.0168 0.0566 0.0648"/>
      <geom class="visual" type="box" size="0.19 0.047 0.057"/>
    <body name="FR_hip" pos="0.183 -0.047 0">
      <!-- hip (abduction) housing: 0.68 kg, mass centre a few mm off the axis -->
      <inertial pos="-0.0054 -0.0008 0" mass="0.68" diaginertia="0.00047 0.00080 0.00055"/>
      <joint name="FR_hip_joint" class="abduction"/>
      <geom class="visual" type="cylinder" size="0.046 0.02" quat="0.7071068 0.7071068 0 0"/>
      <body name="FR_thigh" pos="0 -0.0955 0">
        <!-- thigh 0.213 m, 1.01 kg; mass centre off the hip-knee line, forward and lateral -->
        <inertial pos="-0.0032 0.0227 -0.0273" mass="1.01" diaginertia="0.00555 0.00514 0.00106"/>
        <joint name="FR_thigh_joint" class="hip_pitch"/>
        <geom class="visual" type="capsule" fromto="0 0 0 0 0 -0.213" size="0.017"/>
        <body name="FR_calf" pos="0 0 -0.213">
          <!-- calf with its foot: 0.196 kg, mass centre 6 mm in front of the knee-foot line -->
          <inertial pos="0.0060 -0.0003 -0.1070" mass="0.196" diaginertia="0.00140 0.00141 0.000037"/>
          <joint name="FR_calf_joint" class="knee"/>
          <geom class="visual" type="capsule" fromto="0 0 0 0 0 -0.19" size="0.011"/>
          <geom name="FR" class="foot" pos="0 0 -0.213"/>
        </body>
      </body>
    </body>
    <body name="FL_hip" pos="0.183 0.047 0">
      <!-- hip (abduction) housing: 0.68 kg, mass centre a few mm off the axis -->
      <inertial pos="-0.0054 0.0008 0" mass="0.68" diaginertia="0.00047 0.00080 0.00055"/>
      <joint name="FL_hip_joint" class="abduction"/>
      <geom class="visual" type="cylinder" size="0.046 0.02" quat="0.7071068 0.7071068 0 0"/>
      <body name="FL_thigh" pos="0 0.0955 0">
        <!-- thigh 0.213 m, 1.01 kg; mass centre off the hip-knee line, forward and lateral -->
        <inertial pos="-0.0032 -0.0227 -0.0273" mass="1.01" diaginertia="0.00555 0.00514 0.00106"/>
        <joint name="FL_thigh_joint" class="hip_pitch"/>
        <geom class="visual" type="capsule" fromto="0 0 0 0 0 -0.213" size="0.017"/>
        <body name="FL_calf" pos="0 0 -0.213">
          <!-- calf with its foot: 0.196 kg, mass centre 6 mm in front of the knee-foot line -->
          <inertial pos="0.0060 0.0003 -0.1070" mass="0.196" diaginertia="0.00140 0.00141 0.000037"/>
          <joint name="FL_calf_joint" class="knee"/>
          <geom class="visual" type="capsule" fromto="0 0 0 0 0 -0.19" size="0.011"/>
          <geom name="FL" class="foot" pos="0 0 -0.213"/>
        </body>
      </body>
    </body>
    <body name="RR_hip" pos="-0.183 -0.047 0">
      <!-- hip (abduction) housing: 0.68 kg, mass centre a few mm off the axis -->
      <inertial pos="-0.0054 -0.0008 0" mass="0.68" diaginertia="0.00047 0.00080 0.00055"/>
      <joint name="RR_hip_joint" class="abduction"/>
      <geom class="visual" type="cylinder" size="0.046 0.02" quat="0.7071068 0.7071068 0 0"/>
      <body name="RR_thigh" pos="0 -0.0955 0">
        <!-- thigh 0.213 m, 1.01 kg; mass centre off the hip-knee line, forward and lateral -->
        <inertial pos="-0.0032 0.0227 -0.0273" mass="1.01" diaginertia="0.00555 0.00514 0.00106"/>
        <joint name="RR_thigh_joint" class="hip_pitch"/>
        <geom class="visual" type="capsule" fromto="0 0 0 0 0 -0.213" size="0.017"/>
        <body name="RR_calf" pos="0 0 -0.213">
          <!-- calf with its foot: 0.196 kg, mass centre 6 mm in front of the knee-foot line -->
          <inertial pos="0.0060 -0.0003 -0.1070" mass="0.196" diaginertia="0.00140 0.00141 0.000037"/>
          <joint name="RR_calf_joint" class="knee"/>
          <geom class="visual" type="capsule" fromto="0 0 0 0 0 -0.19" size="0.011"/>
          <geom name="RR" class="foot" pos="0 0 -0.213"/>
        </body>
      </body>
    </body>
    <body name="RL_hip" pos="-0.183 0.047 0">
      <!-- hip (abduction) housing: 0.68 kg, mass centre a few mm off the axis -->
      <inertial pos="-0.0054 0.0008 0" mass="0.68" diaginertia="0.00047 0.00080 0.00055"/>
      <joint name="RL_hip_joint" class="abduction"/>
      <geom class="visual" type="cylinder" size="0.046 0.02" quat="0.7071068 0.7071068 0 0"/>
      <body name="RL_thigh" pos="0 0.0955 0">
        <!-- thigh 0.213 m, 1.01 kg; mass centre off the hip-knee line, forward and lateral -->
        <inertial pos="-0.0032 -0.0227 -0.0273" mass="1.01" diaginertia="0.00555 0.00514 0.00106"/>
        <joint name="RL_thigh_joint" class="hip_pitch"/>
        <geom class="visual" type="capsule" fromto="0 0 0 0 0 -0.213" size="0.017"/>
        <body name="RL_calf" pos="0 0 -0.213">
          <!-- calf with its foot: 0.196 kg, mass centre 6 mm in front of the knee-foot line -->
          <inertial pos="0.0060 0.0003 -0.1070" mass="0.196" diaginertia="0.00140 0.00141 0.000037"/>
          <joint name="RL_calf_joint" class="knee"/>
          <geom class="visual" type="capsule" fromto="0 0 0 0 0 -0.19" size="0.011"/>
          <geom name="RL" class="foot" pos="0 0 -0.213"/>
        </body>
      </body>
    </body>
    </body>
  </worldbody>

  <actuator>
    <position name="FR_hip" joint="FR_hip_joint" class="abduction"/>
    <position name="FR_thigh" joint="FR_thigh_joint" class="hip_pitch"/>
    <position name="FR_calf" joint="FR_calf_joint" class="knee"/>
    <position name="FL_hip" joint="FL_hip_joint" class="abduction"/>
    <position name="FL_thigh" joint="FL_thigh_joint" class="hip_pitch"/>
    <position name="FL_calf" joint="FL_calf_joint" class="knee"/>
    <position name="RR_hip" joint="RR_hip_joint" class="abduction"/>
    <position name="RR_thigh" joint="RR_thigh_joint" class="hip_pitch"/>
    <position name="RR_calf" joint="RR_calf_joint" class="knee"/>
    <position name="RL_hip" joint="RL_hip_joint" class="abduction"/>
    <position name="RL_thigh" joint="RL_thigh_joint" class="hip_pitch"/>
    <position name="RL_calf" joint="RL_calf_joint" class="knee"/>
  </actuator>

  <keyframe>
    <!-- trunk 0.2878 m over the floor: foot centres 0.2648 m under the hips, plus the radius -->
    <key name="home" qpos="0 0 0.2878 1 0 0 0 0 0.9 -1.8 0 0.9 -1.8 0 0.9 -1.8 0 0.9 -1.8"/>
  </keyframe>
</mujoco>
