"""Phase curves and the friction the foot needs — helpers around :mod:`legval.theory.standing`.

Beyond the paper: the paper treats the foot as a unilateral point contact that is
lost only when R_z = 0. A real foot has a finite friction coefficient μ; it slips as soon as the
ratio |R_y|/R_z it needs reaches μ. Since R_y stays finite where R_z → 0 (generically), the
needed friction grows without bound before lift-off, so for every finite μ the foot slips first.
:func:`friction_demand` gives the ratio pointwise; :func:`slip_or_liftoff` finds, along a motion
of (1.2), which comes first.

Every function takes ``(..., j, delta, h)`` in the nondimensional units (1.1) and validates them
through :mod:`legval.theory.standing`. Pure numpy/scipy.
"""

from __future__ import annotations

import enum
import math
from dataclasses import dataclass

import numpy as np
from scipy.integrate import solve_ivp

from legval.theory import standing, validate
from legval.theory.errors import InvalidParameterError, SimulationDivergedError
from legval.theory.standing.law import DELTA, OMEGA, THETA, H, J

ArrayLike = float | np.ndarray


@validate.declare('a critical angle (Phi = 0) gives ±inf or NaN', theta=THETA, c=validate.Real(1.0), j=J,
                  delta=DELTA, h=H)
def phase_speed_sq(theta: ArrayLike, c: float, j: float, delta: float, h: float) -> ArrayLike:
    """θ'² on the phase curve of constant c of the first integral (1.4): (F(θ) + c)/Φ(θ)².

    Args:
        theta: θ (rad), any shape.
        c: the constant of (1.4) (units of θ'²·Φ²).
        j, delta, h: nondimensional parameters (1.1).

    Returns:
        θ'² (rad² per unit τ²), shaped like ``theta``; negative where the curve does not exist,
        ±inf on a critical line Φ = 0 (2.1).
    """
    th = np.asarray(theta, dtype=float)
    F = np.asarray(standing.F_potential(th, j, delta, h))
    phi = np.asarray(standing.Phi(th, j, delta, h))
    with np.errstate(divide="ignore", invalid="ignore"):
        out = (F + c) / phi**2
    return float(out) if out.ndim == 0 else out


@validate.declare('a critical angle (Phi = 0) or R_z = 0 gives ±inf or NaN',
                  validate.Broadcast("theta", "omega"), theta=THETA, omega=OMEGA, j=J,
                  delta=DELTA, h=H)
def friction_demand(theta: ArrayLike, omega: ArrayLike, j: float, delta: float, h: float) -> ArrayLike:
    """The friction coefficient the foot needs to stay put, |R_y|/R_z (dimensionless).

    R_y and R_z are the corrected reactions of :mod:`legval.theory.standing` ((1.8) and the horizontal
    reaction derived there). Where R_z ≤ 0 no friction coefficient holds the foot (it has lifted
    off): +inf is returned there, never a negative or NaN ratio.

    Args:
        theta: θ (rad); omega: θ' (rad per unit τ); broadcastable.
        j, delta, h: nondimensional parameters (1.1).

    Returns:
        |R_y|/R_z ≥ 0, broadcast shape; +inf where R_z ≤ 0 or on a critical line Φ = 0.
    """
    rz = np.asarray(standing.vertical_reaction(theta, omega, j, delta, h))
    ry = np.asarray(standing.horizontal_reaction(theta, omega, j, delta, h))
    ok = np.isfinite(rz) & np.isfinite(ry) & (rz > 0)
    with np.errstate(divide="ignore", invalid="ignore"):
        out = np.where(ok, np.abs(ry) / np.where(ok, rz, 1.0), np.inf)
    return float(out) if out.ndim == 0 else out


class ContactLoss(enum.Enum):
    """What ends the standing motion first in :func:`slip_or_liftoff`."""

    SLIP = "slip"              #: |R_y| reached μR_z while R_z > 0: the foot slides
    LIFTOFF = "lift-off"       #: R_z reached 0 with |R_y| < μR_z before (only if R_y → 0 too)
    CRITICAL = "Phi = 0"       #: a critical angle (2.1): the servo torque is unbounded
    NONE = "none"              #: neither before tau_max


@validate.record
@dataclass(frozen=True)
class SlipResult:
    """First loss of contact with a friction coefficient μ.

    Attributes:
        loss: :class:`ContactLoss`.
        tau: time of the loss (τ units), None for NONE.
        theta, omega: state at the loss (rad, rad per unit τ), None for NONE.
        tau_liftoff: time where R_z = 0 on the same motion if reached before tau_max (τ units;
            the motion is continued past a slip to find it), else None.
        mu: the friction coefficient used.
    """

    loss: ContactLoss
    tau: float | None
    theta: float | None
    omega: float | None
    tau_liftoff: float | None
    mu: float


