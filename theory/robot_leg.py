"""The traction limit of a two-link leg with an asymmetric torque box and a cap on N (pure numpy).

Generalizes Problem 2.1 of Bolotnik & Kumakshev (1997) in two ways that a real robot's leg needs:

* the torque box (2.1) ``|M_i| ≤ M_i⁰`` becomes ``lo_i ≤ M_i ≤ hi_i`` (:class:`TorqueBox`): an
  actuator's forcerange need not be symmetric;
* an optional cap ``N ≤ n_max``: a free robot cannot press its foot harder than (about) its weight.

Derivation. With (1.20), F = f·M + f0 and N = n·M + n0 are affine in M = (M1, M2). Maximizing
s·F (s = ±1, the direction along x) subject to the box, s·F ≥ 0 (2.2), s·F ≤ μN (2.3), N ≤ n_max
is a linear programme in two variables. Without (2.2) its feasible set P = box ∩ {v·M + v0 ≥ 0}
∩ {N ≤ n_max} (v = μn − s f, v0 = μ n0 − s f0, as (2.5)) is a convex polygon inside the box, so
bounded; when it is not empty the maximum of s·F over it is attained at a vertex of P, and every
vertex is the meeting point of two of the six lines bounding P: the four box edges M1 = lo1, hi1,
M2 = lo2, hi2, the friction line v·M + v0 = 0 (2.13) and the cap line N = n_max. Parallel box
edges never meet, so there are 4 + 4 + 4 + 1 = 13 candidate points: the box corners (2.10), the
friction line on each box edge (2.16)–(2.17), the cap line on each box edge and the friction line
on the cap line. (2.2) adds nothing but a verdict: the problem is solvable iff P is not empty and
max s·F over P is ≥ 0 (a point of P with s·F ≥ 0 already has N ≥ s·F/μ ≥ 0, (1.18)).

The paper's closed form keeps its shape: the corner maximizing s·F over the box,
M_i = hi_i where s f_i > 0 and lo_i where s f_i < 0 (2.21 generalized), is the optimum iff it
satisfies (2.5) and the cap ((2.11) generalized, F from (2.12) generalized); otherwise the optimum
is the best feasible one of the other twelve candidates. For a symmetric box without a cap this is
:func:`legval.theory.static_force.max_friction` (tests/theory/test_robot_leg.py).

Non-uniqueness. The optimal set is a vertex or an edge of P. On an edge along the friction line,
F = μN fixes N; along the cap line N = n_max. On a box edge M_i = bound the optimal set is a
segment when s f_j = 0 for the other torque j (F does not depend on M_j), and N varies along it
when n_j ≠ 0: N* is then any value of a segment. This happens where the normal force passes
through the hip axis (x = 0: f2 = x/(l1 l2 sin q2) of (1.20) vanishes). :class:`TractionOptimum`
reports the segment (``N_min``, ``N_max``, ``N_unique``) and takes the point of least N on it as
its representative (the least pressing that achieves F*).

The robot's leg with a round foot (:class:`SagittalLeg`): link 2 of the theory runs from the knee
axis to the contact point C = S − r n (S: the sphere's centre, n: the plane's normal), which moves
with the pose; the statics are exact when the moments are taken at C (:func:`leg_statics`), and
:func:`equivalent_params` gives the paper's :class:`LegParams` at one pose (link 2 = knee → C, the
calf's mass centre rotated into that link's frame).

Frames and signs are the paper's (§1): x along the plane, y from the plane towards the hip axis
O1, angles and torques counter-clockwise positive, gravity g·(−sin δ, −cos δ).
"""

from __future__ import annotations

import enum
import math
from dataclasses import dataclass, fields

import numpy as np

from legval.theory import validate
from legval.theory.errors import InfeasibleTorqueLimitsError, InvalidParameterError
from legval.theory.static_force import (
    ERRORS,
    GAMMA,
    LEG,
    X_REPORT,
    LegParams,
    foot_positions,
    force_coefficients,
    inverse_kinematics,
    raise_invalid,
    validate_x,
)

ArrayLike = float | np.ndarray

#: relative round-off allowance of the LP's feasibility tests and of the optimal-set test: each
#: constraint is evaluated as a sum of a few products of magnitude at most its ``scale``, so its
#: round-off is a few ulps of that scale; 1e-12 is ~4500 ulps, far below any physical margin
LP_RTOL = 1e-12


@validate.params(lo1=validate.Real(-43.0), hi1=validate.Real(43.0), lo2=validate.Real(-8.6),
                 hi2=validate.Real(8.6))
