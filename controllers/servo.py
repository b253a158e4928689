"""Servo-constraint controller of the biped (Beletsky & Golubitskaya, eq. (1.7)).

The support leg's hip O and foot S must stay fixed. The controller applies

* feedforward: the hip torque of (1.7) and the leg-length force of the massless leg, both
  computed by :mod:`legval.theory.standing` from the measured (θ, θ');
* feedback: the correction that makes the hip point O accelerate as Ö = −kp·ΔO − kd·Ȯ
  (Cartesian stabilization of O, docs/contact-model.md, "Biped"). Each step the two
  support actuators (hip torque, leg force) are solved from MuJoCo's own constrained response
  (two extra acceleration-stage evaluations, exact because the response is affine in ctrl while
  the contact stays in the interior of the friction cone).

The feedback's share of the hip torque measures how well (1.7) holds in the simulation.

Sign conventions, converted only in :func:`hip_ctrl_from_body_torque`: theory.standing.hip_torque
returns q, the torque on the BODY (counter-clockwise about +X, units Mgρ); MuJoCo's hip actuator
puts +u on the leg (child) and −u on the body (parent), so u = −q·Mgρ. (The printed q of (1.5)
and (1.7) is the torque on the leg, so u = +q_printed·Mgρ; docs/errata.md.)

Support on leg 2 (the foot at −d, used when walking) is the mirror image Y → −Y, θ → −θ.
"""

from __future__ import annotations

import dataclasses
import math

import mujoco
import numpy as np

from legval.models.biped import bind
from legval.theory import standing
from legval.theory.errors import InvalidParameterError, SimulationDivergedError

_STAGE_VEL = mujoco.mjtStage.mjSTAGE_VEL


def hip_ctrl_from_body_torque(q_body: float, params: standing.BipedParams) -> float:
    """The hip actuator's ctrl (N·m, +u on the leg) for a nondimensional torque q on the body."""
    return -q_body * params.M * params.g * params.rho


def mirror_sign(support: int) -> float:
    """+1 for the foot at +d (leg 1), −1 for its mirror image at −d (leg 2)."""
    if support not in (1, 2):
        raise InvalidParameterError(f"support leg must be 1 or 2; got {support!r}")
    return 1.0 if support == 1 else -1.0


def predicted_support(params: standing.BipedParams, theta: float, omega: float, support: int = 1
                      ) -> tuple[float, float, float]:
    """Theory at the measured state, for the support foot ``support``.

    Args:
        params: the biped (SI).
        theta: body angle θ (rad, paper's convention).
        omega: dθ/dt (rad/s).
        support: 1 (foot at +d) or 2 (foot at −d, the mirror image).

    Returns:
        (q, R_y, R_z): hip torque on the body (units Mgρ) and ground force on the foot (units Mg),
        from (1.7) (corrected sign) and (1.6)/(1.8), R_y along +Y.
    """
    return _support(standing.SupportLaw(*params.nondimensional()), params.time_scale, theta, omega, support)


def _support(law: standing.SupportLaw, time_scale: float, theta: float, omega: float, support: int
             ) -> tuple[float, float, float]:
    """:func:`predicted_support` with the law and the time scale (s per unit τ) given."""
    s = mirror_sign(support)
    q, r_y, r_z = law(s * theta, s * omega * time_scale)
    return s * q, s * r_y, r_z


def solve_2x2(a00: float, a01: float, a10: float, a11: float, b0: float, b1: float
              ) -> tuple[float, float]:
    """x of [[a00, a01], [a10, a11]]·x = (b0, b1) by LU with partial pivoting, in scalars.

    The operations of LAPACK's dgesv for n = 2 (pivot on the larger |a_i0|, scale by the
    pivot's reciprocal, substitute forward then backward): it gives numpy.linalg.solve's result
    (tests/controllers/test_servo.py) at a tenth of its per-call overhead, which dominates a 2×2
    solve in a servo step.

    Raises:
        numpy.linalg.LinAlgError: a zero pivot (the matrix is singular), as numpy.linalg.solve.
    """
    if abs(a10) > abs(a00):
        a00, a01, a10, a11, b0, b1 = a10, a11, a00, a01, b1, b0
    if a00 == 0.0:
        raise np.linalg.LinAlgError("Singular matrix")
    l10 = a10 * (1.0 / a00)
    u11 = a11 - l10 * a01
    if u11 == 0.0:
        raise np.linalg.LinAlgError("Singular matrix")
    x1 = (b1 - l10 * b0) / u11
    return (b0 - a01 * x1) / a00, x1


