"""Spatial walk of the point-mass biped (Beletsky & Golubitskaya, §5, last paragraph):
support switching at θ = 0, a servo-constrained support leg, a foot-placing swing leg.

Support leg (every step, after ``mj_step1``):

* feedforward — the massless theory's ground force R = λ(C − S) on the line S→C with
  λ = (Mg/ρ)(cos θ − θ'²)/Φ(θ) (j = 1; theory.spatial_walking.stiffness on the support's side),
  mapped to the three support actuators as the massless leg's equilibrium u = −J_Sᵀ R (J_S the
  Jacobian of the contact point S w.r.t. the leg's hinge and slide dofs). Its lateral hinge
  component is (1.7) with j = 1 (the printed q, i.e. the torque on the leg, times Mgρ, as in the
  planar servo); the second hinge holds the rod against R_X; the slide carries −R·e_leg.
* feedback — the three support actuators are solved from MuJoCo's own constrained response (three
  extra acceleration-stage evaluations) so that the hip point O follows Ö_Y = −kp·O_Y − kd·Ȯ_Y,
  Ö_Z = −kp·(O_Z − H) − kd·Ȯ_Z and the rod's forward tilt p = (C − O)_X obeys p̈ = −kp·p − kd·ṗ.
  O_X is free: the walk. The rotation of the body about the line S→C is not among the targets: no
  actuator can reach it (docs/contact-model.md, "Spatial biped").

Switching (as the planar walk, controllers.walking): the support is on the side the body leans to,
leg 1 (foot +d) while θ < 0, leg 2 (−d) while θ > 0 (y_s = −δ sign θ, docs/errata.md); the hand-over
is at the control step nearest the θ = 0 crossing, optionally shifted by the amplitude regulator's
offset (first integral (1.4) held by moving the switching angle, no extra torque).

Foot placement: at each switch the new stance's entry state (ξ, ξ') = ((X_O − X_S)/ρ, Ẋ_O T/ρ) and
the stance's transfer matrix P (theory.spatial_walking.stance at the measured switching speed) give
its exit state; the swing leg's foot is placed a = ρα ahead of the predicted exit position of the
hip with α = (P22 ξ'_x − ξ'*)/P21 (theory.spatial_walking.placement_for_speed): the symmetric
placement (S2) when the exit speed ξ'_x already equals the gait's entry speed ξ'*, otherwise the
one-stance correction towards it. The forward motion is shaped by foot placement alone.

Swing leg: its foot centre follows a world-fixed path from where it lifted to the placement point:
a rest-to-rest blend that cruises at a constant rate between two SWING_RAMP-long speed-ups
(:func:`_ramped`), raised by ``clearance`` in between, ending at rest just touching the floor
``lead`` seconds before the predicted crossing, or later where the leg could not reach that far:
the touchdown is at t_next − min(lead, (a_reach − a)/v − SWING_RAMP/2), a the planned offset of the
foot ahead of the hip's predicted exit, a_reach that of a leg of length ``reach``, v the hip's speed
at the exit (its largest over the stance). A minimum-jerk path over the whole swing with the full
lead needed 0.85 m of leg at 2.5 m/s (type 1°) against the 0.67 m slide limit: the foot hung on the
limit, was 5.5 mm above the floor at the switch and was driven down by the support servo at 13 m/s
(docs/contact-model.md, "Spatial biped"). Tracking is critically damped at ``gains.swing_omega`` in
world coordinates, u = J_Fᵀ m_f (P̈* + ω²(P* − F) + 2ω(Ṗ* − Ḟ)), less the foot's velocity-product
acceleration J̇q̇ once it is set down (the leg's mass sits at O and at the foot; the legs are
weightless by gravity compensation).
"""

from __future__ import annotations

import math

import mujoco
import numpy as np

from legval.controllers.servo import ServoGains, mirror_sign, solve_3x3
from legval.controllers.walking import check_swing, regulate_switch
from legval.models.biped_3d import bind
from legval.theory import spatial_walking, standing, walking
from legval.theory.errors import SimulationDivergedError