@dataclass(frozen=True)
class TorqueBox:
    """The torque box lo_i ≤ M_i ≤ hi_i (N·m), in the paper's sign (counter-clockwise positive).

    Generalizes (2.1), which is ``TorqueBox.symmetric(M1⁰, M2⁰)``. The box need not contain 0.
    """

    lo1: float
    hi1: float
    lo2: float
    hi2: float

    def __post_init__(self) -> None:
        for f in fields(self):
            validate.store(self, f.name, validate.real(f"TorqueBox.{f.name}", getattr(self, f.name),
                                                       physical=True, unit="N·m"))
        for i in (1, 2):
            lo, hi = getattr(self, f"lo{i}"), getattr(self, f"hi{i}")
            if not lo < hi:
                raise InvalidParameterError(f"TorqueBox requires lo{i} < hi{i}; got lo{i}={lo!r}, "
                                            f"hi{i}={hi!r} N·m")

    @classmethod
    @validate.declare(cls=validate.Unchecked("the class"), M1max=validate.Real(unit="N·m"),
                      M2max=validate.Real(unit="N·m"))
    def symmetric(cls, M1max: float, M2max: float) -> TorqueBox:
        """The box (2.1): |M1| ≤ M1⁰, |M2| ≤ M2⁰."""
        return cls(-M1max, M1max, -M2max, M2max)

    @classmethod
    @validate.declare(cls=validate.Unchecked("the class"), p=validate.Instance(LegParams))
    def of(cls, p: LegParams) -> TorqueBox:
        """The box (2.1) of a leg."""
        return cls.symmetric(p.M1max, p.M2max)

    @validate.declare(self=validate.Unchecked("the box"), s1=validate.Sign("the hip's sign"),
                      s2=validate.Sign("the knee's sign"))
    def flipped(self, s1: int, s2: int) -> TorqueBox:
        """The box in a sign convention where M_i is replaced by s_i M_i (s_i = ±1)."""
        b1 = (self.lo1, self.hi1) if s1 > 0 else (-self.hi1, -self.lo1)
        b2 = (self.lo2, self.hi2) if s2 > 0 else (-self.hi2, -self.lo2)
        return TorqueBox(*b1, *b2)


class TractionRegime(enum.Enum):
    """Which constraints are active at the optimum (or why there is none)."""

    BOX_VERTEX = "box vertex"  # both torques at a bound, (2.10)–(2.12) generalized
    FRICTION_EDGE_M1 = "friction edge, M1 at a bound"  # (2.17) generalized
    FRICTION_EDGE_M2 = "friction edge, M2 at a bound"  # (2.16) generalized
    CAP_EDGE_M1 = "N = n_max, M1 at a bound"
    CAP_EDGE_M2 = "N = n_max, M2 at a bound"
    FRICTION_CAP = "friction edge and N = n_max"
    UNREACHABLE = "unreachable foot (1.24)"
    SINGULAR = "singular knee (sin q2 = 0)"
    OUT_OF_RANGE = "pose outside the joint ranges"
    INFEASIBLE = "no admissible torques"

    @property
    def solved(self) -> bool:
        """True for the regimes that carry an optimum."""
        return self not in _UNSOLVED


_UNSOLVED = (TractionRegime.UNREACHABLE, TractionRegime.SINGULAR, TractionRegime.OUT_OF_RANGE,
             TractionRegime.INFEASIBLE)

# the 13 candidate points, in order: 4 corners, friction line on M1 = lo1, hi1, M2 = lo2, hi2,
# the cap line on the same four edges, friction ∩ cap
_CANDIDATE_REGIME = ([TractionRegime.BOX_VERTEX] * 4 + [TractionRegime.FRICTION_EDGE_M1] * 2
                     + [TractionRegime.FRICTION_EDGE_M2] * 2 + [TractionRegime.CAP_EDGE_M1] * 2
                     + [TractionRegime.CAP_EDGE_M2] * 2 + [TractionRegime.FRICTION_CAP])


@validate.record
@dataclass(frozen=True)
class TractionOptimum:
    """The optimum of the generalized Problem 2.1 (arrays shaped like the coefficients).

    Attributes:
        F, N: the plane's force on the foot at the optimum (N), F along +x (so F ≤ 0 for
            direction −1); NaN where there is no optimum.
        M1, M2: the torques (N·m, paper sign) of the representative optimal point.
        N_min, N_max: the range of N over the optimal set (N); equal where N* is unique.
        N_unique: N_max − N_min within the round-off allowance.
        regime: object array of :class:`TractionRegime`.
        direction: +1 (F maximized along +x) or −1 (along −x).
    """

    F: np.ndarray
    N: np.ndarray
    M1: np.ndarray
    M2: np.ndarray
    N_min: np.ndarray
    N_max: np.ndarray
    N_unique: np.ndarray
    regime: np.ndarray
    direction: int

    @property
    def solved(self) -> np.ndarray:
        """Boolean mask of the entries that have an optimum (an elementwise comparison with each
        unsolved regime: 8× faster than a vectorized call of :attr:`TractionRegime.solved`)."""
        mask = np.ones(np.shape(self.regime), bool)
        for r in _UNSOLVED:
            mask &= np.asarray(self.regime != r, dtype=bool)
        return mask


@validate.declare(direction=validate.Checked(1))
def check_direction(direction: int) -> int:
    """The direction s of F along x as a Python int, +1 or −1 (an integer: not True, not 1.0)."""
    return validate.sign("direction", direction, "of F along x")


@validate.declare("inf for None (no cap)", n_max=validate.Checked(100.0))
def check_n_max(n_max: float | None) -> float:
    """The cap on N as a float (inf for None): a finite real > 0."""
    if n_max is None:
        return math.inf
    return validate.positive("n_max (cap on the normal force N)", n_max, "N")


def _toy_box() -> TorqueBox:
    return TorqueBox.symmetric(1.0, 1.0)