def solve_3x3(a: np.ndarray, b: np.ndarray) -> tuple[float, float, float]:
    """x of a·x = b for a 3×3 ``a`` and a 3-vector ``b``, as numpy.linalg.solve gives it, in scalars.

    The operations of numpy's LAPACK (OpenBLAS) for n = 3: LU with partial pivoting, left-looking
    (each column is pivoted, updated by the factors so far — the last pivot as b₂ − (l₂₀u₀₂ + l₂₁u₁₂)
    — and scaled by its pivot's reciprocal), then forward and backward substitution column by
    column. tests/controllers/test_servo.py checks the bits against numpy.linalg.solve; a spatial
    servo step calls it once, where numpy's argument handling costs more than the solve.

    Raises:
        numpy.linalg.LinAlgError: a zero pivot (the matrix is singular), as numpy.linalg.solve.
    """
    (a00, a01, a02), (a10, a11, a12), (a20, a21, a22) = (
        (float(a[i][0]), float(a[i][1]), float(a[i][2])) for i in range(3))
    b0, b1, b2 = float(b[0]), float(b[1]), float(b[2])
    # column 0: pivot on the largest |a_i0| (the first of equals)
    if abs(a10) > abs(a00) and abs(a10) >= abs(a20):
        a00, a01, a02, a10, a11, a12, b0, b1 = a10, a11, a12, a00, a01, a02, b1, b0
    elif abs(a20) > abs(a00) and abs(a20) > abs(a10):
        a00, a01, a02, a20, a21, a22, b0, b2 = a20, a21, a22, a00, a01, a02, b2, b0
    if a00 == 0.0:
        raise np.linalg.LinAlgError("Singular matrix")
    r = 1.0 / a00
    l10, l20 = a10 * r, a20 * r
    # column 1
    u11, t21 = a11 - l10 * a01, a21 - l20 * a01
    if abs(t21) > abs(u11):
        u11, t21, l10, l20, a12, a22, b1, b2 = t21, u11, l20, l10, a22, a12, b2, b1
    if u11 == 0.0:
        raise np.linalg.LinAlgError("Singular matrix")
    l21 = t21 * (1.0 / u11)
    # column 2
    u12 = a12 - l10 * a02
    u22 = a22 - (l20 * a02 + l21 * u12)
    if u22 == 0.0:
        raise np.linalg.LinAlgError("Singular matrix")
    # forward (unit lower), then backward substitution
    y1 = b1 - b0 * l10
    y2 = (b2 - b0 * l20) - y1 * l21
    x2 = y2 / u22
    y0, y1 = b0 - x2 * a02, y1 - x2 * u12
    x1 = y1 / u11
    return (y0 - x1 * a01) / a00, x1, x2


@dataclasses.dataclass(frozen=True)
class ServoGains:
    """Feedback gains.

    Attributes:
        kp: stiffness of the hip point's target acceleration Ö = −kp·ΔO − kd·Ȯ (1/s²).
        kd: damping of that target (1/s).
        swing_omega: natural frequency of the swing leg's PD on its absolute angle and length
            (rad/s, critically damped, with gravity/bias compensation).
    """

    kp: float = 1e4
    kd: float = 200.0
    swing_omega: float = 60.0


