<!--
  Spatial biped of Beletsky & Golubitskaya (last paragraph of §5): a point-mass body
  (j = 1) on the massless rod OC, free in space, on two identical light telescopic legs with
  universal (two-hinge) hip joints at O and point (small sphere) feet on a level floor with
  Coulomb friction mu. Nothing ties the body or the hip to the world: a freejoint, and only the
  support foot's contact holds it.

  Canonical model: opens in MuJoCo's viewer as is (keyframe "stand": leg 1 on the floor at
  S = (0, d, 0), leg 2 retracted at the mirror point). models/biped_3d.py:build(params) edits a
  copy with mujoco.MjSpec for any BipedParams with J_C = 0. Values below: M = 10 kg, rho = 0.4 m,
  d = 0.2 m, H = 0.4 m, leg mass 0.01 kg per leg, mu = 10.

  Frames (paper <-> MuJoCo, one-to-one):
    paper N(X,Y,Z) = MuJoCo world (x, y, z); Z up; the walk goes along +X.
    torso frame    = origin at the hip point O, z axis along OC: C = O + rho * (torso z axis).
                     With the torso turned only about world x by theta, C = O + rho*(0, -sin theta,
                     cos theta): theta is the paper's angle (right-handed about X).
    leg k          = hinges "hip<k>_x" (about the torso's x) then "hip<k>_y" (about the leg's y,
                     after the first hinge): a universal joint, foot direction
                     Rx(a) Ry(b) (0, 0, -1) in the torso frame; slide "knee<k>" extends the leg
                     by s along it, away from O. Foot-sphere centre: O + R_torso Rx(a) Ry(b) (0, 0, -(L0 + s)).
    support point S = the lowest point of the foot sphere (centre minus r*z).

  Masses: body M (kg) at C; its inertia about C is diag(Ixx, Iyy, Izz) in the torso frame
  (kg*m^2): Ixx (lateral, about X) is the paper's J_C -> the smallest value the solver takes,
  Iyy = Izz hold the body's orientation about the line S->C, which the actuators cannot reach
  (docs/contact-model.md, "Spatial biped"). Each leg: half its mass at O (body "leg<k>"), half at
  the foot centre (body "shin<k>"), weightless (gravcomp 1, set by the builder).

  Actuators: "hip<k>_x", "hip<k>_y" put +u (N*m) on the leg and -u on the torso about the hinge
  axes; "knee<k>" pushes the foot away from O with +f (N).

  Units: SI (m, kg, s, N, N*m); angles in radians.
  Contact settings: those of the planar biped (models/contact.py ContactSettings): elliptic cone,
  impratio 100, dt 0.1 ms, implicitfast, solref 0.5 ms, solimp dmax 0.999 (models/biped_3d.py SPATIAL_DMAX).