#: the declared kinds of this module's arguments (legval.theory.validate.declare); the examples are
#: a toy problem (F = M1 + M2, N = M1 − M2 + 5, |M_i| ≤ 1, μ = 0.6: its optimum the box vertex
#: (1, 1)) and a leg of 0.2 m links with a 2 cm foot at 0.3 m hip height
MU = validate.Real(0.6, lo=0.0, lo_open=True, divisor=True)
BOX = validate.Instance(TorqueBox, _toy_box)
N_MAX = validate.Optional(validate.Real(100.0, lo=0.0, lo_open=True, physical=True, unit="N"))
DIRECTION = validate.Sign("of F along x")
HIP_HEIGHT = validate.Real(0.3, lo=0.0, lo_open=True, physical=True, unit="m")
DELTA = validate.Real(0.0, lo=-math.pi / 2, hi=math.pi / 2, lo_open=True, hi_open=True, unit="rad")
#: the coefficients of F = f·M + f0, N = n·M + n0 (1/m for f_i, n_i; N for f0, n0), NaN or ±inf
#: where a pose has none (flagged SINGULAR)
_COEFFICIENT_NAMES = ("f1", "f2", "f0", "n1", "n2", "n0")
_COEFFICIENTS = {name: validate.Reals(v, finite=False, unit="N" if name.endswith("0") else "1/m")
                 for name, v in zip(_COEFFICIENT_NAMES, (1.0, 1.0, 0.0, 1.0, -1.0, 5.0), strict=True)}


@validate.declare("NaN on the entries without an optimum (regimes INFEASIBLE, SINGULAR)",
                  validate.Broadcast(*_COEFFICIENT_NAMES), **_COEFFICIENTS,
                  mu=MU, box=BOX, n_max=N_MAX, direction=DIRECTION)
def solve_traction(f1: ArrayLike, f2: ArrayLike, f0: ArrayLike, n1: ArrayLike, n2: ArrayLike,
                   n0: ArrayLike, mu: float, box: TorqueBox, n_max: float | None = None,
                   direction: int = 1) -> TractionOptimum:
    """Maximize s·F, F = f·M + f0, over lo ≤ M ≤ hi with s·F ≥ 0, s·F ≤ μN, N = n·M + n0 ≤ n_max.

    Vectorized over the coefficient arrays (broadcast together, at most
    :data:`~legval.theory.validate.MAX_POINTS` entries). Entries whose coefficients are not finite
    get regime SINGULAR; entries without an admissible point, INFEASIBLE (NaN numbers). The finite
    coefficients are physical: of magnitude at most :data:`~legval.theory.validate.MAX_MAGNITUDE`.
    See the module docstring for the derivation.
    """
    coefficients = (f1, f2, f0, n1, n2, n0)  # broadcast together (declared)
    for name, a in zip(_COEFFICIENT_NAMES, coefficients, strict=True):
        a = np.asarray(a)
        big = np.isfinite(a) & (np.abs(a) > validate.MAX_MAGNITUDE)
        if np.any(big):
            raise InvalidParameterError(f"{name} must be of magnitude <= {validate.MAX_MAGNITUDE:g} (SI) "
                                        f"where finite; got {a[big].ravel()[:3].tolist()}")
    return _solve_traction(*coefficients, mu, box, check_n_max(n_max), direction)


