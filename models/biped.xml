<!--
  Biped of Beletsky & Golubitskaya: a heavy rigid body on two identical light
  telescopic legs hinged at the hip point O, point feet on a level floor (unilateral contact
  with Coulomb friction mu). The body is NOT attached to the world: planar slides y, z and a
  hinge about x at O; only the support foot's contact holds it.

  Canonical model: opens in MuJoCo's viewer as is (keyframe "stand" shows leg 1 on the floor at
  S = (d, 0), leg 2 retracted). models/biped.py:build(params) edits a copy of this file with
  mujoco.MjSpec for any BipedParams. The values below are the example M = 10 kg, rho = 0.4 m,
  J_C = 0.4 kg*m^2, d = 0.1 m, H = 0.8 m, leg mass 0.01 kg per leg, mu = 10.

  Frames (paper <-> MuJoCo, one-to-one):
    paper N(X,Y,Z)  = MuJoCo world (x, y, z); Z vertical up, the sagittal plane is x = 0.
    paper theta     = qpos of joint "theta" (hinge about +x at O, right-handed about X as in the
                      paper): at theta = 0 the centre of mass C is straight above O, and
                      C = O + rho*(-sin theta, cos theta) in (Y, Z).
    hip point O     = (y, z) = (qpos "body_y", H + qpos "body_z").
    leg k           = hinge "hip<k>" (angle alpha_k relative to the body, about +x) and slide
                      "knee<k>" (extension s_k along the leg, away from O). At alpha = theta = 0
                      a leg hangs along -z; its absolute angle is phi_k = theta + alpha_k and the
                      foot-sphere centre is O + (L0 + s_k)*(sin phi_k, -cos phi_k).
    support point S = the lowest point of the foot sphere (centre minus r*z): the contact point,
                      which is the paper's S = (d, 0). L0 = |O - (d, r)| at the nominal pose.

  Leg mass: half of each leg's mass is a small sphere at O (body "leg<k>"), half is at the foot
  centre (body "shin<k>"); the paper's legs are massless, leg_mass/M is an explicit parameter.

  Actuators: "hip<k>" puts +u (N*m) on the leg and -u on the body (MuJoCo's joint-actuator
  convention); "knee<k>" pushes the foot away from O with +f (N).

  Units: SI (m, kg, s, N, N*m); angles in radians.

  Contact settings (chosen in docs/contact-model.md, "Biped"): elliptic cone, impratio 100,
  dt 0.1 ms, implicitfast, solref time constant 0.5 ms (5 dt), stiff solimp.