class StandingServo:
    """Servo constraint on one support leg; the other leg is held retracted.

    Call :meth:`control` after ``mj_step1`` (positions and velocities computed); it sets
    ``data.ctrl`` and records the feedforward and total hip torque of the step.
    """

    def __init__(self, model: mujoco.MjModel, params: standing.BipedParams, support: int = 1,
                 gains: ServoGains | None = None, hip_ref: tuple[float, float] = (0.0, 0.0),
                 swing_retract: float = 0.03) -> None:
        """Args:
            model: a model from :func:`legval.models.biped.build` for ``params``.
            params: the biped (SI).
            support: the support leg, 1 (foot at +d) or 2 (foot at −d).
            gains: feedback gains.
            hip_ref: the hip point's reference displacement (body_y, body_z) (m); (0, 0) is O = (0, H).
            swing_retract: how much shorter than L0 the swing leg is held (m).
        """
        self.params = params
        self.support = support
        self.gains = ServoGains() if gains is None else gains
        self.hip_ref = np.asarray(hip_ref, float)
        swing = 2 if support == 1 else 1
        self._sign = mirror_sign(support)
        self._law = standing.SupportLaw(*params.nondimensional())
        self._time_scale = params.time_scale
        b = bind(model)
        self._q = {name: b.qpos[name] for name in ("body_y", "body_z", "theta")}
        self.support_actuators = (b.actuator[f"hip{support}"], b.actuator[f"knee{support}"])
        self.swing_actuators = (b.actuator[f"hip{swing}"], b.actuator[f"knee{swing}"])
        self._swing_q = (b.qpos[f"hip{swing}"], b.qpos[f"knee{swing}"])
        self._sup_q = (b.qpos[f"hip{support}"], b.qpos[f"knee{support}"])
        self._swing_dof = (b.dof[f"hip{swing}"], b.dof[f"knee{swing}"])
        phi0 = math.atan2(params.d, params.H - model.geom_size[b.foot_geom[support]][0])
        self.swing_phi = -self._sign * phi0  # the swing leg's absolute angle target (rad)
        self.swing_s = -swing_retract  # slide target (m)
        length = float(-model.geom_pos[b.foot_geom[swing]][2])
        half = 0.5 * params.leg_mass_kg
        inertia_hip = half * length ** 2 + 2 * float(model.body_inertia[b.leg_body[swing]][0])
        w = self.gains.swing_omega
        self.swing_gains = ((inertia_hip * w * w, 2 * inertia_hip * w), (half * w * w, 2 * half * w))
        self.u_ff: list[float] = []
        self.u_total: list[float] = []
        self._iy, self._iz, self._ith = self._q["body_y"], self._q["body_z"], self._q["theta"]
        self._mg = params.M * params.g
        self._data: mujoco.MjData | None = None

    def _bind(self, data: mujoco.MjData) -> None:
        """Views of ``data``'s arrays, made once per MjData (each attribute access builds a new one)."""
        self._data = data
        self._ctrl, self._qpos, self._qvel, self._qacc = data.ctrl, data.qpos, data.qvel, data.qacc
        self._bias, self._gcomp = data.qfrc_bias, data.qfrc_gravcomp

    def feedforward(self, model: mujoco.MjModel, data: mujoco.MjData) -> tuple[float, float]:
        """(hip ctrl N·m, knee ctrl N) of the massless-leg theory at the measured state."""
        if self._data is not data:
            self._bind(data)
        qpos = self._qpos
        theta = float(qpos[self._ith])
        omega = float(self._qvel[self._ith])
        try:
            q, r_y, r_z = _support(self._law, self._time_scale, theta, omega, self.support)
        except InvalidParameterError as exc:   # Φ(θ) = 0: the constraint cannot be kept
            raise SimulationDivergedError(f"servo at t={data.time:.6f} s: {exc}") from exc
        phi = theta + float(qpos[self._sup_q[0]])
        mg = self._mg
        # massless shin in equilibrium: ground force R on the foot plus f along e = (sin phi, -cos phi)
        knee = -mg * (r_y * math.sin(phi) - r_z * math.cos(phi))
        return hip_ctrl_from_body_torque(q, self.params), knee

    def _swing(self, data: mujoco.MjData) -> tuple[float, float]:
        """The swing leg's (hip, knee) ctrl (called by :meth:`control` after :meth:`feedforward`
        has bound ``data``)."""
        qpos, qvel = self._qpos, self._qvel
        theta = float(qpos[self._ith])
        (kp_h, kd_h), (kp_s, kd_s) = self.swing_gains
        i_h, i_s = self._swing_q
        d_h, d_s = self._swing_dof
        phi = theta + float(qpos[i_h])
        phi_dot = float(qvel[self._ith]) + float(qvel[d_h])
        # bias = Coriolis + gravity; gravity compensation (gravcomp) already cancels the weight
        bias, gcomp = self._bias, self._gcomp
        u_h = (float(bias[d_h]) - float(gcomp[d_h])) - kp_h * (phi - self.swing_phi) - kd_h * phi_dot
        u_s = ((float(bias[d_s]) - float(gcomp[d_s])) - kp_s * (float(qpos[i_s]) - self.swing_s)
               - kd_s * float(qvel[d_s]))
        return u_h, u_s

    def control(self, model: mujoco.MjModel, data: mujoco.MjData) -> None:
        """Set ``data.ctrl`` for this step (after ``mj_step1``).

        Scalar arithmetic on MjData views, in the order of the vector form (feedforward and swing
        ctrl, Ö under them, its response to +1 on each support actuator, one 2×2 solve by
        :func:`solve_2x2`): the controls are those of that form to the last bit, at a fraction of
        its per-step overhead.
        """
        ff_h, ff_k = self.feedforward(model, data)
        ctrl, qacc = self._ctrl, self._qacc
        (sw_h, sw_k), (sp_h, sp_k) = self.swing_actuators, self.support_actuators
        ctrl[:] = 0.0
        ctrl[sw_h], ctrl[sw_k] = self._swing(data)
        ctrl[sp_h], ctrl[sp_k] = ff_h, ff_k
        iy, iz = self._iy, self._iz
        forward = mujoco.mj_forwardSkip
        forward(model, data, _STAGE_VEL, 1)
        a0y, a0z = float(qacc[iy]), float(qacc[iz])
        columns = []  # the response of (Öy, Öz) to +1 on the hip, then on the knee
        for act in (sp_h, sp_k):
            ctrl[act] += 1.0
            forward(model, data, _STAGE_VEL, 1)
            columns.append((float(qacc[iy]) - a0y, float(qacc[iz]) - a0z))
            ctrl[act] -= 1.0
        qpos, qvel = self._qpos, self._qvel
        kp, kd = self.gains.kp, self.gains.kd
        ref_y, ref_z = self.hip_ref.tolist()
        ty = -kp * (float(qpos[iy]) - ref_y) - kd * float(qvel[iy])
        tz = -kp * (float(qpos[iz]) - ref_z) - kd * float(qvel[iz])
        (r00, r10), (r01, r11) = columns
        try:
            du_h, du_k = solve_2x2(r00, r01, r10, r11, ty - a0y, tz - a0z)
        except np.linalg.LinAlgError as exc:
            raise SimulationDivergedError(
                f"servo: the hip point's response to the support actuators is singular at t={data.time:.6f} s"
                " (the support foot has no contact?)") from exc
        total_h, total_k = ff_h + float(du_h), ff_k + float(du_k)
        ctrl[sp_h], ctrl[sp_k] = total_h, total_k
        self.u_ff.append(ff_h)
        self.u_total.append(total_h)

    def reset(self) -> None:
        """Forget the recorded torques (after a trial control, e.g. the pre-load search)."""
        self.u_ff.clear()
        self.u_total.clear()

    def feedback_share(self) -> float:
        """rms(hip feedback) / rms(hip total torque) over the steps so far (-)."""
        ff, tot = np.asarray(self.u_ff), np.asarray(self.u_total)
        if tot.size == 0:
            return float("nan")
        return float(np.sqrt(np.mean((tot - ff) ** 2)) / np.sqrt(np.mean(tot ** 2)))