def _solve_traction(f1: ArrayLike, f2: ArrayLike, f0: ArrayLike, n1: ArrayLike, n2: ArrayLike,
                    n0: ArrayLike, mu: float, box: TorqueBox, cap: float, s: int) -> TractionOptimum:
    """:func:`solve_traction` on checked arguments (``cap`` = inf without a cap, ``s`` = ±1)."""
    arrs = np.broadcast_arrays(*(np.asarray(a, dtype=float) for a in (f1, f2, f0, n1, n2, n0)))
    bad = ~np.all(np.isfinite(np.stack(arrs)), axis=0)
    f1, f2, f0, n1, n2, n0 = (np.where(bad, 0.0, a) for a in arrs)
    g1, g2, g0 = s * f1, s * f2, s * f0  # the objective s·F
    v1, v2, v0 = mu * n1 - g1, mu * n2 - g2, mu * n0 - g0  # (2.5)
    c1, c2, c0 = -n1, -n2, cap - n0  # the cap as c·M + c0 ≥ 0 (c0 = inf without a cap)
    has_cap = math.isfinite(cap)
    lo1, hi1, lo2, hi2 = box.lo1, box.hi1, box.lo2, box.hi2
    w1, w2 = max(abs(lo1), abs(hi1)), max(abs(lo2), abs(hi2))
    tol1, tol2 = LP_RTOL * w1, LP_RTOL * w2
    tol_v = LP_RTOL * (np.abs(v1) * w1 + np.abs(v2) * w2 + np.abs(v0))
    tol_c = LP_RTOL * (np.abs(n1) * w1 + np.abs(n2) * w2 + np.abs(n0) + (cap if has_cap else 0.0))

    cand1: list[np.ndarray] = []
    cand2: list[np.ndarray] = []
    shape = f1.shape
    for a, b in ((lo1, lo2), (lo1, hi2), (hi1, lo2), (hi1, hi2)):
        cand1.append(np.full(shape, a))
        cand2.append(np.full(shape, b))
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        for a1, a2, a0 in ((v1, v2, v0), (c1, c2, c0)):
            for b in (lo1, hi1):  # the line on M1 = b: M2 from it, (2.17)
                cand1.append(np.full(shape, b))
                cand2.append(np.where(a2 != 0, -(a1 * b + a0) / a2, np.nan))
            for b in (lo2, hi2):  # the line on M2 = b: M1 from it, (2.16)
                cand1.append(np.where(a1 != 0, -(a2 * b + a0) / a1, np.nan))
                cand2.append(np.full(shape, b))
        det = v1 * c2 - v2 * c1  # friction ∩ cap by Cramer's rule
        cand1.append(np.where(det != 0, (-v0 * c2 + v2 * c0) / det, np.nan))
        cand2.append(np.where(det != 0, (-v1 * c0 + v0 * c1) / det, np.nan))
    m1, m2 = np.stack(cand1), np.stack(cand2)
    if not has_cap:
        m1[8:], m2[8:] = np.nan, np.nan
    inside = ((m1 >= lo1 - tol1) & (m1 <= hi1 + tol1) & (m2 >= lo2 - tol2) & (m2 <= hi2 + tol2))
    m1, m2 = np.clip(m1, lo1, hi1), np.clip(m2, lo2, hi2)  # round-off only (tested inside above)
    with np.errstate(invalid="ignore"):
        ok = (inside & (v1 * m1 + v2 * m2 + v0 >= -tol_v)
              & (~has_cap | (c1 * m1 + c2 * m2 + c0 >= -tol_c)))
    obj = np.where(ok, g1 * m1 + g2 * m2 + g0, -np.inf)

    # the paper's first case: the corner maximizing s·F over the box, where s f_i = 0 the bound
    # that helps (2.5) (as (2.21)); index into the four corners (lo1 lo2, lo1 hi2, hi1 lo2, hi1 hi2)
    up1 = np.where(g1 != 0, g1 > 0, v1 >= 0)
    up2 = np.where(g2 != 0, g2 > 0, v2 >= 0)
    corner = 2 * up1.astype(int) + up2.astype(int)
    corner_ok = np.take_along_axis(ok, corner[None], 0)[0]
    best = np.where(corner_ok, corner, np.argmax(obj, axis=0))
    obj_best = np.take_along_axis(obj, best[None], 0)[0]
    feasible = np.isfinite(obj_best) & (obj_best >= -LP_RTOL * (np.abs(g1) * w1 + np.abs(g2) * w2
                                                                  + np.abs(g0))) & ~bad
    # the optimal set: the feasible candidates within round-off of the best objective
    tol_f = LP_RTOL * (np.abs(g1) * w1 + np.abs(g2) * w2 + np.abs(g0))
    optimal = ok & (obj >= obj_best - tol_f)
    n_all = n1 * m1 + n2 * m2 + n0
    n_lo = np.where(optimal, n_all, np.inf).min(axis=0)
    n_hi = np.where(optimal, n_all, -np.inf).max(axis=0)
    tol_n = LP_RTOL * (np.abs(n1) * w1 + np.abs(n2) * w2 + np.abs(n0))
    unique = n_hi - n_lo <= tol_n
    pick = np.where(unique, best, np.argmin(np.where(optimal, n_all, np.inf), axis=0))

    M1 = np.take_along_axis(m1, pick[None], 0)[0]
    M2 = np.take_along_axis(m2, pick[None], 0)[0]
    regime = np.empty(shape, dtype=object)
    regime[...] = TractionRegime.INFEASIBLE
    table = np.array(_CANDIDATE_REGIME, dtype=object)
    regime[feasible] = table[pick[feasible]]
    regime[bad] = TractionRegime.SINGULAR
    nan = np.nan
    M1, M2 = np.where(feasible, M1, nan), np.where(feasible, M2, nan)
    F = f1 * M1 + f2 * M2 + f0
    N = n1 * M1 + n2 * M2 + n0
    return TractionOptimum(F=F, N=N, M1=M1, M2=M2, N_min=np.where(feasible, n_lo, nan),
                           N_max=np.where(feasible, n_hi, nan), N_unique=np.where(feasible, unique, False),
                           regime=regime, direction=s)


def _toy_optimum() -> TractionOptimum:
    return solve_traction(1.0, 1.0, 0.0, 1.0, -1.0, 5.0, 0.6, _toy_box())


@validate.declare("NaN on the entries of mask and those without an optimum",
                  opt=validate.Instance(TractionOptimum, _toy_optimum), mask=validate.Bools(np.array(False)),
                  regime=validate.Choice(*TractionRegime))
def mark(opt: TractionOptimum, mask: np.ndarray, regime: TractionRegime) -> TractionOptimum:
    """A copy with the entries of ``mask`` (shaped like the optimum) set to ``regime`` and NaN (an
    invalid pose)."""
    if np.shape(mask) != np.shape(opt.regime):
        raise InvalidParameterError(f"mask must have the optimum's shape {np.shape(opt.regime)}; got "
                                    f"{np.shape(mask)}")
    if not np.any(mask):
        return opt
    r = opt.regime.copy()
    r[mask] = regime
    nan = np.nan

    def blank(a: np.ndarray) -> np.ndarray:
        return np.where(mask, nan, a)

    return TractionOptimum(F=blank(opt.F), N=blank(opt.N), M1=blank(opt.M1), M2=blank(opt.M2),
                           N_min=blank(opt.N_min), N_max=blank(opt.N_max),
                           N_unique=np.where(mask, False, opt.N_unique), regime=r, direction=opt.direction)


