"""Two-leg switching controller for walking in place (Beletsky & Golubitskaya, §5).

The support is on the side the body leans to: leg 1 (foot at +d) while θ < 0, leg 2 (foot at −d)
while θ > 0, i.e. y_s = −δ·sign θ (theory.walking; the printed "δ sign θ" has the wrong sign,
docs/errata.md). The servo constraint (controllers.servo.StandingServo: feedforward (1.7) plus
Cartesian stabilization of the hip point O) runs on the support leg; the other leg swings:

* it is held retracted (``retract`` shorter than L0) at the absolute angle that puts its foot
  over the mirrored foot point, by the servo's gravity-compensated PD;
* ``lead`` seconds before the predicted crossing θ = 0 its length target becomes L0 (foot just
  touching the mirrored point), so it touches down shortly before the crossing (brief double
  support);
* at the control step nearest to the crossing (θ + ω·dt/2 past the switching angle, so the
  hand-over is at most dt/2 early or late, without bias) the servo constraint is handed over to
  it and the old support leg becomes the swing leg (retracted at once).

The predicted crossing time is taken at each switch from the measured switching speed:
t_next = t_switch + τ_k(ω)·T with τ_k the step time of the glued orbit (theory.walking.step_time)
and T the time scale of (1.1).

Amplitude regulation (optional, ``regulate=True``): the soft contact, the light but not massless
legs and the discrete hand-over change the first integral c = (Φθ')² − F(θ) (1.4) a little at
every switch, so an unregulated walk drifts in amplitude (measured up to 1.6 % in θ' over 22
switches). The regulator adds no torque: it moves the switching angle by a small offset ε (at
most ``max_offset``). Switching at θ = ε on the old foot instead of θ = 0 changes c by
Δc/c = 4δε(j − θ'²)/((j + h)θ'²) (first order in ε, from (1.4) on both feet), so each switch
sets ε = −(c/c_target − 1)/(that sensitivity): a one-step (deadbeat) correction of the error
measured at that switch, memoryless (an integral term overshot: the switching angle is quantized
to ω·dt/2, which makes the measured c noisy by a few 1e-3). A steady loss per step remains as a
residual error of that size.
"""

from __future__ import annotations

import math

import mujoco

from legval.controllers.servo import ServoGains, StandingServo, mirror_sign
from legval.models.biped import bind
from legval.theory import standing, validate, walking

#: the longest swing lead (s) and retraction (m): a step of the papers' bodies lasts a few tenths
#: of a second and their legs are tens of centimetres long
MAX_LEAD = 10.0
MAX_RETRACT = 1.0


def check_swing(lead: object, retract: object, retract_name: str = "retract") -> tuple[float, float]:
    """``lead`` (s) and ``retract`` (m; the spatial walk's ``clearance``) as floats: finite, > 0,
    at most :data:`MAX_LEAD`, :data:`MAX_RETRACT`."""
    return (validate.real("lead", lead, lo=0.0, lo_open=True, hi=MAX_LEAD, unit="s"),
            validate.real(retract_name, retract, lo=0.0, lo_open=True, hi=MAX_RETRACT, unit="m"))


def regulate_switch(theta_f: float, w: float, j: float, delta: float, h: float, *, c_target: float | None,
                    max_offset: float, offset: float) -> tuple[float, float]:
    """The first integral c of (1.4) of the old support's orbit at a switch (θ_f, w = θ' in
    nondimensional time) and the switching-angle offset for the next step: deadbeat on c,
    ε = −(c/c_target − 1)/(Δc/c per rad), clamped to ±``max_offset`` (``offset`` is kept where there is
    no target, w = 0 or the sensitivity is not positive). Returns (c, offset)."""
    c = float(standing.first_integral(theta_f, w, j, delta, h))
    if c_target is not None and w != 0:
        sens = 4 * delta * (j - w * w) / ((j + h) * w * w)      # Δc/c per rad of switching angle
        eps = -(c / c_target - 1.0) / sens if sens > 0 else 0.0
        offset = max(-max_offset, min(max_offset, eps))
    return c, offset