@validate.declare(validate.StepBound("tau_max", "max_step"), j=J, delta=DELTA, h=H,
                  theta0=validate.Real(-2.8), omega0=validate.Real(0.0), mu=validate.Real(2.0),
                  tau_max=validate.Horizon(5.0),
                  max_step=validate.StepSize(0.01), rtol=validate.Tolerance(1e-10))
def slip_or_liftoff(j: float, delta: float, h: float, theta0: float, omega0: float, mu: float,
                    tau_max: float = 50.0, *, max_step: float = 0.01, rtol: float = 1e-10) -> SlipResult:
    """Integrate (1.2) from (θ0, θ'0) and report whether the foot slips (|R_y| = μR_z) before
    it lifts off (R_z = 0), or meets a critical angle Φ = 0 first.

    The events are smooth multiples of the physical conditions: with A = jΦR_z and B = jΦR_y
    (both polynomials in cos θ, sin θ, θ'), and s = sign Φ(θ0) (Φ keeps its sign until the Φ = 0
    event), lift-off is s·A = 0 and slip is μ s·A − |B| = 0. The step is bounded by ``max_step``
    (τ units) so that a short dip is not stepped over.

    Args:
        j, delta, h: nondimensional parameters (1.1).
        theta0, omega0: initial state (rad, rad per unit τ) with R_z > 0 and Φ ≠ 0.
        mu: Coulomb friction coefficient, > 0.
        tau_max: horizon (τ units), in (0, 1e4] (:data:`~legval.theory.validate.MAX_HORIZON`).
        max_step: largest step (τ units), > 0 and ≥ tau_max/1e6
            (:data:`~legval.theory.validate.MAX_INTEGRATION_STEPS`).

    Raises:
        InvalidParameterError: μ ≤ 0, bad tau_max or max_step, bad parameters.
        LiftOffAtStartError: R_z ≤ 0 or Φ = 0 at τ = 0 (as :func:`legval.theory.standing.liftoff`).
    """
    if not (isinstance(mu, int | float) and math.isfinite(mu) and mu > 0):
        raise InvalidParameterError(f"friction coefficient mu must be a finite number > 0; got {mu!r}")
    phi0 = standing.check_start(theta0, omega0, j, delta, h)
    s = 1.0 if phi0 > 0 else -1.0

    def reactions(y):
        th, om = y
        sn, cs = math.sin(th), math.cos(th)
        a = j * (j - 1) + j * cs * (h + cs) - om**2 * (h + j * cs)       # jΦR_z
        b = om**2 * (delta + j * sn) - j * cs * (delta + sn)              # jΦR_y
        return a, b

    law = standing.SupportLaw(j, delta, h)  # checked once: the right-hand side's arithmetic

    def rhs(_t, y):
        return [y[1], float(law.acceleration(y[0], y[1]))]

    def ev_phi(_t, y):
        return j + h * math.cos(y[0]) + delta * math.sin(y[0])

    def ev_lift(_t, y):
        return s * reactions(y)[0]

    def ev_slip(_t, y):
        a, b = reactions(y)
        return mu * s * a - abs(b)

    ev_phi.terminal = ev_lift.terminal = True
    ev_lift.direction = ev_slip.direction = -1.0
    sol = solve_ivp(rhs, (0.0, tau_max), [theta0, omega0], method="DOP853", rtol=rtol,
                    atol=rtol * 1e-2, max_step=max_step, events=[ev_phi, ev_lift, ev_slip])
    if sol.status < 0:
        raise SimulationDivergedError(f"slip_or_liftoff: integration of (1.2) failed: {sol.message}")
    t_phi, t_lift, t_slip = (np.asarray(e) for e in sol.t_events)
    y_phi, y_lift, y_slip = sol.y_events
    if ev_slip(0.0, [theta0, omega0]) <= 0:        # needs more than mu already at tau = 0
        return SlipResult(ContactLoss.SLIP, 0.0, float(theta0), float(omega0),
                          float(t_lift[0]) if t_lift.size else None, float(mu))
    tau_lift = float(t_lift[0]) if t_lift.size else None
    cands = [(float(t[0]), loss, y[0]) for t, loss, y in ((t_slip, ContactLoss.SLIP, y_slip),
                                                           (t_lift, ContactLoss.LIFTOFF, y_lift),
                                                           (t_phi, ContactLoss.CRITICAL, y_phi)) if t.size]
    if not cands:
        return SlipResult(ContactLoss.NONE, None, None, None, None, float(mu))
    tau, loss, y = min(cands, key=lambda e: (e[0], e[1] is not ContactLoss.SLIP))
    return SlipResult(loss, tau, float(y[0]), float(y[1]), tau_lift, float(mu))
