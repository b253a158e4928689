"""Shape of the F*(x) curves and their characteristic points — Bolotnik & Kumakshev (1997) §4.

§4 describes the "atlas" of curves F* = F*(x) (the optimum of Problem 2.1 as a function of the
foot position x) by the points where a curve touches or leaves the upper bound (3.12):

* x1, x2 (§4.1, §4.2, γ = +1): the curve lies on (3.12) for x2 ≤ x ≤ x1, x ≥ 0, the interval
  nearest x*; x1 = x* in case 4.2.
* x3 (§4.2, γ = +1, μh < x*): the curve follows (3.12) from −x* up to x3 < −μh.
* x⁽¹⁾, x⁽²⁾ (§4.3, §4.4, γ = −1): the curve lies on (3.12) for x⁽¹⁾ ≤ x ≤ x⁽²⁾ < −μh
  (x⁽¹⁾ = −x* in case 4.4).
* x⁽³⁾ (§4.4, γ = −1): the curve lies on (3.12) for x⁽³⁾ ≤ x ≤ x*.
* x̃ (§4.1): left of x̃ the family F*(x, l2) decreases with l2.

All of these are found numerically on a dense grid of x and refined by bisection. The curves are
evaluated with :func:`legval.theory.static_force.max_friction` (``errors="report"``), so unreachable
feet are simply absent. Pure numpy/scipy; SI units (m, N).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from scipy.optimize import minimize_scalar

from legval.theory import validate
from legval.theory.errors import InvalidParameterError
from legval.theory.static_force import GAMMA, LEG, X_REPORT, LegParams, friction_bound, max_friction

#: default number of grid points on [−x*, x*]
DEFAULT_N = 2000
#: relative tolerance for "F* lies on the bound (3.12)"; F* ≤ (3.12) always and leaves it with a
#: kink (slope jump O(1) N/m), so 1e-9 is ~1e6 times the round-off of (1.20) and still locates
#: the touch points to ~1e-9 m
ON_BOUND_RTOL = 1e-9
#: the grid ends at ±x*(1 − END_GAP): x = ±x* itself is the singular straight knee (sin q2 = 0)
END_GAP = 1e-10
#: bisection steps refining an interval end (halves a grid step of < 1 mm 45 times: < 1e-16 m,
#: below the ~1e-9 m that ON_BOUND_RTOL resolves)
BISECT_STEPS = 45
#: halvings evaluated per call of on_bound in the bisection (2**depth − 1 midpoints per call)
_TREE_DEPTH = 5
#: an interval end within this of x = 0 (m) counts as x = 0: the bisection converges onto the
#: jump of (3.12) at the edge of the jamming interval from below
_ZERO_TOL = 1e-12

#: the most grid points a curve is computed on: F*(x) at 1e6 points takes ~1 s and ~0.5 GB of
#: temporaries; a family's curves together (len(l2s)·n) at most :data:`MAX_FAMILY_POINTS`
MAX_GRID = 10**6
MAX_FAMILY_POINTS = 10**7
GRID = validate.Count(200, lo=3, hi=MAX_GRID, what="number of grid points")
RTOL = validate.Real(ON_BOUND_RTOL, lo=0.0, hi=validate.MAX_RTOL)
L2S = validate.Reals([0.17, 0.2], ndim=1, min_size=1, unit="m")


@validate.declare(p=LEG, n=GRID, end_gap=validate.Real(END_GAP, lo=0.0, hi=1.0, lo_open=True, hi_open=True))
def reach_grid(p: LegParams, n: int = DEFAULT_N, end_gap: float = END_GAP) -> np.ndarray:
    """n foot positions uniformly spread over the reach interval (4.4), ends pulled in by end_gap.

    Args:
        p: leg parameters. n: number of points (≥ 3). end_gap: relative gap at ±x* (the straight
            knee, where (1.20) is singular), 0 < end_gap < 1.

    Returns:
        (n,) array from −x*(1 − end_gap) to x*(1 − end_gap) (m). Feet with |x| < x_* (folded
        leg, 1.24) are included and come out invalid from ``max_friction(errors="report")``.
    """
    xs = p.x_star * (1 - end_gap)
    return np.linspace(-xs, xs, n)


@validate.declare(p=LEG, n=GRID)
def bound_grid(p: LegParams, n: int = DEFAULT_N) -> np.ndarray:
    """The grid :func:`bound_intervals` starts from: :func:`reach_grid` plus x = 0 where it is
    reachable (F* may touch (3.12) there only, §4.1) (m)."""
    x = reach_grid(p, n)
    return np.union1d(x, [0.0]) if abs(p.l1 - p.l2) <= p.h else x


@validate.declare("NaN where Problem 2.1 has no solution", p=LEG, x=X_REPORT, gamma=GAMMA)
def curve(p: LegParams, x: np.ndarray, gamma: int) -> np.ndarray:
    """F*(x) of (2.22) with NaN where Problem 2.1 has no solution (unreachable, singular) (N)."""
    return max_friction(p, x, gamma, errors="report").F


@validate.declare(p=LEG, x=X_REPORT, gamma=GAMMA, rtol=RTOL)
def on_bound(p: LegParams, x: np.ndarray, gamma: int, rtol: float = ON_BOUND_RTOL) -> np.ndarray:
    """Mask of foot positions where F*(x) equals the bound (3.12) to ``rtol`` (finite bound only).

    Outside the jamming interval −μh ≤ x < 0, (3.12) bounds F* for the massless leg (§3); the
    bound is reached exactly when the optimum is M1 = ∓M1⁰ on the friction line F = μN.
    """
    F = curve(p, x, gamma)
    b = friction_bound(p, x)
    ok = np.isfinite(b) & np.isfinite(F)
    return ok & (np.abs(np.where(ok, F - b, 0.0)) <= rtol * np.where(ok, b, 1.0))


@validate.record
@dataclass(frozen=True)
class Interval:
    """A closed interval [lo, hi] of foot positions (m)."""

    lo: float
    hi: float

    @property
    def length(self) -> float:
        """hi − lo (m)."""
        return self.hi - self.lo

    def __contains__(self, x: float) -> bool:
        return self.lo <= x <= self.hi


def _bisect(p: LegParams, gamma: int, a: np.ndarray, b: np.ndarray, rtol: float) -> np.ndarray:
    """Refine transitions of :func:`on_bound` between a and b (on(a) ≠ on(b)), vectorized.

    The result is the plain bisection's (``BISECT_STEPS`` halvings, m = (a + b)/2, keep the
    half whose ends differ) bit for bit, but :func:`on_bound` is called once per
    ``_TREE_DEPTH`` halvings: every midpoint the next ``_TREE_DEPTH`` halvings could visit is
    computed with the same floating-point operations and evaluated in one call, then the
    bracket walks down that tree.
    """
    state_a = on_bound(p, a, gamma, rtol)
    cols = np.arange(a.size)
    left = BISECT_STEPS
    while left:
        depth = min(_TREE_DEPTH, left)
        left -= depth
        # the midpoints of each level, left to right; together they are the tree in heap order
        # (node i spans [lo, hi], its children 2i and 2i + 1 span (lo, mid) and (mid, hi))
        lo, hi, levels = a[None], b[None], []
        for _ in range(depth):
            mid = 0.5 * (lo + hi)
            levels.append(mid)
            lo = np.stack([lo, mid], axis=1).reshape(-1, a.size)
            hi = np.stack([mid, hi], axis=1).reshape(-1, a.size)
        mids = np.concatenate(levels)
        state = on_bound(p, mids.ravel(), gamma, rtol).reshape(mids.shape)
        node = np.ones(a.size, dtype=np.intp)
        for _ in range(depth):
            m = mids[node - 1, cols]
            same = state[node - 1, cols] == state_a
            a, b = np.where(same, m, a), np.where(same, b, m)
            node = 2 * node + same
    return 0.5 * (a + b)


@validate.declare(p=LEG, gamma=GAMMA, n=GRID, rtol=RTOL)
def bound_intervals(p: LegParams, gamma: int, n: int = DEFAULT_N,
                    rtol: float = ON_BOUND_RTOL) -> tuple[Interval, ...]:
    """The maximal intervals on which F*(x) lies on the bound (3.12), left to right.

    Interior ends are refined by bisection to the resolution that ``rtol`` allows (~1e-9 m
    where F* leaves the bound with an O(100 N/m) slope jump); an interval that reaches the end
    of the grid is reported to end at ±x* exactly (the limit x → ±x* of §3, (3.21)). The grid
    always contains x = 0, where every curve may touch (3.12) at the single point
    F* = M1⁰/h (x1 = x2 = 0 of §4.1); such a touch is the degenerate interval [0, 0].

    Args:
        p: leg parameters (massless leg: (3.12) bounds F* only if G1 = G2 = 0).
        gamma: knee bend ±1. n: grid points on [−x*, x*]. rtol: see :data:`ON_BOUND_RTOL`.
    """
    x = bound_grid(p, n)
    on = on_bound(p, x, gamma, rtol)
    if not on.any():
        return ()
    d = np.diff(on.astype(np.int8))
    starts_i = np.flatnonzero(d == 1)  # off at i, on at i + 1
    ends_i = np.flatnonzero(d == -1)  # on at i, off at i + 1
    idx = np.concatenate([starts_i, ends_i])
    refined = _bisect(p, gamma, x[idx], x[idx + 1], rtol)
    starts, ends = list(refined[:starts_i.size]), list(refined[starts_i.size:])
    if on[0]:
        starts.insert(0, -p.x_star)
    if on[-1]:
        ends.append(p.x_star)
    return tuple(Interval(float(a), float(b)) for a, b in zip(starts, ends, strict=True))


@validate.record
@dataclass(frozen=True)
class CharacteristicPoints:
    """Where one curve F*(x) lies on (3.12), in the paper's names (§4.1–§4.4).

    Attributes:
        gamma: knee bend. x_star: x* of (3.13) (m). mu_h: μh (m).
        intervals: every touch interval, left to right.
        forward: the touch interval in x ≥ 0 nearest x* ([x2, x1] for γ = +1, [x⁽³⁾, x*] for
            γ = −1), or None.
        backward: the touch interval in x < −μh nearest −x* ([−x*, x3] for γ = +1,
            [x⁽¹⁾, x⁽²⁾] for γ = −1), or None.
    """

    gamma: int
    x_star: float
    mu_h: float
    intervals: tuple[Interval, ...]
    forward: Interval | None
    backward: Interval | None

    @property
    def x1(self) -> float | None:
        """x1 (§4.1): the touch point nearest x* (= x* in case 4.2)."""
        return None if self.forward is None else self.forward.hi

    @property
    def x2(self) -> float | None:
        """x2 (§4.1): where the curve leaves (3.12) as x decreases from x1 (≥ 0)."""
        return None if self.forward is None else self.forward.lo

    @property
    def x3(self) -> float | None:
        """x3 (§4.2): where the curve leaves (3.12) as x increases from −x*."""
        return None if self.backward is None else self.backward.hi

    @property
    def x_sup1(self) -> float | None:
        """x⁽¹⁾ (§4.3): where the curve reaches (3.12) as x increases from −x*."""
        return None if self.backward is None else self.backward.lo

    @property
    def x_sup2(self) -> float | None:
        """x⁽²⁾ (§4.3, §4.4): where the curve leaves (3.12) as x increases, < −μh."""
        return None if self.backward is None else self.backward.hi

    @property
    def x_sup3(self) -> float | None:
        """x⁽³⁾ (§4.4): the curve lies on (3.12) on [x⁽³⁾, x*]."""
        return None if self.forward is None else self.forward.lo

    def touches_at(self, side: int) -> bool:
        """Whether F* reaches (3.12) in the limit x → side·x* (side = ±1)."""
        iv = self.forward if side > 0 else self.backward
        return iv is not None and (iv.hi == self.x_star if side > 0 else iv.lo == -self.x_star)


@validate.declare(p=LEG, gamma=GAMMA, n=GRID, rtol=RTOL)
def characteristic_points(p: LegParams, gamma: int, n: int = DEFAULT_N,
                          rtol: float = ON_BOUND_RTOL) -> CharacteristicPoints:
    """Touch intervals of F*(x) with (3.12), sorted into the forward (x ≥ 0) and backward
    (x < −μh) ones of §4.1–§4.4. See :func:`bound_intervals` for the arguments."""
    ivs = bound_intervals(p, gamma, n, rtol)
    fwd = [iv for iv in ivs if iv.lo >= -_ZERO_TOL]
    bwd = [iv for iv in ivs if iv.hi < -p.mu * p.h]
    return CharacteristicPoints(gamma=gamma, x_star=p.x_star, mu_h=p.mu * p.h, intervals=ivs,
                                forward=fwd[-1] if fwd else None, backward=bwd[0] if bwd else None)


@validate.record
@dataclass(frozen=True)
class Extrema:
    """Interior local extrema of one curve F*(x) (m, N), each sorted by x."""

    x_max: np.ndarray
    F_max: np.ndarray
    x_min: np.ndarray
    F_min: np.ndarray


@validate.declare(validate.Ordered("lo", "hi"), p=LEG, gamma=GAMMA,
                  lo=validate.Optional(validate.Real(unit="m")),
                  hi=validate.Optional(validate.Real(unit="m")), n=GRID)
def local_extrema(p: LegParams, gamma: int, lo: float | None = None, hi: float | None = None,
                  n: int = DEFAULT_N) -> Extrema:
    """Strict local maxima and minima of F*(x) in the open interval (lo, hi), refined with
    Brent's method between the neighbouring grid points (§4.1: "passing a local maximum ...").

    Args:
        p, gamma: the curve. lo, hi: the x window (m), lo < hi, overlapping the reach interval
            (4.4); default that interval.
        n: grid points on [−x*, x*].

    Raises:
        InvalidParameterError: lo ≥ hi, or a window outside the reach interval (no x to search).
    """
    x = reach_grid(p, n)
    if (lo is not None and lo >= x[-1]) or (hi is not None and hi <= x[0]):
        raise InvalidParameterError(f"local_extrema(): the window (lo, hi) = ({lo!r}, {hi!r}) m must overlap "
                                    f"the reach interval [{x[0]:.6g}, {x[-1]:.6g}] m (4.4)")
    lo = x[0] if lo is None else lo
    hi = x[-1] if hi is None else hi
    x = x[(x > lo) & (x < hi)]
    F = curve(p, x, gamma)
    out: dict[str, list[tuple[float, float]]] = {"max": [], "min": []}
    ok = np.isfinite(F[:-2]) & np.isfinite(F[1:-1]) & np.isfinite(F[2:])
    Fs = np.where(np.isfinite(F), F, 0.0)
    for kind, sgn in (("max", -1.0), ("min", 1.0)):
        a, b, c = sgn * Fs[:-2], sgn * Fs[1:-1], sgn * Fs[2:]
        for i in np.flatnonzero(ok & (b < a) & (b < c)) + 1:
            r = minimize_scalar(lambda t, s=sgn: s * float(curve(p, np.array([t]), gamma)[0]),
                                bounds=(x[i - 1], x[i + 1]), method="bounded", options={"xatol": 1e-12})
            out[kind].append((float(r.x), sgn * float(r.fun)))
    mx, mn = (np.array(out[k], dtype=float).reshape(-1, 2) for k in ("max", "min"))
    return Extrema(x_max=mx[:, 0], F_max=mx[:, 1], x_min=mn[:, 0], F_min=mn[:, 1])


def _check_family_size(members: int, points: int) -> None:
    if members * points > MAX_FAMILY_POINTS:
        raise InvalidParameterError(f"a family of {members} curves at {points} points is "
                                    f"{members * points:.3g} values; at most {MAX_FAMILY_POINTS:.0e} are "
                                    "computed")


@validate.declare("NaN where a leg cannot stand at x",
                  validate.Separate("l2s", "x", why="a curve over x for each l2: the family is l2s × x"),
                  p=LEG, l2s=L2S, x=X_REPORT, gamma=GAMMA)
def family(p: LegParams, l2s: Sequence[float], x: np.ndarray, gamma: int) -> np.ndarray:
    """F*(x, l2) for the links l2 in ``l2s`` (other parameters from p; uniform rods if p's are).

    Returns:
        (len(l2s), len(x)) array (N), NaN where a leg cannot stand at x.
    """
    _check_family_size(len(l2s), np.size(x))
    rows = []
    for l2 in l2s:
        q = p.replace(l2=float(l2), a2=float(l2) * p.a2 / p.l2, b2=float(l2) * p.b2 / p.l2)
        rows.append(curve(q, np.asarray(x, dtype=float), gamma))
    return np.array(rows)


@validate.declare(F=validate.Reals(np.ones((2, 3)), finite=False, ndim=2, min_size=1), rtol=RTOL)
def l2_trend(F: np.ndarray, rtol: float = ON_BOUND_RTOL) -> np.ndarray:
    """Monotonicity of a family F*(x, l2) in l2 at each x (rows ordered by increasing l2).

    Returns:
        int array shaped like one row: +1 strictly increasing in l2, −1 strictly decreasing,
        0 neither, −2 where some member is undefined (NaN). Differences within
        ``rtol``·F are treated as equal (non-strict), e.g. where all curves lie on (3.12).
    """
    valid = np.all(np.isfinite(F), axis=0)
    Fv = np.where(valid, F, 0.0)
    d = np.diff(Fv, axis=0)
    tol = rtol * np.max(np.abs(Fv), axis=0)
    up = np.all(d > tol, axis=0)
    down = np.all(d < -tol, axis=0)
    return np.where(~valid, -2, np.where(up, 1, np.where(down, -1, 0)))


@validate.declare(p=LEG, l2s=L2S, gamma=GAMMA, n=GRID)
def x_tilde(p: LegParams, l2s: Sequence[float], gamma: int, n: int = DEFAULT_N) -> float | None:
    """x̃ of §4.1: the largest x such that F*(·, l2) strictly decreases with l2 at every foot
    position left of x (on the common reach interval of the family, to the grid step).

    Returns:
        x̃ (m), or None when the family is not decreasing in l2 even at the leftmost common foot
        position. Equal to the right end of the common grid when it decreases everywhere.
    """
    _check_family_size(len(l2s), n)
    xs = min(p.replace(l2=float(l2)).x_star for l2 in l2s) * (1 - END_GAP)
    x = np.linspace(-xs, xs, n)
    trend = l2_trend(family(p, l2s, x, gamma))
    bad = np.flatnonzero(trend != -1)
    if bad.size == 0:
        return float(x[-1])
    return None if bad[0] == 0 else float(x[bad[0] - 1])