class WalkingController:
    """Support switching at θ = 0 with a servo-constrained support leg and a timed swing leg.

    Call :meth:`control` after ``mj_step1``. Attributes after a run: ``switch_times`` (s, the
    times of θ = 0 at each hand-over, linearly extrapolated from the hand-over step),
    ``switch_omega`` (rad/s, dθ/dt at each switch), ``switch_c`` (the first integral (1.4) of the
    old support's orbit at each switch), ``offsets`` (rad, the switching angle used at each
    switch, in the old foot's frame), ``support`` (the current support leg, 1 or 2).
    """

    def __init__(self, model: mujoco.MjModel, params: standing.BipedParams, support: int,
                 gains: ServoGains | None = None, lead: float = 0.1, retract: float = 0.03,
                 c_target: float | None = None, max_offset: float = 1e-3) -> None:
        """Args:
            model: a model from :func:`legval.models.biped.build` for ``params``.
            params: the biped (SI).
            support: the initial support leg: 2 if the body starts into θ > 0, else 1.
            gains: the servo's feedback gains (both legs).
            lead: how long before the predicted crossing the swing leg is extended (s), > 0.
            retract: how much shorter than L0 the swing leg is held (m), > 0.
            c_target: the first integral (1.4) to hold by amplitude regulation; None: no regulation.
            max_offset: the largest switching-angle offset of the regulator (rad).
        """
        lead, retract = check_swing(lead, retract)
        self.params = params
        self.servos = {k: StandingServo(model, params, support=k, gains=gains, swing_retract=retract)
                       for k in (1, 2)}
        self.support = support
        self.lead = lead
        self.retract = retract
        self._ith = bind(model).qpos["theta"]
        self._jdh = params.nondimensional()
        self.switch_times: list[float] = []
        self.switch_omega: list[float] = []
        self.switch_c: list[float] = []
        self.offsets: list[float] = []
        self.offset = 0.0
        self.c_target = c_target
        self.max_offset = max_offset
        self.t_next = math.inf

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

    def _regulate(self, theta_f: float, omega_f: float) -> float:
        """The first integral of the old support's orbit at the switch, and the next offset."""
        c, self.offset = regulate_switch(theta_f, omega_f * self.params.time_scale, *self._jdh,
                                         c_target=self.c_target, max_offset=self.max_offset,
                                         offset=self.offset)
        return c

    def control(self, model: mujoco.MjModel, data: mujoco.MjData) -> None:
        """Hand over at the θ = 0 crossing, time the swing leg, and apply the support servo."""
        theta = float(data.qpos[self._ith])
        omega = float(data.qvel[self._ith])
        s = mirror_sign(self.support)            # the old foot's frame: θ_f = sθ ≤ 0 during its step
        # hand over when the body, moving towards the switching angle (sω > 0), reaches it within
        # half a step; the direction guard keeps an early switch (ε < 0) from switching straight back
        if s * omega > 0 and s * (theta + 0.5 * omega * model.opt.timestep) > self.offset:
            t_sw = data.time - theta / omega if omega != 0 else data.time
            self.offsets.append(self.offset)
            self.switch_c.append(self._regulate(s * theta, s * omega))
            self.support = 2 if self.support == 1 else 1
            self.switch_times.append(t_sw)
            self.switch_omega.append(omega)
            self.predict_next(t_sw, omega)
        servo = self.servos[self.support]
        servo.swing_s = 0.0 if data.time >= self.t_next - self.lead else -self.retract
        servo.control(model, data)

    def reset(self) -> None:
        """Forget both servos' recorded torques (after a trial control, e.g. the pre-load search)."""
        for s in self.servos.values():
            s.reset()

    def feedback_share(self) -> float:
        """rms(hip feedback)/rms(hip total) over both legs' support phases (-)."""
        num = den = 0.0
        for s in self.servos.values():
            for ff, tot in zip(s.u_ff, s.u_total, strict=True):
                num += (tot - ff) ** 2
                den += tot**2
        return math.sqrt(num / den) if den > 0 else float("nan")