-->
<mujoco model="biped_3d">
  <compiler angle="radian" autolimits="true"/>

  <!-- drawing only (no physics): the directional light "sun" follows the centre of mass
       (mode="trackcom"), so its shadow map, which covers +-(extent x shadowclip) about the light
       with shadowsize - 2 texels, need cover only the walker: 1022/4094 of MuJoCo's default width
       (+-2.5 m about the body, whose shadows fall straight down within its legs' reach) on a
       1024 map instead of the default 4096 keeps the default's texel, 4.9 mm, fills a sixteenth
       of the texels per frame and leaves the far floor out of the map, which drew specks of
       shadow acne there. The report's frames of the spatial walk are drawn in half the time
       (tests/models/test_drawing.py, docs/performance.md) -->
  <visual>
    <quality shadowsize="1024"/>
    <map shadowclip="0.24963361"/>
  </visual>

  <!-- timestep in s; impratio (dimensionless) -->
  <option timestep="0.0001" integrator="implicitfast" cone="elliptic" impratio="100"
          tolerance="1e-12" iterations="100" gravity="0 0 -9.81">
    <flag autoreset="disable"/>
  </option>

  <default>
    <!-- solref (s, -); solimp (-); condim 3: sliding friction only, the paper's point contact -->
    <geom condim="3" solref="0.0005 1" solimp="0.999 0.999 0.0005 0.5 2" friction="10 0 0"
          contype="0" conaffinity="0"/>
    <joint damping="0" armature="0"/>
    <default class="visual">
      <geom contype="0" conaffinity="0" mass="0" group="1"/>
    </default>
    <default class="contact">
      <geom contype="1" conaffinity="1" group="0"/>
    </default>
  </default>

  <worldbody>
    <light name="sun" pos="0 0 3" dir="0 0 -1" directional="true" mode="trackcom"/>
    <camera name="oblique" pos="2.5 -2.5 1.2" xyaxes="0.707 0.707 0 -0.2 0.2 0.96" mode="trackcom"/>
    <!-- the floor Z = 0, normal +z; half-sizes (m), then the spacing of the grid of quads it is
         drawn with (m), which only drawing uses: 0.25 m draws fewer quads across the floor than
         0.01 m, which asks for MuJoCo's finest grid (along it the grid stays at MuJoCo's limit of
         lines either way). The floor's light is the same on every quad; of the report's 88 frames
         of the spatial walk 3 differ from those at 0.01 m, in one pixel each. Before the renderer
         left planes out of the shadow map (sim.render.planes_out_of_shadow_map), a coarser grid
         drew a streak of shadow acne near the horizon (tests/models/test_drawing.py,
         docs/performance.md) -->
    <geom name="floor" class="contact" type="plane" pos="0 0 0" size="50 5 0.25" rgba="0.6 0.6 0.55 1"/>
    <site name="S_nominal" pos="0 0.2 0" size="0.008" rgba="1 0 0 1"/>

    <!-- the body; its frame origin is the hip point O = (0, 0, H) = (0, 0, 0.4) m -->
    <body name="torso" pos="0 0 0.4">
      <freejoint name="root"/>
      <!-- mass M (kg) at C = O + rho*z (rho = 0.4 m); inertia about C (kg*m^2) -->
      <inertial pos="0 0 0.4" mass="10" diaginertia="1.6e-06 0.16 0.16"/>
      <geom name="body_mass" class="visual" type="sphere" pos="0 0 0.4" size="0.05" rgba="0.3 0.5 0.8 0.6"/>
      <geom name="rod" class="visual" type="capsule" fromto="0 0 0 0 0 0.4" size="0.012" rgba="0.3 0.5 0.8 1"/>
      <site name="O" pos="0 0 0" size="0.015" rgba="1 0 0 1"/>
      <site name="C" pos="0 0 0.4" size="0.02" rgba="1 1 0 1"/>

      <!-- leg 1 (foot at +d when supporting); L0 = |O - S - r z| = sqrt(0.2^2 + 0.3995^2) = 0.446766 m -->
      <body name="leg1" pos="0 0 0">
        <joint name="hip1_x" type="hinge" axis="1 0 0"/>
        <joint name="hip1_y" type="hinge" axis="0 1 0"/>
        <!-- half the leg mass (kg) at O; inertia of a 1 cm sphere (kg*m^2) -->
        <inertial pos="0 0 0" mass="0.005" diaginertia="2e-07 2e-07 2e-07"/>
        <geom name="thigh1" class="visual" type="capsule" fromto="0 0 0 0 0 -0.223383" size="0.012" rgba="0.8 0.3 0.2 1"/>
        <body name="shin1" pos="0 0 0">
          <!-- extension s (m) beyond L0; range (m): the leg's length limits L0 + range -->
          <joint name="knee1" type="slide" axis="0 0 -1" range="-0.223383 0.223383"/>
          <inertial pos="0 0 -0.446766" mass="0.005" diaginertia="2e-07 2e-07 2e-07"/>
          <geom name="shank1" class="visual" type="capsule" fromto="0 0 -0.178707 0 0 -0.446766" size="0.008" rgba="0.9 0.5 0.3 1"/>
          <!-- point foot: sphere of radius r = 0.5 mm; its lowest point is S -->
          <geom name="foot1" class="contact" type="sphere" pos="0 0 -0.446766" size="0.0005" rgba="0.1 0.1 0.1 1"/>
          <site name="foot1" pos="0 0 -0.446766" size="0.005"/>
        </body>
      </body>

      <!-- leg 2 (foot at -d when supporting); identical to leg 1 -->
      <body name="leg2" pos="0 0 0">
        <joint name="hip2_x" type="hinge" axis="1 0 0"/>
        <joint name="hip2_y" type="hinge" axis="0 1 0"/>
        <inertial pos="0 0 0" mass="0.005" diaginertia="2e-07 2e-07 2e-07"/>
        <geom name="thigh2" class="visual" type="capsule" fromto="0 0 0 0 0 -0.223383" size="0.012" rgba="0.2 0.6 0.3 1"/>
        <body name="shin2" pos="0 0 0">
          <joint name="knee2" type="slide" axis="0 0 -1" range="-0.223383 0.223383"/>
          <inertial pos="0 0 -0.446766" mass="0.005" diaginertia="2e-07 2e-07 2e-07"/>
          <geom name="shank2" class="visual" type="capsule" fromto="0 0 -0.178707 0 0 -0.446766" size="0.008" rgba="0.4 0.8 0.5 1"/>
          <geom name="foot2" class="contact" type="sphere" pos="0 0 -0.446766" size="0.0005" rgba="0.1 0.1 0.1 1"/>
          <site name="foot2" pos="0 0 -0.446766" size="0.005"/>
        </body>
      </body>
    </body>
  </worldbody>

  <!-- the feet touch the floor only, never each other -->
  <contact>
    <exclude name="feet" body1="shin1" body2="shin2"/>
  </contact>

  <actuator>
    <!-- hip torques (N*m): +u on the leg, -u on the torso, about the hinge axes -->
    <motor name="hip1_x" joint="hip1_x" gear="1"/>
    <motor name="hip1_y" joint="hip1_y" gear="1"/>
    <motor name="knee1" joint="knee1" gear="1"/>
    <motor name="hip2_x" joint="hip2_x" gear="1"/>
    <motor name="hip2_y" joint="hip2_y" gear="1"/>
    <!-- leg length forces (N): +f pushes the foot away from O -->
    <motor name="knee2" joint="knee2" gear="1"/>
  </actuator>

  <!-- theta = 0 (C straight above O): root = (x y z qw qx qy qz); leg 1 to S: a1 = atan2(d, H - r);
       leg 2 mirrored, retracted 3 cm -->
  <keyframe>
    <key name="stand" qpos="0 0 0.4 1 0 0 0  0.464148 0 0  -0.464148 0 -0.03"/>
  </keyframe>
</mujoco>