def _raise_unsolved(opt: TractionOptimum, x: np.ndarray, what: str) -> None:
    bad = ~opt.solved
    if np.any(bad):
        xs = np.asarray(x)[bad].ravel()
        raise InfeasibleTorqueLimitsError(
            f"{what}: no torques in the box satisfy s·F >= 0 (2.2), s·F <= mu N (2.3) and N <= n_max at "
            f"x={xs[:5].tolist()} m ({xs.size} entries)")


@validate.declare("NaN on the entries errors=\"report\" flags", p=LEG, x=X_REPORT, gamma=GAMMA,
                  box=validate.Optional(BOX), n_max=N_MAX, direction=DIRECTION, errors=ERRORS)
def max_friction_box(p: LegParams, x: ArrayLike, gamma: int, box: TorqueBox | None = None,
                     n_max: float | None = None, direction: int = 1,
                     errors: str = "raise") -> TractionOptimum:
    """Problem 2.1 of the paper's leg with an asymmetric box and a cap on N (:func:`solve_traction`).

    Args:
        p: the leg (its M1⁰, M2⁰ are used only when ``box`` is None). x: foot position(s) (m).
        gamma: knee bend ±1. box: the torque box (default (2.1) of p). n_max: cap on N (N) or None.
        direction: +1 maximizes F along +x, −1 along −x. errors: ``"raise"`` or ``"report"``.

    Raises:
        UnreachableFootError, SingularConfigurationError, InfeasibleTorqueLimitsError (errors="raise").
    """
    box = TorqueBox.of(p) if box is None else box
    cap = check_n_max(n_max)
    xa, unreachable, singular = validate_x(p, x, errors)
    if errors == "raise":
        raise_invalid(p, xa, unreachable, singular)
    invalid = unreachable | singular
    x_ok = _regular_x(p, xa, invalid)
    if x_ok is None:
        nan = np.full(xa.shape, np.nan)
        opt = _solve_traction(nan, nan, nan, nan, nan, nan, p.mu, box, cap, direction)
    else:
        k = force_coefficients(p, x_ok, gamma)
        opt = _solve_traction(k.f1, k.f2, k.f0, k.n1, k.n2, k.n0, p.mu, box, cap, direction)
    opt = mark(mark(opt, singular, TractionRegime.SINGULAR), unreachable, TractionRegime.UNREACHABLE)
    if errors == "raise":
        _raise_unsolved(opt, xa, "the leg's Problem 2.1 with the box " + repr(box))
    return opt


def _regular_x(p: LegParams, xa: np.ndarray, invalid: np.ndarray) -> np.ndarray | None:
    """``xa`` with its invalid entries replaced by a regular foot position (a stand-in, masked
    out afterwards), so that the kinematics of the valid entries run in one vectorized call;
    None when every entry is invalid."""
    if np.all(invalid):
        return None
    return np.where(invalid, xa[~invalid].ravel()[0], xa)


# --------------------------------------------------------------------------------------------
# The robot's leg: a two-link leg with a round foot
# --------------------------------------------------------------------------------------------


@validate.params(l1=validate.Real(0.2), l2=validate.Real(0.2), a1=validate.Real(0.1), b1=validate.Real(0.0),
                 a2=validate.Real(0.1), b2=validate.Real(0.0), m1=validate.Real(1.0), m2=validate.Real(0.2),
                 foot_radius=validate.Real(0.02), g=validate.Real(9.81))
@dataclass(frozen=True, kw_only=True)
class SagittalLeg:
    """A leg in its sagittal plane (paper frame), its link 2 ending at a round foot's centre S.

    Attributes:
        l1: hip axis O1 → knee axis O2 (m). l2: knee axis → the foot's centre S (m).
        a1, b1: link 1's mass centre in O1x'y' (x' along O1O2) (m).
        a2, b2: link 2's mass centre in O2x''y'' with x'' along O2S (not O2C) (m).
        m1, m2: link masses (kg). foot_radius: r (m), 0 for a point foot. g: m/s².
    """

    l1: float
    l2: float
    a1: float
    b1: float
    a2: float
    b2: float
    m1: float
    m2: float
    foot_radius: float
    g: float = 9.81

    def __post_init__(self) -> None:
        for f in fields(self):
            validate.store(self, f.name, validate.real(f"SagittalLeg.{f.name}", getattr(self, f.name),
                                                       physical=True))
        for name in ("l1", "l2"):
            validate.real(f"SagittalLeg.{name}", getattr(self, name), lo=0.0, lo_open=True, unit="m",
                          divisor=True)
        for name in ("m1", "m2", "foot_radius", "g"):
            validate.real(f"SagittalLeg.{name}", getattr(self, name), lo=0.0)

    @validate.self_checked
    def centre_leg(self, h: float) -> LegParams:
        """The paper's leg whose foot is S, on the line y = −(h − r): kinematics only (its
        friction and torque fields are placeholders)."""
        validate.real("h (hip height over the plane)", h, lo=self.foot_radius, lo_open=True, unit="m")
        return LegParams(l1=self.l1, l2=self.l2, a1=self.a1, b1=self.b1, a2=self.a2, b2=self.b2,
                         m1=self.m1, m2=self.m2, g=self.g, mu=1.0, h=h - self.foot_radius,
                         M1max=1.0, M2max=1.0)