-->
<mujoco model="biped">
  <compiler angle="radian" autolimits="true"/>

  <!-- drawing only (no physics): the directional light's shadow map covers +-(extent x shadowclip)
       with shadowsize - 2 texels. 1534/4094 of MuJoCo's default width (+-0.65 m about the start
       of the hip, where the shadows of a biped standing, walking in place or lying level at a
       lift-off fall; +-0.43 m cut off the level body's) on a 1536 map instead of the default 4096
       keeps the default's texel, 0.85 mm, and fills a seventh of the texels per frame: the
       report's frames of the biped are drawn in about half the time, with a few pixels in 640x480
       different from the default's, at shadow edges (tests/models/test_drawing.py,
       docs/performance.md) -->
  <visual>
    <quality shadowsize="1536"/>
    <map shadowclip="0.37469468"/>
  </visual>

  <!-- timestep in s; impratio: friction-to-normal impedance ratio (dimensionless) -->
  <option timestep="0.0001" integrator="implicitfast" cone="elliptic" impratio="100"
          tolerance="1e-12" iterations="100" gravity="0 0 -9.81">
    <flag autoreset="disable"/>
  </option>

  <default>
    <!-- solref: (time constant 0.5 ms = 5 dt, damping ratio 1); solimp: impedance 0.9999
         at any depth (a 1e-4 leak of the unconstrained acceleration; 0.999 let the light feet sink
         ~10x deeper, docs/contact-model.md). condim 3 = sliding friction only (the paper's point contact). -->
    <geom condim="3" solref="0.0005 1" solimp="0.9999 0.9999 0.0005 0.5 2" friction="10 0 0"
          contype="0" conaffinity="0"/>
    <joint damping="0" armature="0" limited="false"/>
    <default class="visual">
      <geom contype="0" conaffinity="0" mass="0" group="1"/>
    </default>
    <default class="contact">
      <geom contype="1" conaffinity="1" group="0"/>
    </default>
  </default>

  <worldbody>
    <light name="sun" pos="0 0 3" dir="0 0 -1" directional="true"/>
    <camera name="side" pos="3 0 0.6" xyaxes="0 1 0 0 0 1" mode="fixed"/>
    <!-- the floor Z = 0, normal +z. size: half-extents 3 m x 3 m as drawn (the plane itself is
         infinite), then the spacing of the grid it is drawn with (m), which only drawing uses:
         0.25 m draws 24 x 24 quads where MuJoCo's finest grid (what 0.01 gives) draws 396 x 396;
         the floor's light is the same on every quad, and the report's 305 frames of the biped
         came out identical to those at 0.03 m, pixel for pixel, in about 0.7 of the time
         (tests/models/test_drawing.py, docs/performance.md) -->
    <geom name="floor" class="contact" type="plane" pos="0 0 0" size="3 3 0.25" rgba="0.6 0.6 0.55 1"/>
    <site name="S_nominal" pos="0 0.1 0" size="0.008" rgba="1 0 0 1"/>

    <!-- the body; its frame origin is the hip point O = (0, H) = (0, 0.8) m -->
    <body name="torso" pos="0 0 0.8">
      <joint name="body_y" type="slide" axis="0 1 0"/>
      <joint name="body_z" type="slide" axis="0 0 1"/>
      <joint name="theta" type="hinge" axis="1 0 0"/>
      <!-- mass M (kg) at C = O + rho*z (rho = 0.4 m); central inertia J_C (kg*m^2) -->
      <inertial pos="0 0 0.4" mass="10" diaginertia="0.4 0.4 0.4"/>
      <geom name="torso_shape" class="visual" type="ellipsoid" pos="0 0 0.4" size="0.1 0.15 0.25"
            rgba="0.3 0.5 0.8 0.25"/>  <!-- see-through, scaled with rho by the builder: the legs stay visible -->
      <geom name="torso_strut" class="visual" type="capsule" fromto="0 0 0 0 0 0.4" size="0.015"
            rgba="0.3 0.5 0.8 1"/>
      <site name="O" pos="0 0 0" size="0.015" rgba="1 0 0 1"/>
      <site name="C" pos="0 0 0.4" size="0.02" rgba="1 1 0 1"/>

      <!-- leg 1 (support leg at +d); thigh drawn to L0/2, shank from 0.4 L0; L0 = |O - (d, r)| = sqrt(0.1^2 + 0.79^2) = 0.796304 m -->
      <body name="leg1" pos="0 0 0">
        <joint name="hip1" type="hinge" axis="1 0 0"/>
        <!-- half the leg mass (kg) at O; inertia of a 1 cm sphere (kg*m^2) -->
        <inertial pos="0 0 0" mass="0.005" diaginertia="2e-07 2e-07 2e-07"/>
        <geom name="thigh1" class="visual" type="capsule" fromto="0 0 0 0 0 -0.398152" size="0.012"
              rgba="0.8 0.3 0.2 1"/>
        <body name="shin1" pos="0 0 0">
          <joint name="knee1" type="slide" axis="0 0 -1"/>
          <!-- the other half of the leg mass (kg) at the foot-sphere centre -->
          <inertial pos="0 0 -0.796304" mass="0.005" diaginertia="2e-07 2e-07 2e-07"/>
          <geom name="shank1" class="visual" type="capsule" fromto="0 0 -0.318522 0 0 -0.796304" size="0.008"
                rgba="0.9 0.5 0.3 1"/>
          <!-- point foot: sphere of radius r = 0.01 m; its contact point is S -->
          <geom name="foot1" class="contact" type="sphere" pos="0 0 -0.796304" size="0.01"
                rgba="0.1 0.1 0.1 1"/>
          <site name="foot1" pos="0 0 -0.796304" size="0.005"/>
        </body>
      </body>

      <!-- leg 2 (mirror, foot at -d when it supports); identical to leg 1 -->
      <body name="leg2" pos="0 0 0">
        <joint name="hip2" type="hinge" axis="1 0 0"/>
        <inertial pos="0 0 0" mass="0.005" diaginertia="2e-07 2e-07 2e-07"/>
        <geom name="thigh2" class="visual" type="capsule" fromto="0 0 0 0 0 -0.398152" size="0.012"
              rgba="0.2 0.6 0.3 1"/>
        <body name="shin2" pos="0 0 0">
          <joint name="knee2" type="slide" axis="0 0 -1"/>
          <inertial pos="0 0 -0.796304" mass="0.005" diaginertia="2e-07 2e-07 2e-07"/>
          <geom name="shank2" class="visual" type="capsule" fromto="0 0 -0.318522 0 0 -0.796304" size="0.008"
                rgba="0.4 0.8 0.5 1"/>
          <geom name="foot2" class="contact" type="sphere" pos="0 0 -0.796304" size="0.01"
                rgba="0.1 0.1 0.1 1"/>
          <site name="foot2" pos="0 0 -0.796304" size="0.005"/>
        </body>
      </body>
    </body>
  </worldbody>

  <!-- the feet touch the floor only, never each other -->
  <contact>
    <exclude name="feet" body1="shin1" body2="shin2"/>
  </contact>

  <actuator>
    <!-- hip torques (N*m): +u on the leg, -u on the body -->
    <motor name="hip1" joint="hip1" gear="1"/>
    <motor name="hip2" joint="hip2" gear="1"/>
    <!-- leg length forces (N): +f pushes the foot away from O -->
    <motor name="knee1" joint="knee1" gear="1"/>
    <motor name="knee2" joint="knee2" gear="1"/>
  </actuator>

  <!-- theta = -3 rad (body hanging almost straight down, the lower equilibrium region),
       leg 1 from O to S: phi1 = atan2(d, H - r) = 0.125913 rad, alpha1 = phi1 - theta;
       leg 2 mirrored and retracted 3 cm -->
  <keyframe>
    <key name="stand" qpos="0 0 -3 3.125913 0 2.874087 -0.03"/>
  </keyframe>
</mujoco>
