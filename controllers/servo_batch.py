"""The servo-constraint law (1.7) of :class:`~legval.controllers.servo.StandingServo`, for K robots.

:class:`BatchServo` computes, from K states at once, the feed-forward support torques of the
massless-leg theory, the swing leg's PD torques and the hip point's target acceleration; the
batched runner :func:`legval.sim.biped_batch.run_batch` steps K MuJoCo bipeds with it. Shapes:
``Q`` (K, nq), ``V`` (K, nv), ``B`` (K, nv) bias forces; SI units throughout.
"""

from __future__ import annotations

import mujoco
import numpy as np

from legval.controllers.servo import StandingServo, hip_ctrl_from_body_torque
from legval.models.biped import bind
from legval.theory import standing
from legval.theory.errors import InvalidParameterError


class BatchServo:
    """The :class:`~legval.controllers.servo.StandingServo` law (support leg 1) for K robots at once."""

    def __init__(self, model: mujoco.MjModel, params: standing.BipedParams, servo: StandingServo) -> None:
        """Args: the model, the biped and a ``StandingServo`` of that model (gains, swing targets)."""
        if servo.support != 1:
            raise InvalidParameterError("BatchServo supports support leg 1 (the standing experiment)")
        self.params, self.servo = params, servo
        self.j, self.delta, self.h = params.nondimensional()
        self.T = params.time_scale
        b, names = bind(model), ("body_y", "body_z", "theta", "hip1", "hip2", "knee2")
        self.q = {n: b.qpos[n] for n in names}
        self.dof = {n: b.dof[n] for n in names}
        self.sup = np.array(servo.support_actuators)
        self.swing = np.array(servo.swing_actuators)
        self.mg = params.M * params.g

    def feedforward(self, Q: np.ndarray, V: np.ndarray) -> np.ndarray:
        """(K, 2) support ctrl of the massless-leg theory (as ``StandingServo.feedforward``)."""
        th = Q[:, self.q["theta"]]
        w = V[:, self.dof["theta"]] * self.T  # θ' = T·dθ/dt (1.1)
        j, d, h = self.j, self.delta, self.h
        q = standing.hip_torque(th, w, j, d, h)
        r_y = standing.horizontal_reaction(th, w, j, d, h)
        r_z = standing.vertical_reaction(th, w, j, d, h)
        phi = th + Q[:, self.q["hip1"]]
        knee = -self.mg * (r_y * np.sin(phi) - r_z * np.cos(phi))
        return np.stack([hip_ctrl_from_body_torque(np.asarray(q), self.params), knee], axis=1)

    def swing_ctrl(self, Q: np.ndarray, V: np.ndarray, B: np.ndarray) -> np.ndarray:
        """(K, 2) swing-leg ctrl: PD on its absolute angle and length with bias compensation."""
        s = self.servo
        (kp_h, kd_h), (kp_s, kd_s) = s.swing_gains
        d_h, d_s = self.dof["hip2"], self.dof["knee2"]
        phi = Q[:, self.q["theta"]] + Q[:, self.q["hip2"]]
        phi_dot = V[:, self.dof["theta"]] + V[:, d_h]
        u_h = B[:, d_h] - kp_h * (phi - s.swing_phi) - kd_h * phi_dot
        u_s = B[:, d_s] - kp_s * (Q[:, self.q["knee2"]] - s.swing_s) - kd_s * V[:, d_s]
        return np.stack([u_h, u_s], axis=1)

    def target(self, Q: np.ndarray, V: np.ndarray) -> np.ndarray:
        """(K, 2) target hip-point acceleration −kp·ΔO − kd·Ȯ (m/s²)."""
        g = self.servo.gains
        iy, iz = self.q["body_y"], self.q["body_z"]
        off = Q[:, [iy, iz]] - self.servo.hip_ref
        return -g.kp * off - g.kd * V[:, [self.dof["body_y"], self.dof["body_z"]]]
