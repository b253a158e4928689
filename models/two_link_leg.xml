<!--
  Two-link leg of Bolotnik & Kumakshev (1997) pressing its foot P on a rough inclined plane.

  Canonical model: opens in MuJoCo's viewer as is (load the keyframe "static_start" to see the
  leg in its inverse-kinematics pose). models/leg.py:build(params, x, gamma) edits a copy of
  this file with mujoco.MjSpec for any LegParams; the values below are the example
  l1 = 0.15 m, l2 = 0.17 m, h = 0.24 m, delta = 0, mu = 0.2, uniform rods of 0.5 kg, foot at
  x = 0 with gamma = +1.

  Frames. The static body "plane_frame" is the paper's frame O1xy: its origin is the hip O1,
  its +y axis is the paper's x (along the plane's line omega), its +z axis is the paper's y
  (from the plane towards O1), its +x axis is the hinge axis. It is rotated about x by the
  inclination delta (quat = (cos delta/2, sin delta/2, 0, 0)), gravity stays vertical (world -z),
  so qpos[0:2] = (q1, q2) exactly, counter-clockwise positive as in the paper.
  At q1 = q2 = 0 both links hang along -z (the paper's negative y ray), so a link's
  x' (or x'') axis is the body's -z and its y' (y'') axis the body's +y:
  a centre of mass (a, b) in the paper is at body position (0, b, -a).

  Units: SI (m, kg, s, N, N*m); angles in radians.

  Contact settings (the ones chosen by docs/contact-model.md, "Two-link leg"): elliptic cone,
  impratio 100, stiff solref/solimp, noslip, dt 0.5 ms, implicitfast, and a lateral slide DOF on
  the foot (along the hinge axis) that lets noslip enforce true stiction in a planar model.
-->
<mujoco model="two_link_leg">
  <compiler angle="radian" autolimits="true"/>

  <!-- drawing only (no physics): the directional light's shadow map covers +-extent (0.33 m, the
       whole leg and its shadows) with shadowsize - 2 texels. 2048 instead of MuJoCo's 4096 makes
       a texel 0.32 mm, a third of a pixel of the friction video (about 1.1 mm), and fills a
       quarter of the texels per frame: a frame is drawn in about half the time, with about 10
       pixels in 640x480 different from the default's, at shadow edges
       (tests/models/test_drawing.py, docs/performance.md) -->
  <visual>
    <quality shadowsize="2048"/>
  </visual>

  <!-- timestep in s; impratio: friction-to-normal impedance ratio (dimensionless) -->
  <option timestep="0.0005" integrator="implicitfast" cone="elliptic" impratio="100"
          noslip_iterations="20" noslip_tolerance="1e-12" tolerance="1e-12" iterations="200"
          gravity="0 0 -9.81"/>

  <default>
    <!-- solref: (time constant 2 ms = 4 dt, damping ratio 1); solimp: impedance 0.99..0.999 over
         a 0.5 mm width. condim 3 = sliding friction only (the paper's point contact). -->
    <geom condim="3" solref="0.002 1" solimp="0.99 0.999 0.0005 0.5 2" friction="0.2 0 0"/>
    <joint damping="0" armature="0"/>
  </default>

  <worldbody>
    <light name="sun" pos="0 0 1" dir="0 0 -1" directional="true"/>
    <camera name="side" pos="1.2 0 -0.12" xyaxes="0 1 0 0 0 1" mode="fixed"/>

    <!-- O1xy: origin at the hip O1, rotated about the hinge axis x by delta (rad) -->
    <body name="plane_frame" pos="0 0 0" quat="1 0 0 0">
      <!-- the plane Pi: its surface is the plane z = -h (h = 0.24 m); normal +z (towards O1) -->
      <!-- size: half-extents as drawn (m; the plane is infinite), then the spacing of the grid
           it is drawn with (m), which only drawing uses: 0.1 draws 10 x 10 quads where 0.01
           draws 100 x 100; the plane's light is the same on every quad, and of the report's 103
           frames of the leg those at 0.02 m differ in at most one pixel each
           (tests/models/test_drawing.py, docs/performance.md) -->
      <geom name="plane" type="plane" pos="0 0 -0.24" size="0.5 0.5 0.1" rgba="0.6 0.6 0.55 1"/>
      <site name="O1" pos="0 0 0" size="0.006" rgba="1 0 0 1"/>

      <!-- link 1, O1O2 (l1 = 0.15 m): hip hinge at O1 -->
      <body name="link1" pos="0 0 0">
        <joint name="hip" type="hinge" axis="1 0 0"/>
        <!-- mass kg; centre of mass C1 = (a1, b1) = (0.075, 0) m; rod inertia m l1^2/12 kg*m^2 -->
        <inertial pos="0 0 -0.075" mass="0.5"
                  diaginertia="0.0009375 0.0009375 1.125e-05"/>
        <geom name="link1_rod" type="capsule" fromto="0 0 0 0 0 -0.15" size="0.006"
              contype="0" conaffinity="0" mass="0" rgba="0.2 0.4 0.8 1"/>

        <!-- link 2, O2P (l2 = 0.17 m): knee hinge at O2 -->
        <body name="link2" pos="0 0 -0.15">
          <joint name="knee" type="hinge" axis="1 0 0"/>
          <inertial pos="0 0 -0.085" mass="0.5"
                    diaginertia="0.00120417 0.00120417 1.445e-05"/>
          <geom name="link2_rod" type="capsule" fromto="0 0 0 0 0 -0.17" size="0.005"
                contype="0" conaffinity="0" mass="0" rgba="0.8 0.4 0.2 1"/>
          <site name="P" pos="0 0 -0.17" size="0.004" rgba="0 1 0 1"/>

          <!-- foot: a sphere (radius 3 mm) whose contact point is the paper's P in the
               static_start pose: centre at P + r n (n = plane normal, in link 2's frame).
               It slides along the hinge axis ("foot_lateral"): the extra DOF that makes
               noslip enforce stiction; no force acts along it in a planar problem. -->
          <body name="foot" pos="0 -0.0018608 -0.1676471" gravcomp="1">
            <joint name="foot_lateral" type="slide" axis="1 0 0"/>
            <!-- foot mass kg, gravity-compensated (gravcomp="1") so it adds no load -->
            <inertial pos="0 0 0" mass="0.05" diaginertia="1.8e-07 1.8e-07 1.8e-07"/>
            <geom name="foot" type="sphere" size="0.003" mass="0" rgba="0.1 0.7 0.1 1"/>
          </body>
        </body>
      </body>
    </body>
  </worldbody>

  <actuator>
    <!-- constant joint torques M1 (hip) and M2 (knee), N*m, counter-clockwise positive;
         unbounded here: the torque box (2.1) is checked by the controller when requested -->
    <motor name="hip_motor" joint="hip" gear="1"/>
    <motor name="knee_motor" joint="knee" gear="1"/>
  </actuator>

  <keyframe>
    <!-- IK pose for x = 0, gamma = +1: q1 = 0.7797190 rad, q2 = -1.4489262 rad -->
    <key name="static_start" qpos="0.7797190 -1.4489262 0"/>
  </keyframe>
</mujoco>