def _example_leg() -> SagittalLeg:
    return SagittalLeg(l1=0.2, l2=0.2, a1=0.1, b1=0.0, a2=0.1, b2=0.0, m1=1.0, m2=0.2, foot_radius=0.02)


SAGITTAL_LEG = validate.Instance(SagittalLeg, _example_leg)


@validate.record
@dataclass(frozen=True)
class SagittalPose:
    """The pose whose contact point C lies at (x, −h) (arrays shaped like x).

    Attributes:
        x: contact positions (m). h: the hip height (m). gamma: the bend of link O1O2S.
        q1, q2: paper angles of O1O2 and of O2S (relative to O1O2) (rad), NaN where invalid.
        unreachable, singular: masks (S out of reach; O1, O2, S in line).
    """

    x: np.ndarray
    h: float
    gamma: int
    q1: np.ndarray
    q2: np.ndarray
    unreachable: np.ndarray
    singular: np.ndarray

    @property
    def invalid(self) -> np.ndarray:
        return self.unreachable | self.singular


@validate.declare("NaN angles on the entries errors=\"report\" flags", leg=SAGITTAL_LEG, x=X_REPORT,
                  h=HIP_HEIGHT, gamma=GAMMA, errors=ERRORS)
def sagittal_pose(leg: SagittalLeg, x: ArrayLike, h: float, gamma: int,
                  errors: str = "raise") -> SagittalPose:
    """Inverse kinematics of the contact point: the sphere's centre S at (x, −h + r), (1.22).

    Raises (errors="raise"): UnreachableFootError, SingularConfigurationError.
    """
    p = leg.centre_leg(h)
    xa, unreachable, singular = validate_x(p, x, errors)
    if errors == "raise":
        raise_invalid(p, xa, unreachable, singular)
    invalid = unreachable | singular
    x_ok = _regular_x(p, xa, invalid)
    if x_ok is None:
        q1 = q2 = np.full(xa.shape, np.nan)
    else:
        c = inverse_kinematics(p, x_ok, gamma)
        q1, q2 = (np.where(invalid, np.nan, a) for a in (c.q1, c.q2))
    return SagittalPose(x=foot_positions(x), h=float(h), gamma=gamma, q1=q1, q2=q2,
                        unreachable=unreachable, singular=singular)


@validate.record
@dataclass(frozen=True)
class LegStatics:
    """F = f·M + f0, N = n·M + n0 at a pose, from the moments at the contact point (arrays)."""

    f1: np.ndarray
    f2: np.ndarray
    f0: np.ndarray
    n1: np.ndarray
    n2: np.ndarray
    n0: np.ndarray
    G1: np.ndarray
    G2: np.ndarray


def _rot(angle: np.ndarray, a: float, b: float) -> tuple[np.ndarray, np.ndarray]:
    """The vector (a, b) of a link frame whose x axis points at angle ``angle`` from −y (paper)."""
    return _rot_sc(np.sin(angle), np.cos(angle), a, b)


def _rot_sc(sin: np.ndarray, cos: np.ndarray, a: float, b: float) -> tuple[np.ndarray, np.ndarray]:
    """:func:`_rot` from the angle's sine and cosine: x' = (sin q, −cos q), y' = (cos q, sin q)."""
    return a * sin + b * cos, -a * cos + b * sin


def _example_pose() -> SagittalPose:
    return sagittal_pose(_example_leg(), 0.05, 0.3, 1)


@validate.declare("NaN on the pose's invalid entries; ±inf where O1, the knee and C are in line",
                  leg=SAGITTAL_LEG, pose=validate.Instance(SagittalPose, _example_pose), delta=DELTA)
def leg_statics(leg: SagittalLeg, pose: SagittalPose, delta: float) -> LegStatics:
    """The linear map (M1, M2) → (F, N) at the pose: the equilibrium M = G − Jᵀ(F, N) solved.

    The contact force (F, N) acts at C = (x, −h); its generalized forces are its moments about
    O1 and O2, R1 = hF + xN and R2 = (h + y_K)F + (x − x_K)N (K = O2), so (1.15) reads
    R = G − M. G_i = Σ_j m_j (g × (r_j − O_i))_z over the mass centres distal to joint i, with
    g = g(−sin δ, −cos δ) (1.16). Invalid entries of the pose give NaN.
    """
    q1, q12 = pose.q1, pose.q1 + pose.q2
    x, h = pose.x, pose.h
    s1, c1, s12, c12 = np.sin(q1), np.cos(q1), np.sin(q12), np.cos(q12)
    kx, ky = _rot_sc(s1, c1, leg.l1, 0.0)
    c1x, c1y = _rot_sc(s1, c1, leg.a1, leg.b1)
    d2x, d2y = _rot_sc(s12, c12, leg.a2, leg.b2)
    c2x, c2y = kx + d2x, ky + d2y
    gx, gy = -leg.g * math.sin(delta), -leg.g * math.cos(delta)

    def moment(px: np.ndarray, py: np.ndarray) -> np.ndarray:  # (g × r)_z
        return gx * py - gy * px

    G1 = leg.m1 * moment(c1x, c1y) + leg.m2 * moment(c2x, c2y)
    G2 = leg.m2 * moment(d2x, d2y)
    # R = A (F, N), A = [[h, x], [h + ky, x − kx]]; (F, N) = A⁻¹ (G − M)
    a11, a12, a21, a22 = h, x, h + ky, x - kx
    with np.errstate(divide="ignore", invalid="ignore"):
        det = a11 * a22 - a12 * a21
        i11, i12, i21, i22 = a22 / det, -a12 / det, -a21 / det, a11 / det
    return LegStatics(f1=-i11, f2=-i12, f0=i11 * G1 + i12 * G2, n1=-i21, n2=-i22, n0=i21 * G1 + i22 * G2,
                      G1=G1, G2=G2)