#: length (s) of the swing foot's speed-up and slow-down at the ends of its path (:func:`_ramped`).
#: The foot lifts and lands at rest while the hip moves at v; over a ramp the hip gains on it by
#: ≈ 0.34·v·SWING_RAMP (the foot cruises at ≥ 2v: it covers two step lengths in one step). A
#: minimum-jerk path over the whole swing, slow at both ends, pulled the leg 51 mm (2.5 m/s) and
#: 29 mm (2 m/s) past its slide limit (docs/contact-model.md, "Spatial biped")
SWING_RAMP = 0.01


def cross3(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """a × b of two 3-vectors, shape (3,): numpy.cross's products and differences, in scalars.

    numpy.cross spends ~20 µs per call on axis handling, a fifth of a spatial servo step.
    """
    a0, a1, a2 = float(a[0]), float(a[1]), float(a[2])
    b0, b1, b2 = float(b[0]), float(b[1]), float(b[2])
    return np.array([a1 * b2 - a2 * b1, a2 * b0 - a0 * b2, a0 * b1 - a1 * b0])


def body_angle(model: mujoco.MjModel, data: mujoco.MjData) -> tuple[float, float]:
    """(θ, dθ/dt) of the torso from its z axis (along OC) projected on the plane Y-Z (rad, rad/s):
    θ = atan2(−z_Y, z_Z), the paper's angle."""
    return angle_from(data.xmat[bind(model).torso].reshape(3, 3), data.qvel[3:6])


def angle_from(rot: np.ndarray, wb: np.ndarray) -> tuple[float, float]:
    """:func:`body_angle` from the torso's rotation matrix ``rot`` (3, 3) and its body-frame
    angular velocity ``wb`` (3,) (rad/s)."""
    z0, z1, z2 = rot[:, 2].tolist()
    o0, o1, o2 = (rot @ wb).tolist()               # freejoint: angular velocity in the body frame
    zdot1, zdot2 = o2 * z0 - o0 * z2, o0 * z1 - o1 * z0     # (ω × z)_Y, (ω × z)_Z as cross3
    den = z1**2 + z2**2
    num = -zdot1 * z2 + z1 * zdot2
    rate = num / den if den != 0.0 else float(np.float64(num) / np.float64(den))
    return math.atan2(-z1, z2), rate


#: the body frame's z axis (along OC)
_EZ = np.array([0.0, 0.0, 1.0])


def _min_jerk(s: float) -> tuple[float, float, float]:
    """(σ, dσ/ds, d²σ/ds²) of the minimum-jerk blend σ(s) = 10s³ − 15s⁴ + 6s⁵ on [0, 1]."""
    if s <= 0.0:
        return 0.0, 0.0, 0.0
    if s >= 1.0:
        return 1.0, 0.0, 0.0
    return (s**3 * (10 - 15 * s + 6 * s * s), 30 * s * s * (1 - s) ** 2, 60 * s * (1 - s) * (1 - 2 * s))


def _ramped(s: float, e: float) -> tuple[float, float, float]:
    """(P, dP/ds, d²P/ds²) of a rest-to-rest blend on [0, 1] with a constant rate between two ramps
    of length e ≤ 1/2: dP/ds = σ(s/e)/(1 − e) on the first, 1/(1 − e) between, mirrored on the
    last (σ the minimum-jerk blend, so the acceleration is continuous). P(s/e) on the first ramp is
    e·Σ(s/e)/(1 − e) with Σ(x) = ∫₀ˣ σ = 2.5x⁴ − 3x⁵ + x⁶."""
    if s <= 0.0:
        return 0.0, 0.0, 0.0
    if s >= 1.0:
        return 1.0, 0.0, 0.0
    if s > 1.0 - e:
        p, dp, ddp = _ramped(1.0 - s, e)
        return 1.0 - p, dp, -ddp
    if s >= e:
        return (s - 0.5 * e) / (1.0 - e), 1.0 / (1.0 - e), 0.0
    x = s / e
    sig, dsig, _ = _min_jerk(x)
    return e * x**4 * (2.5 - 3 * x + x * x) / (1.0 - e), sig / (1.0 - e), dsig / (e * (1.0 - e))


class SpatialWalkingController:
    """Switching at θ = 0, servo-constrained support leg, foot-placing swing leg.

    Call :meth:`start` once at the initial switch state, then :meth:`control` after every
    ``mj_step1``. Attributes after a run: ``switch_times`` (s, θ = 0 at each hand-over, linearly
    extrapolated), ``switch_omega`` (rad/s), ``switch_c`` (first integral (1.4) of the old
    support's orbit), ``offsets`` (rad), ``placements`` (α planned for the next foot, units ρ),
    ``entries`` ((ξ, ξ') measured at each switch for the new stance), ``support``.
    """

    def __init__(self, model: mujoco.MjModel, params: standing.BipedParams, support: int,
                 entry_speed: float, gains: ServoGains | None = None, lead: float = 0.1,
                 clearance: float = 0.03, c_target: float | None = None, max_offset: float = 1e-3,
                 foot_radius: float | None = None, reach: float | None = None) -> None:
        """Args:
            model: a model from :func:`models.biped_3d.build` for ``params``.
            params: the biped (SI), j = 1.
            support: the initial support leg (2 if the body starts into θ > 0, else 1).
            entry_speed: the gait's hip speed dX/dt at the switches (m/s), from
                theory.spatial_walking.gait.
            gains: servo and swing gains (kp 1/s², kd 1/s, swing_omega rad/s).
            lead: how long before the predicted crossing the swing foot is down (s), > 0.
            clearance: swing foot lift (m), > 0.
            c_target: the first integral (1.4) to hold by switching-angle offsets; None: none.
            max_offset: the regulator's largest offset (rad).
            foot_radius: foot-sphere radius (m); default: read from the model.
            reach: the longest hip-to-foot-centre length (m) the swing leg may have at touchdown;
                default: the model's slide limit.
        """
        lead, clearance = check_swing(lead, clearance, "clearance")
        self.params = params
        self.model = model
        self.gains = ServoGains() if gains is None else gains
        self.support = support
        self.lead = lead
        self.clearance = clearance
        self.c_target = c_target
        self.max_offset = max_offset
        j, self.delta, self.h = params.nondimensional()
        spatial_walking.check_point_mass(j)
        self.T = params.time_scale
        self.entry_nd = entry_speed * self.T / params.rho          # ξ'* (per unit τ)
        b = bind(model)
        self.radius = float(model.geom_size[b.foot_geom[1]][0]) if foot_radius is None else foot_radius
        self._torso = b.torso
        self._shin = dict(b.shin_body)
        self._foot_site = dict(b.foot_site)
        self._c_site = b.c_site
        self._dofs = {k: list(v) for k, v in b.leg_dofs.items()}
        self._acts = {k: list(v) for k, v in b.leg_actuators.items()}
        self._dof_idx = {k: np.array(v) for k, v in self._dofs.items()}
        self._act_idx = {k: np.array(v) for k, v in self._acts.items()}
        self._m_foot = float(model.body_mass[self._shin[1]])
        self._stiffness = spatial_walking.StiffnessLaw(self.delta, self.h)  # δ, h checked once
        self._mg_rho = params.M * params.g / params.rho     # N/m per unit of the stiffness k
        self._data: mujoco.MjData | None = None
        self.theta = self.theta_dot = math.nan
        if reach is None:
            knee = b.knee_joint[1]
            reach = float(np.linalg.norm(model.site_pos[self._foot_site[1]]) + model.jnt_range[knee][1])
        self.reach = reach
        self._jac = np.zeros((3, model.nv))
        self._jdot = np.zeros((3, model.nv))
        self.switch_times: list[float] = []
        self.switch_omega: list[float] = []
        self.switch_c: list[float] = []
        self.offsets: list[float] = []
        self.placements: list[float] = []
        self.touchdown_leads: list[float] = []
        self.entries: list[tuple[float, float]] = []
        self.offset = 0.0
        self.t_next = math.inf
        self.u_ff: list[np.ndarray] = []
        self.u_total: list[np.ndarray] = []
        # the swing foot's path: (start, target) (m, world, as floats), lift and touchdown times (s)
        self._path: tuple[tuple[float, ...], tuple[float, ...], float, float] | None = None

    def _bind(self, data: mujoco.MjData) -> None:
        """Views of ``data``'s arrays, made once per MjData (each attribute access builds a new one)."""
        self._data = data
        self._ctrl, self._qpos, self._qvel, self._qacc = data.ctrl, data.qpos, data.qvel, data.qacc
        self._wb, self._acc_ang = data.qvel[3:6], data.qacc[3:6]
        self._rot = data.xmat[self._torso].reshape(3, 3)
        self._foot_xpos = {k: data.site_xpos[s] for k, s in self._foot_site.items()}
        self._c_xpos = data.site_xpos[self._c_site]

    # ------------------------------------------------------------------ measurements
    def support_point(self, data: mujoco.MjData, leg: int | None = None) -> np.ndarray:
        """The contact point S of a foot: the sphere's lowest point (world, m)."""
        k = self.support if leg is None else leg
        return data.site_xpos[self._foot_site[k]] - np.array([0.0, 0.0, self.radius])

    def ground_force(self, data: mujoco.MjData, theta: float, theta_dot: float) -> np.ndarray:
        """R = λ(C − S) (N) of the massless theory at the measured state on the current support."""
        if self._data is not data:
            self._bind(data)
        return self._ground_force(theta, theta_dot)[0]

    def _ground_force(self, theta: float, theta_dot: float) -> tuple[np.ndarray, tuple[float, float, float]]:
        """(R (3,) N, the support point S (m)) of :meth:`ground_force`, on floats (the operations of
        λ·(C − S) componentwise; λ = (Mg/ρ)·k, k by theory.spatial_walking.StiffnessLaw)."""
        s = mirror_sign(self.support)
        k = self._stiffness(s * theta, s * theta_dot * self.T)
        lam = self._mg_rho * k
        c, f = self._c_xpos.tolist(), self._foot_xpos[self.support].tolist()
        s_pt = (f[0], f[1], f[2] - self.radius)          # support_point's sphere bottom
        return np.array([lam * (c[i] - s_pt[i]) for i in range(3)]), s_pt

    # ------------------------------------------------------------------ switching and placement
    def start(self, data: mujoco.MjData, omega: float) -> None:
        """Plan the first stance from the state at t = data.time (a switch at θ = 0)."""
        self._plan(data, data.time, omega)

    def _plan(self, data: mujoco.MjData, t_sw: float, omega: float) -> None:
        """Predict the next crossing and the swing foot's placement from the new stance's entry."""
        rho, T = self.params.rho, self.T
        w = abs(omega) * T
        try:
            tau_k = walking.step_time(1.0, self.delta, self.h, w, unilateral=False)
            stance = spatial_walking.stance(self.delta, self.h, w, n=3)
        except ValueError:
            self.t_next = math.inf
            self._path = None
            return
        self.t_next = t_sw + tau_k * T
        s_pt = self.support_point(data)
        xi0 = (data.qpos[0] - s_pt[0]) / rho
        v0 = data.qvel[0] * T / rho
        P = stance.transfer
        xi_x = P[0, 0] * xi0 + P[0, 1] * v0
        v_x = P[1, 0] * xi0 + P[1, 1] * v0
        alpha = spatial_walking.placement_for_speed(P, v_x, self.entry_nd)
        self.entries.append((float(xi0), float(v0)))
        self.placements.append(alpha)
        swing = 2 if self.support == 1 else 1
        start = data.site_xpos[self._foot_site[swing]].copy()
        target = np.array([s_pt[0] + (xi_x + alpha) * rho, mirror_sign(swing) * self.params.d, self.radius])
        lead = self.touchdown_lead(alpha * rho, max(v_x, self.entry_nd) * rho / T)
        self.touchdown_leads.append(lead)
        self._path = (tuple(start.tolist()), tuple(target.tolist()), data.time,
                      max(self.t_next - lead, data.time + 1e-3))

    def touchdown_lead(self, ahead: float, speed: float) -> float:
        """How long before the predicted crossing the swing foot lands (s): ``lead``, or less where
        the hip, ``ahead`` (m) behind the placement at the crossing and moving at ``speed`` (m/s), is
        then too far behind for a leg of length ``reach``; 0 if even the crossing is out of reach."""
        p = self.params
        a_reach = math.sqrt(max(self.reach**2 - p.d**2 - (p.H - self.radius) ** 2, 0.0))
        if speed <= 0.0:
            return self.lead
        return max(0.0, min(self.lead, (a_reach - ahead) / speed - 0.5 * SWING_RAMP))

    def _regulate(self, theta_f: float, omega_f: float) -> float:
        """The first integral (1.4) of the old support's orbit at the switch; sets the next offset
        (deadbeat on c, as controllers.walking)."""
        c, self.offset = regulate_switch(theta_f, omega_f * self.T, 1.0, self.delta, self.h,
                                         c_target=self.c_target, max_offset=self.max_offset,
                                         offset=self.offset)
        return c

    # ------------------------------------------------------------------ the legs
    def _swing_target(self, t: float) -> tuple[list[float], list[float], list[float]]:
        """The swing foot's path point, velocity and acceleration at ``t`` (m, m/s, m/s², world),
        each as three floats (the per-component arithmetic of the vector form)."""
        start, target, t0, t1 = self._path
        diff = [b - a for a, b in zip(start, target, strict=True)]
        s = (t - t0) / (t1 - t0)
        span = t1 - t0
        sig, dsig, ddsig = _ramped(s, min(0.5, SWING_RAMP / span))
        span2 = span**2
        pos = [a + d * sig for a, d in zip(start, diff, strict=True)]
        vel = [d * dsig / span for d in diff]
        acc = [d * ddsig / span2 for d in diff]
        if 0.0 < s < 1.0:                                   # the lift: clearance·sin²(πs)
            pos[2] += self.clearance * math.sin(math.pi * s) ** 2
            vel[2] += self.clearance * math.pi * math.sin(2 * math.pi * s) / span
            acc[2] += self.clearance * 2 * math.pi**2 * math.cos(2 * math.pi * s) / span2
        return pos, vel, acc

    def _swing_ctrl(self, model: mujoco.MjModel, data: mujoco.MjData, leg: int) -> np.ndarray:
        """The swing leg's three ctrl (called by :meth:`control`, which has bound ``data``)."""
        mujoco.mj_jacSite(model, data, self._jac, None, self._foot_site[leg])
        foot = self._foot_xpos[leg]
        qvel = self._qvel
        foot_v = (self._jac @ qvel).tolist()
        x = foot.tolist()
        if self._path is None:
            pos, vel, acc = x, [0.0] * 3, [0.0] * 3
        else:
            pos, vel, acc = self._swing_target(data.time)
            if data.time >= self._path[3]:
                # set down: the foot's acceleration is J q̈ + J̇ q̇, and J̇ q̇, its centripetal
                # acceleration about the moving hip (12 m/s² up at 2.5 m/s), is taken off the target;
                # left in, it lifted the resting foot 70 µm in 7 ms (towards J̇q̇/ω² = 3.4 mm)
                mujoco.mj_jacDot(model, data, self._jdot, None, foot, self._shin[leg])
                acc = [a - b for a, b in zip(acc, (self._jdot @ qvel).tolist(), strict=True)]
        w = self.gains.swing_omega
        ww, w2, m = w * w, 2 * w, self._m_foot
        force = np.array([m * (acc[i] + ww * (pos[i] - x[i]) + w2 * (vel[i] - foot_v[i])) for i in range(3)])
        return self._jac[:, self._dof_idx[leg]].T @ force

    def _pitch_terms(self, data: mujoco.MjData) -> tuple[float, float, float, np.ndarray]:
        """p = (C − O)_X, ṗ, the p̈ offset and ∂p̈/∂α_body (3,) for the body-frame angular
        acceleration α (called by :meth:`control`, which has bound ``data``)."""
        rho = self.params.rho
        rot, wb = self._rot, self._wb
        ez = _EZ
        w_ez = cross3(wb, ez)
        p = float(rho * rot[0, 2])
        pdot = float(rho * (rot @ w_ez)[0])
        bias = float(rho * (rot @ cross3(wb, w_ez))[0])
        # p̈ = ρ [R (α × e_z)]_X + bias, linear in α: row = ρ R[0] · (α × e_z) = ρ (e_z × R[0]) · α
        row = rho * cross3(ez, rot[0])
        return p, pdot, bias, row

    def _targets(self, bias: float, row: np.ndarray) -> tuple[float, float, float]:
        """(Ö_Y, Ö_Z, p̈) from qacc, p̈ = bias + row·α (:meth:`_pitch_terms`)."""
        acc = self._qacc
        return float(acc[1]), float(acc[2]), bias + float(row @ self._acc_ang)

    def control(self, model: mujoco.MjModel, data: mujoco.MjData) -> None:
        """Hand over at the θ = 0 crossing, time the swing leg, apply the support servo.

        Sets ``theta``, ``theta_dot`` (the measured body angle, rad, rad/s) and ``data.ctrl``. The
        small vectors are handled as floats and the 3×3 solve is :func:`solve_3x3`, with the
        operations of the vector form: the controls are its own to the last bit.
        """
        if self._data is not data:
            self._bind(data)
        theta, theta_dot = angle_from(self._rot, self._wb)
        self.theta, self.theta_dot = theta, theta_dot
        s = mirror_sign(self.support)
        if s * theta_dot > 0 and s * (theta + 0.5 * theta_dot * model.opt.timestep) > self.offset:
            t_sw = data.time - theta / theta_dot if theta_dot != 0 else data.time
            self.offsets.append(self.offset)
            self.switch_c.append(self._regulate(s * theta, s * theta_dot))
            self.support = 2 if self.support == 1 else 1
            self.switch_times.append(t_sw)
            self.switch_omega.append(theta_dot)
            self._plan(data, t_sw, theta_dot)
        sup = self.support
        swing = 2 if sup == 1 else 1
        ctrl, qpos, qvel = self._ctrl, self._qpos, self._qvel
        ctrl[:] = 0.0
        ctrl[self._act_idx[swing]] = self._swing_ctrl(model, data, swing)
        r_force, s_pt = self._ground_force(theta, theta_dot)
        mujoco.mj_jac(model, data, self._jac, None, np.array(s_pt), self._shin[sup])
        u_ff = -self._jac[:, self._dof_idx[sup]].T @ r_force
        acts = self._acts[sup]
        ctrl[self._act_idx[sup]] = u_ff
        p, pdot, bias, row = self._pitch_terms(data)
        forward, stage = mujoco.mj_forwardSkip, mujoco.mjtStage.mjSTAGE_VEL
        forward(model, data, stage, 1)
        a0 = self._targets(bias, row)
        response = [[0.0] * 3 for _ in range(3)]
        for col, act in enumerate(acts):
            ctrl[act] += 1.0
            forward(model, data, stage, 1)
            for i, a in enumerate(self._targets(bias, row)):
                response[i][col] = a - a0[i]
            ctrl[act] -= 1.0
        g = self.gains
        err = (float(qpos[1]), float(qpos[2]) - self.params.H, float(p))
        rate = (float(qvel[1]), float(qvel[2]), float(pdot))
        rhs = [-g.kp * err[i] - g.kd * rate[i] - a0[i] for i in range(3)]
        try:
            du = solve_3x3(response, rhs)
        except np.linalg.LinAlgError as exc:
            raise SimulationDivergedError(
                f"spatial servo: the support actuators' response is singular at t={data.time:.6f} s "
                "(the support foot has no contact?)") from exc
        total = u_ff + np.array(du)
        ctrl[self._act_idx[sup]] = total
        self.u_ff.append(u_ff)
        self.u_total.append(total)

    def reset(self) -> None:
        """Forget the records of the controls so far: the torques, the switches and the placements
        (after the pre-load's trial controls and before the run)."""
        for record in (self.switch_times, self.switch_omega, self.switch_c, self.offsets, self.placements,
                       self.touchdown_leads, self.entries, self.u_ff, self.u_total):
            record.clear()

    def feedback_share(self) -> float:
        """rms(feedback)/rms(total) of the support actuators' ctrl over the run (each column
        scaled by its own rms total, so hip torques and leg forces weigh alike) (-)."""
        if not self.u_total:
            return float("nan")
        ff, tot = np.asarray(self.u_ff), np.asarray(self.u_total)
        scale = np.sqrt(np.mean(tot**2, axis=0))
        scale[scale == 0] = 1.0
        return float(np.sqrt(np.mean(((tot - ff) / scale) ** 2)))
