"""A foot held exactly on the friction cone: MuJoCo 4.1.0 holds it, 4.2.0 lets it slide off.

Standalone (MuJoCo and NumPy only). A planar two-link leg (gravity off), its sphere foot on a plane,
constant joint torques whose rigid statics demand a friction force of exactly mu*N (the leg's optimum
on a friction edge), the contact pre-loaded to the rigid normal force. Elliptic cone, impratio 100, noslip.
Prints the contact force and the foot's slip over 1.5 s, with the largest friction force noslip returned
relative to its cone, |f_t|/(mu f_n) - 1, and the largest tangential contact speed.
Run: python scripts/noslip_edge_repro.py  (on each MuJoCo release; docs/contact-model.md quotes the output)
"""
import mujoco
import numpy as np

MU, M1, M2 = 0.2, -5.238892473216353, 8.6        # N*m: demand F = mu*N = 21.8287 N at N = 109.144 N
Q1, Q2 = 0.7797190289414428, -1.4489262478032268  # rad: foot at (0, -0.24) m from the hip
XML = f"""
<mujoco>
  <option timestep="0.0005" integrator="implicitfast" cone="elliptic" impratio="100" gravity="0 0 0"
          noslip_iterations="20" noslip_tolerance="1e-12" tolerance="1e-12" iterations="200"/>
  <default><geom condim="3" solref="0.002 1" solimp="0.99 0.999 0.0005 0.5 2" friction="{MU} 0 0"/></default>
  <worldbody>
    <geom name="plane" type="plane" pos="0 0 -0.23998165963902962" size="0.5 0.5 0.1"/>
    <body name="link1"><joint name="hip" type="hinge" axis="1 0 0"/>
      <inertial pos="0 0 -0.075" mass="0.5" diaginertia="0.0009375 0.0009375 1.125e-06"/>
      <body name="link2" pos="0 0 -0.15"><joint name="knee" type="hinge" axis="1 0 0"/>
        <inertial pos="0 0 -0.085" mass="0.5" diaginertia="0.00120416666666667 0.00120416666666667 1.445e-6"/>
        <body name="foot" pos="0 -0.0018497154718719532 -0.16766144342036893">
          <joint name="lateral" type="slide" axis="1 0 0"/><geom name="foot" type="sphere" size="0.003"/>
          <inertial pos="0 0 0" mass="0.05" diaginertia="1.8e-7 1.8e-7 1.8e-7"/>
        </body>
      </body>
    </body>
  </worldbody>
  <actuator><motor joint="hip"/><motor joint="knee"/></actuator>
</mujoco>"""
model = mujoco.MjModel.from_xml_string(XML)
data = mujoco.MjData(model)
data.qpos[:2] = Q1, Q2
data.ctrl[:] = M1, M2
mujoco.mj_forward(model, data)
y0 = data.geom_xpos[model.geom("foot").id, 1]


def contact() -> tuple[int, float, float]:  # (contacts, friction force, normal force) on the foot (N)
    if data.ncon == 0:
        return 0, 0.0, 0.0
    f = np.zeros(6)
    mujoco.mj_contactForce(model, data, 0, f)
    return data.ncon, float(np.hypot(f[1], f[2])), float(f[0])


print(f"MuJoCo {mujoco.__version__}; t = 0: contacts, F, N = {contact()}")
excess, vslip = -np.inf, 0.0  # max over the run of |f_t|/(mu f_n) - 1 (noslip's force) and |v_t| (m/s)
for t in (0.25, 0.5, 0.75, 1.0, 1.25, 1.5):
    while data.time < t - 1e-9:
        mujoco.mj_step(model, data)
        if data.ncon and data.efc_force[0] > 0:  # elliptic cone: rows normal, tangent1, tangent2
            fn, ft = data.efc_force[0], np.hypot(*data.efc_force[1:3])
            excess, vslip = max(excess, ft / (MU * fn) - 1), max(vslip, np.abs(data.efc_vel[1:3]).max())
    n, F, N = contact()
    slip = data.geom_xpos[model.geom("foot").id, 1] - y0
    print(f"t = {t:4.2f} s: foot slip {slip:+.3e} m, contacts {n}, F = {F:9.6f} N, N = {N:10.6f} N; "
          f"so far max |f_t|/(mu f_n) - 1 = {excess:+.2e}, max |v_t| = {vslip:.1e} m/s")