@validate.declare(leg=SAGITTAL_LEG, x=validate.Real(0.05, unit="m"), h=HIP_HEIGHT, gamma=GAMMA, delta=DELTA,
                  mu=MU, box=BOX)
def equivalent_params(leg: SagittalLeg, x: float, h: float, gamma: int, delta: float, mu: float,
                      box: TorqueBox) -> tuple[LegParams, int]:
    """The paper's leg at one pose: link 2 = knee → contact point C, the mass centre of link 2
    rotated into that link's frame, and its knee bend γ'. M1⁰, M2⁰ = the box's largest |bound|
    (they do not enter (1.20)).

    Returns:
        (LegParams, γ') with force_coefficients(params, x, γ') = leg_statics at this pose.
    """
    pose = sagittal_pose(leg, x, h, gamma)
    q1, q12 = float(pose.q1), float(pose.q1 + pose.q2)
    kx, ky = (float(v) for v in _rot(np.asarray(q1), leg.l1, 0.0))
    cx, cy = float(x) - kx, -h - ky  # K → C
    l2c = math.hypot(cx, cy)
    q12c = math.atan2(cx, -cy)  # angle of K → C from −y
    dx, dy = (float(v) for v in _rot(np.asarray(q12), leg.a2, leg.b2))  # K → C2
    ex, ey = math.sin(q12c), -math.cos(q12c)
    a2c, b2c = dx * ex + dy * ey, -dx * ey + dy * ex
    s2c = math.sin(q12c - q1)
    gamma_c = -1 if s2c > 0 else 1  # sin q2 = −γA/(2 l1 l2), (1.22)
    w1, w2 = max(abs(box.lo1), abs(box.hi1)), max(abs(box.lo2), abs(box.hi2))
    p = LegParams(l1=leg.l1, l2=l2c, a1=leg.a1, b1=leg.b1, a2=a2c, b2=b2c, m1=leg.m1, m2=leg.m2,
                  g=leg.g, delta=delta, mu=mu, h=h, M1max=w1, M2max=w2)
    return p, gamma_c


@validate.declare("NaN on the entries errors=\"report\" flags", leg=SAGITTAL_LEG, x=X_REPORT, h=HIP_HEIGHT,
                  gamma=GAMMA, delta=DELTA, mu=MU, box=BOX, n_max=N_MAX, direction=DIRECTION, errors=ERRORS)
def leg_max_friction(leg: SagittalLeg, x: ArrayLike, h: float, gamma: int, *, delta: float = 0.0,
                     mu: float, box: TorqueBox, n_max: float | None = None, direction: int = 1,
                     errors: str = "raise") -> tuple[SagittalPose, TractionOptimum]:
    """The traction limit of the leg with its contact point at (x, −h) on the plane inclined at δ.

    Returns the pose and the optimum (paper signs). Unreachable and singular entries raise
    (errors="raise") or are flagged in the optimum's regime (errors="report").
    """
    pose = sagittal_pose(leg, x, h, gamma, errors)
    k = leg_statics(leg, pose, delta)
    opt = _solve_traction(k.f1, k.f2, k.f0, k.n1, k.n2, k.n0, mu, box, check_n_max(n_max), direction)
    opt = mark(mark(opt, pose.singular, TractionRegime.SINGULAR), pose.unreachable,
               TractionRegime.UNREACHABLE)
    if errors == "raise":
        _raise_unsolved(opt, pose.x, "the leg's traction problem with the box " + repr(box))
    return pose, opt


# --------------------------------------------------------------------------------------------
# Past the optimum: the line of torques that a simulation's stick/slip threshold is sought on
# --------------------------------------------------------------------------------------------


@validate.record
@dataclass(frozen=True)
class TractionPath:
    """The line M(t) = M* + t·d through an optimum (paper sign, N·m) on which the rigid ratio
    λ = s·F/(μN) of (1.20) grows with t; λ = 1 is the rigid stick/slip threshold on it.

    Attributes:
        M: the optimum's torques (2,). d: the direction (2,). description: in words.
        lam_optimum: λ at the optimum (1 on a friction edge, ≤ 1 at a box vertex).
    """

    M: np.ndarray
    d: np.ndarray
    description: str
    lam_optimum: float


def _toy_statics() -> LegStatics:
    """The statics of the toy problem of :data:`MU`'s comment (G1 = G2 = 0)."""
    c = dict(zip(_COEFFICIENT_NAMES, (1.0, 1.0, 0.0, 1.0, -1.0, 5.0), strict=True))
    return LegStatics(**{k: np.array(v) for k, v in c.items()}, G1=np.array(0.0), G2=np.array(0.0))


STATICS = validate.Instance(LegStatics, _toy_statics)
TORQUE = validate.Real(1.0, physical=True, unit="N·m")


