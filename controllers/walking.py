"""Two-leg switching controller for walking in place (Beletsky & Golubitskaya, seed 001, §5).

The support is on the side the body leans to: leg 1 (foot at +d) while θ < 0, leg 2 (foot at −d)
while θ > 0, i.e. y_s = −δ·sign θ (theory.walking; the printed "δ sign θ" has the wrong sign,
docs/errata.md). The servo constraint (controllers.servo.StandingServo: feedforward (1.7) plus
Cartesian stabilization of the hip point O) runs on the support leg; the other leg swings:

* it is held retracted (``retract`` shorter than L0) at the absolute angle that puts its foot
  over the mirrored foot point, by the servo's gravity-compensated PD;
* ``lead`` seconds before the predicted crossing θ = 0 its length target becomes L0 (foot just
  touching the mirrored point), so it touches down shortly before the crossing (brief double
  support);
* at the first control step with θ past 0 the servo constraint is handed over to it and the old
  support leg becomes the swing leg (retracted at once).

The predicted crossing time is taken at each switch from the measured switching speed:
t_next = t_switch + τ_k(ω)·T with τ_k the step time of the glued orbit (theory.walking.step_time)
and T the time scale of (1.1). No amplitude regulation: the controller adds no torque beyond
the servo's own O-stabilization feedback (its share is reported by the servos).
"""

from __future__ import annotations

import math

import mujoco

from controllers.servo import ServoGains, StandingServo
from models.biped import qpos_index
from theory import standing, walking


class WalkingController:
    """Support switching at θ = 0 with a servo-constrained support leg and a timed swing leg.

    Call :meth:`control` after ``mj_step1``. Attributes after a run: ``switch_times`` (s, the
    control-step times of each hand-over, linearly interpolated to θ = 0), ``switch_omega`` (rad/s,
    dθ/dt at each switch), ``support`` (the current support leg, 1 or 2).
    """

    def __init__(self, model: mujoco.MjModel, params: standing.BipedParams, support: int,
                 gains: ServoGains | None = None, lead: float = 0.1, retract: float = 0.03) -> None:
        """Args:
            model: a model from :func:`models.biped.build` for ``params``.
            params: the biped (SI).
            support: the initial support leg: 2 if the body starts into θ > 0, else 1.
            gains: the servo's feedback gains (both legs).
            lead: how long before the predicted crossing the swing leg is extended (s), > 0.
            retract: how much shorter than L0 the swing leg is held (m), > 0.
        """
        self.params = params
        self.servos = {k: StandingServo(model, params, support=k, gains=gains, swing_retract=retract)
                       for k in (1, 2)}
        self.support = support
        self.lead = lead
        self.retract = retract
        self._ith = qpos_index(model, "theta")
        self._jdh = params.nondimensional()
        self.switch_times: list[float] = []
        self.switch_omega: list[float] = []
        self.t_next = math.inf
        self._prev: tuple[float, float] | None = None

    def predict_next(self, t_switch: float, omega: float) -> None:
        """Set the predicted time (s) of the next crossing from a switch at ``t_switch`` with
        dθ/dt = ``omega`` (rad/s): t_switch + τ_k·T (two-sided glued orbit; an orbit outside the
        region of controllability still gets a prediction — the simulation then shows the fall)."""
        j, delta, h = self._jdh
        scale = self.params.time_scale
        try:
            tau_k = walking.step_time(j, delta, h, omega * scale, unilateral=False)
        except ValueError:
            self.t_next = math.inf
            return
        self.t_next = t_switch + tau_k * scale

    def control(self, model: mujoco.MjModel, data: mujoco.MjData) -> None:
        """Hand over at the θ = 0 crossing, time the swing leg, and apply the support servo."""
        theta = float(data.qpos[self._ith])
        omega = float(data.qvel[self._ith])
        crossed = (self.support == 1 and theta > 0) or (self.support == 2 and theta < 0)
        if crossed:
            t0, th0 = self._prev if self._prev is not None else (data.time, theta)
            frac = th0 / (th0 - theta) if th0 != theta else 1.0
            t_sw = t0 + frac * (data.time - t0)
            self.support = 2 if self.support == 1 else 1
            self.switch_times.append(t_sw)
            self.switch_omega.append(omega)
            self.predict_next(t_sw, omega)
        self._prev = (data.time, theta)
        servo = self.servos[self.support]
        servo.swing_s = 0.0 if data.time >= self.t_next - self.lead else -self.retract
        servo.control(model, data)

    def feedback_share(self) -> float:
        """rms(hip feedback)/rms(hip total) over both legs' support phases (-)."""
        num = den = 0.0
        for s in self.servos.values():
            for ff, tot in zip(s.u_ff, s.u_total, strict=True):
                num += (tot - ff) ** 2
                den += tot**2
        return math.sqrt(num / den) if den > 0 else float("nan")