def _one_pose(k: LegStatics, M: np.ndarray) -> tuple[np.ndarray, np.ndarray, float, float]:
    """(f, n, F, N) of the statics ``k`` at one pose for the torques M; a typed error unless k holds
    six finite numbers (one regular pose)."""
    c = [np.asarray(getattr(k, name)) for name in _COEFFICIENT_NAMES]
    if not all(a.size == 1 and np.isfinite(a).all() for a in c):
        raise InvalidParameterError(f"k must be the statics at one regular pose (six finite numbers); got "
                                    f"shapes {[a.shape for a in c]}")
    f1, f2, f0, n1, n2, n0 = (float(a.reshape(())) for a in c)
    f, n = np.array([f1, f2]), np.array([n1, n2])
    return f, n, float(f @ M + f0), float(n @ M + n0)


@validate.declare(k=STATICS, M1=TORQUE, M2=TORQUE, regime=validate.Choice(*TractionRegime), mu=MU,
                  direction=DIRECTION)
def traction_path(k: LegStatics, M1: float, M2: float, regime: TractionRegime, mu: float,
                  direction: int) -> TractionPath:
    """The threshold path through one optimum (scalars), the generalization of the two-link leg's
    (:func:`legval.sim.static.threshold_path`) to a torque box of any bounds and either direction.

    - friction edge: the torque at its bound stays there, d moves the free one along the box edge
      (sign chosen so that s·F grows);
    - box vertex: one torque kept at its bound and the other moved out of the box, the one whose
      move leaves the cone (v_i · (s f_i) < 0 with v = μn − s f, (2.5)), the steeper if both do;
      if neither does, d = s f̂ − v̂, which raises s·F and leaves the cone whenever f, v are not
      parallel.

    Raises:
        InvalidParameterError: a regime with the cap N = n_max active or without an optimum (the
        path is that of the problem without a cap), f ∥ v at a box vertex, or k not at one regular
        pose, or the torques not pressing the foot (N ≤ 0).
    """
    s = direction
    M = np.array([M1, M2])
    f, n, F0, N0 = _one_pose(k, M)
    if not mu * N0 > 0:
        raise InvalidParameterError(f"the torques {M.tolist()} N·m must press the foot (N > 0) for the ratio "
                                    f"s·F/(mu N) of (1.20); got N = {N0!r} N")
    lam0 = s * F0 / (mu * N0)
    if regime in (TractionRegime.FRICTION_EDGE_M1, TractionRegime.FRICTION_EDGE_M2):
        free = 1 if regime is TractionRegime.FRICTION_EDGE_M1 else 0
        d = np.zeros(2)
        d[free] = 1.0 if s * f[free] - mu * n[free] >= 0 else -1.0  # d(sF − μN)/dt > 0: λ grows past 1
        held = 2 - free
        return TractionPath(M, d, f"M{held} at its bound, M{free + 1} along the box edge", 1.0)
    if regime is not TractionRegime.BOX_VERTEX:
        raise InvalidParameterError(f"the threshold path needs an optimum without the cap N = n_max on a "
                                    f"friction edge or a box vertex; got the regime {regime.value!r}")
    v = mu * n - s * f
    sf = s * f
    leave = -v * np.sign(sf)
    if leave.max() > 0:
        free = int(np.argmax(leave))
        d = np.zeros(2)
        d[free] = np.sign(sf[free])
        return TractionPath(M, d, f"M{2 - free} at its bound, M{free + 1} beyond the box", lam0)
    norm_sf, norm_v = np.linalg.norm(sf), np.linalg.norm(v)
    d = sf / norm_sf - v / norm_v if norm_sf > 0 and norm_v > 0 else np.zeros(2)  # a zero vector: parallel
    if np.linalg.norm(d) < 1e-12:
        raise InvalidParameterError("f and v of (2.5) are parallel at this pose: no torque direction raises "
                                    "the traction and leaves the friction cone (2.3)")
    return TractionPath(M, d, "both torques beyond the box along s f/|f| - v/|v|", lam0)


def _toy_path() -> TractionPath:
    return traction_path(_toy_statics(), 1.0, 1.0, TractionRegime.BOX_VERTEX, 0.6, 1)


@validate.declare(k=STATICS, path=validate.Instance(TractionPath, _toy_path),
                  lam=validate.Real(1.0, lo=0.0, lo_open=True, physical=True), mu=MU, direction=DIRECTION)
def torques_on_path(k: LegStatics, path: TractionPath, lam: float, mu: float, direction: int) -> np.ndarray:
    """The torques (paper sign, N·m) on ``path`` where the rigid s·F/(μN) of (1.20) equals λ:
    s(f·M + f0) = λμ(n·M + n0) solved for t on M = M* + t d."""
    s = direction
    f, n, F0, N0 = _one_pose(k, path.M)
    denom = s * float(f @ path.d) - lam * mu * float(n @ path.d)
    if denom == 0:
        raise InvalidParameterError(f"λ = {lam} is not reached on the path {path.description!r}")
    t = (lam * mu * N0 - s * F0) / denom
    M = path.M + t * path.d
    if not np.all(np.isfinite(M)):
        raise InvalidParameterError(f"λ = {lam} is not reached on the path {path.description!r} at finite "
                                    f"torques (t = {t!r})")
    return M
