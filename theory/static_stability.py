"""Stability of the optimum of Problem 2.1 against a slip of the foot — not in the paper.

The statics of §1–§2 say what contact force (F, N) the plane must supply to hold the leg at rest
with its foot at (x, −h) under fixed torques (M1, M2), eq. (1.20). Let the foot slip by s along
the plane (+x of the paper's frame O1xy), staying on it, the pose following by inverse kinematics
on the same knee branch γ, the torques fixed. The demanded ratio F/(μN) then changes at the rate

    slope = d(F/(μN))/ds = (F' N − F N') / (μ N²),   (F', N') = d(F, N)/ds,

obtained by differentiating the equilibrium B(q, x) (F, N) = G(q) − M, whose rows are (1.17)
(B = Jᵀ, the transposed foot Jacobian, for a point foot):

    (F', N') = −B⁻¹ (∂G/∂q · t − B_s (F, N)),   t = dq/ds = J⁻¹ e_x,
    B_s = dB/ds = [[0, 1], [l1 sin q1 · t1, 1 − l1 cos q1 · t1]],

with −B⁻¹ the matrix [[f1, f2], [n1, n2]] of (1.20) (:func:`~legval.theory.static_force.force_coefficients`).

Friction resists the slip in the direction −σ, σ = sign F (σ = +1 at every optimum of Problem 2.1,
where F* ≥ 0): the foot, if it slips, slides along −σ. Let u = −σ s be the slip in that direction and
D = σF − μN the demand in excess of the friction available (D = 0 on the friction edges (2.19)/(2.20),
D < 0 at a box vertex (2.21) whose optimum lies strictly inside the cone). Linearized at rest, the
leg with its foot sliding on the plane under kinetic friction σμN_a (torques fixed) obeys

    m_eff ü = k u,   k = dD/du = −σ (σF' − μN') = −μN · slope  (on a friction edge),
    m_eff = b_x − σμ b_y,   (b_x, b_y) = B⁻¹ M(q) t,

where M(q) is the joint-space inertia matrix (:func:`mass_matrix`). For a point foot (b_x, b_y) =
(Λ_xx, Λ_yx), Λ = J⁻ᵀ M J⁻¹ the foot's operational-space inertia: b_x is the leg's mass along the
plane with the foot kept on it (the inverse of the tangential mobility with the normal direction
constrained), and −σμ b_y is the share of the kinetic friction that the dynamic part of the normal
reaction takes (N_a = N + b_y ü·(−σ)). Hence

* slope < 0 on a friction edge: k > 0, a slip in the sliding direction raises the demand above μN,
  the excess accelerates the slip, u ∝ exp(λ t) with λ = √(k/m_eff): the optimum is an unstable
  equilibrium (:attr:`SlipStability.UNSTABLE`);
* slope > 0 on a friction edge: a slip lowers the demand below μN and the foot sticks again
  (:attr:`SlipStability.STABLE`); a displacement the other way is held by static friction;
* at a box vertex F*/(μN*) < 1: no slip starts; the margin 1 − |F*|/(μN*) is the fraction of the
  friction left (:attr:`SlipStability.MARGIN`).

The foot may be a disc (a sphere in the plane of the leg) of radius r rolling on the plane, its centre
fixed in link 2 at P + r n (n: the plane's normal, the paper's +y, at the reference pose, so that the
contact point is P there). The contact point then stays below the centre, the centre stays at
y = −h + r, and s is the displacement of the centre (= of the contact point). The equilibrium keeps
the form B (F, N) = G − M with the contact point's x in B, so the formulas above hold with
t = J_C⁻¹ e_x (J_C the centre's Jacobian); the foot's point mass sits at the centre. r = 0 is the
paper's point foot. The effect of r is first order in r/l2 (1.8 % for r = 3 mm, l2 = 0.17 m).

SI units; arrays shaped like x; every public function validates its inputs (typed errors).
"""

from __future__ import annotations

import enum
import math
from dataclasses import dataclass

import numpy as np

from legval.theory import validate
from legval.theory.errors import InvalidParameterError
from legval.theory.static_force import (
    ANGLES,
    GAMMA,
    LEG,
    ArrayLike,
    Configuration,
    LegParams,
    X,
    contact_force,
    force_coefficients,
    inverse_kinematics,
    max_friction,
)

# --------------------------------------------------------------------------------------------
# The inertia of the leg
# --------------------------------------------------------------------------------------------


@validate.params(m1=validate.Real(0.5), com1=validate.Checked((0.075, 0.0)), I1=validate.Real(1e-3),
                 m2=validate.Real(0.5), com2=validate.Checked((0.085, 0.0)), I2=validate.Real(1e-3),
                 foot_mass=validate.Real(0.05), foot_inertia=validate.Real(1e-7))
@dataclass(frozen=True, kw_only=True)
class LegInertia:
    """The mass distribution of the two-link leg (SI units), independent of the statics' LegParams
    (where a massless leg of §3 still has mass in a simulation).

    Attributes:
        m1, m2: link masses (kg), ≥ 0.
        com1: (a, b) of link 1's centre of mass in O1x'y' (m). com2: the same for link 2 in O2x''y''.
        I1, I2: moments of inertia of the links about their centres of mass, about the hinge axis
            (kg·m²), ≥ 0.
        foot_mass: a point mass at the foot (kg), ≥ 0: at P for a point foot, at the centre of a round
            foot. foot_inertia: its moment of inertia about its centre (kg·m²), ≥ 0 (rotates with link 2).
    """

    m1: float
    com1: tuple[float, float]
    I1: float
    m2: float
    com2: tuple[float, float]
    I2: float
    foot_mass: float = 0.0
    foot_inertia: float = 0.0

    def __post_init__(self) -> None:
        for name in ("m1", "I1", "m2", "I2", "foot_mass", "foot_inertia"):  # stored as float64
            validate.store(self, name, validate.real(f"LegInertia.{name}", getattr(self, name), lo=0.0,
                                                     physical=True))
        for name in ("com1", "com2"):
            v = getattr(self, name)
            if not (isinstance(v, tuple) and len(v) == 2):
                raise InvalidParameterError(f"LegInertia.{name} must be a tuple (a, b) of two lengths (m); "
                                            f"got {v!r}")
            ab = tuple(validate.real(f"LegInertia.{name}[{i}]", c, physical=True, unit="m")
                       for i, c in enumerate(v))
            validate.store(self, name, ab)
        if self.m2 + self.foot_mass == 0 and self.I2 + self.foot_inertia == 0:
            raise InvalidParameterError("LegInertia: link 2 (with the foot) must have mass or inertia, else "
                                        "the joint-space inertia matrix is singular; got m2 = foot_mass = 0 "
                                        "and I2 = foot_inertia = 0")
        if self.m1 + self.m2 + self.foot_mass == 0 and self.I1 == 0:
            raise InvalidParameterError("LegInertia: link 1 must have inertia about the hip, else the "
                                        "joint-space inertia matrix is singular; got m1 = m2 = foot_mass = 0 "
                                        "and I1 = 0")


#: the link masses, moments of inertia and a foot mass (kg, kg·m²)
MASS = validate.Real(0.5, lo=0.0, physical=True, unit="kg")
INERTIA_MOMENT = validate.Real(1e-7, lo=0.0, physical=True, unit="kg·m²")


@validate.declare(p=LEG, m1=MASS, m2=MASS, foot_mass=MASS, foot_inertia=INERTIA_MOMENT)
def rod_inertia(p: LegParams, m1: float, m2: float, *, foot_mass: float = 0.0,
                foot_inertia: float = 0.0) -> LegInertia:
    """The inertia of links that carry masses m1, m2 (kg) at the centres of mass (a_i, b_i) of ``p``,
    each with the moment of inertia of a uniform rod of its length, m l²/12, about its centre of mass;
    plus a point mass ``foot_mass`` (kg) of moment of inertia ``foot_inertia`` (kg·m²) at the foot.

    The masses are explicit, not ``p.m1``, ``p.m2``: a massless leg of §3 is simulated with links of
    some mass and gravity off, and its dynamics need that mass.
    """
    return LegInertia(m1=m1, com1=(p.a1, p.b1), I1=m1 * p.l1**2 / 12, m2=m2, com2=(p.a2, p.b2),
                      I2=m2 * p.l2**2 / 12, foot_mass=foot_mass, foot_inertia=foot_inertia)


def _real_array(name: str, value: object, what: str) -> np.ndarray:
    """``value`` as a float array after checking that it holds finite reals (``what``: the unit's
    words), as :func:`~legval.theory.validate.reals` does."""
    return np.asarray(validate.reals(name, value, unit=what), dtype=float)


def _joint_angles(q1: ArrayLike, q2: ArrayLike) -> tuple[np.ndarray, np.ndarray]:
    out = [_real_array(name, q, "angles, rad") for name, q in (("q1", q1), ("q2", q2))]
    try:
        a, b = np.broadcast_arrays(*out)
    except ValueError as exc:
        raise InvalidParameterError(f"q1 and q2 must broadcast together; got shapes {out[0].shape}, "
                                    f"{out[1].shape}") from exc
    return a, b


def _foot_point(p: LegParams, foot: tuple[ArrayLike, ArrayLike] | None) -> tuple[np.ndarray, np.ndarray]:
    """The foot's (a, b) in O2x''y'' (m): P = (l2, 0) unless given."""
    if foot is None:
        return np.asarray(p.l2), np.asarray(0.0)
    if not (isinstance(foot, tuple) and len(foot) == 2):
        raise InvalidParameterError(f"foot must be a tuple (a, b) in link 2's frame (m); got {foot!r}")
    a, b = (_real_array(f"foot[{i}]", c, "coordinates, m") for i, c in enumerate(foot))
    return a, b


def _example_inertia() -> LegInertia:
    return rod_inertia(LEG.example, 0.5, 0.5, foot_mass=0.05)


INERTIA = validate.Instance(LegInertia, _example_inertia)
#: the foot point (a, b) in link 2's frame (m), None for P; checked by the functions (_foot_point)
FOOT = validate.Optional(validate.Checked((0.17, 0.0)))
#: a round foot's radius (m); checked against the leg by the functions (_foot_radius)
FOOT_RADIUS = validate.Real(0.003, lo=0.0, physical=True, divisor=True, unit="m")


@validate.declare(validate.Broadcast("q1", "q2"), p=LEG, inertia=INERTIA, q1=ANGLES, q2=ANGLES, foot=FOOT)
def mass_matrix(p: LegParams, inertia: LegInertia, q1: ArrayLike, q2: ArrayLike,
                foot: tuple[ArrayLike, ArrayLike] | None = None) -> np.ndarray:
    """The joint-space inertia matrix M(q) of the leg (kg·m²), shape ``broadcast(q1, q2).shape + (2, 2)``.

    From T = ½ q̇ᵀ M q̇ with ω1 = q̇1, ω2 = q̇1 + q̇2: link 2 and the foot (at ``foot`` = (a, b) in
    O2x''y'', default P) form one body of mass m₂ₜ, first moment S = (Σ m a, Σ m b) and moment of
    inertia J2 about O2; link 1 has J1 about O1. With c = l1 (S_a cos q2 − S_b sin q2):
    M = [[J1 + m₂ₜ l1² + 2c + J2, c + J2], [c + J2, J2]].
    """
    q1, q2 = _joint_angles(q1, q2)
    af, bf = _foot_point(p, foot)
    return _mass_matrix(p, inertia, q2, af, bf)


def _mass_matrix(p: LegParams, m: LegInertia, q2: np.ndarray, af: np.ndarray, bf: np.ndarray) -> np.ndarray:
    (a1, b1), (a2, b2) = m.com1, m.com2
    J1 = m.I1 + m.m1 * (a1**2 + b1**2)
    J2 = m.I2 + m.m2 * (a2**2 + b2**2) + m.foot_inertia + m.foot_mass * (af**2 + bf**2)
    Sa, Sb = m.m2 * a2 + m.foot_mass * af, m.m2 * b2 + m.foot_mass * bf
    c = p.l1 * (Sa * np.cos(q2) - Sb * np.sin(q2))
    m11 = J1 + (m.m2 + m.foot_mass) * p.l1**2 + 2 * c + J2
    m12 = c + J2
    shape = np.broadcast_shapes(np.shape(m11), np.shape(m12), np.shape(J2))
    M = np.empty(shape + (2, 2))
    M[..., 0, 0], M[..., 0, 1], M[..., 1, 0], M[..., 1, 1] = m11, m12, m12, J2
    return M


@validate.declare(validate.Broadcast("q1", "q2"), p=LEG, q1=ANGLES, q2=ANGLES, foot=FOOT)
def point_jacobian(p: LegParams, q1: ArrayLike, q2: ArrayLike,
                   foot: tuple[ArrayLike, ArrayLike] | None = None) -> np.ndarray:
    """∂(x, y)/∂(q1, q2) of the point of link 2 at ``foot`` = (a, b) in O2x''y'' (default P), in O1xy (m),
    shape ``broadcast(q1, q2).shape + (2, 2)``; rows x, y, columns q1, q2. For P its transpose is the
    matrix of (1.14)."""
    q1, q2 = _joint_angles(q1, q2)
    af, bf = _foot_point(p, foot)
    return _jacobian(p, np.sin(q1), np.cos(q1), np.sin(q1 + q2), np.cos(q1 + q2), af, bf)


def _jacobian(p: LegParams, s1, c1, s12, c12, af, bf) -> np.ndarray:
    # point = K + a x'' + b y'', x'' = (sin q12, −cos q12), y'' = (cos q12, sin q12), K = l1 (sin q1, −cos q1)
    dx2 = af * c12 - bf * s12  # ∂/∂q12 of the point: a y'' − b x''
    dy2 = af * s12 + bf * c12
    shape = np.broadcast_shapes(np.shape(dx2), np.shape(dy2), np.shape(s1))
    J = np.empty(shape + (2, 2))
    J[..., 0, 0], J[..., 0, 1] = p.l1 * c1 + dx2, dx2
    J[..., 1, 0], J[..., 1, 1] = p.l1 * s1 + dy2, dy2
    return J


@validate.declare(validate.Broadcast("q1", "q2"), p=LEG, q1=ANGLES, q2=ANGLES)
def gravity_stiffness(p: LegParams, q1: ArrayLike, q2: ArrayLike) -> np.ndarray:
    """∂(G1, G2)/∂(q1, q2) of the gravity torques (1.16), the Hessian of U (1.10) (N·m/rad),
    shape ``broadcast(q1, q2).shape + (2, 2)``; symmetric."""
    q1, q2 = _joint_angles(q1, q2)
    return _gravity_stiffness(p, q1, q2)


def _gravity_stiffness(p: LegParams, q1: np.ndarray, q2: np.ndarray) -> np.ndarray:
    u1, u12 = q1 + p.delta, q1 + q2 + p.delta
    k22 = p.g * p.m2 * (p.a2 * np.cos(u12) - p.b2 * np.sin(u12))
    k11 = p.g * (p.m1 * (p.a1 * np.cos(u1) - p.b1 * np.sin(u1)) + p.m2 * p.l1 * np.cos(u1)) + k22
    H = np.empty(np.shape(k11) + (2, 2))
    H[..., 0, 0], H[..., 0, 1], H[..., 1, 0], H[..., 1, 1] = k11, k22, k22, k22
    return H


# --------------------------------------------------------------------------------------------
# The slip path and the demanded force along it
# --------------------------------------------------------------------------------------------


def _foot_radius(p: LegParams, r: object) -> float:
    r = validate.real("foot_radius", r, lo=0.0, physical=True, divisor=True, unit="m")
    if not r < min(p.h, p.l2):
        raise InvalidParameterError(f"foot_radius must be < min(h, l2) = {min(p.h, p.l2)} m (the foot sphere "
                                    f"sits on the plane below the hip, at the end of link 2); got {r!r}")
    return r


@validate.declare(p=LEG, x=X, gamma=GAMMA, foot_radius=FOOT_RADIUS)
def foot_centre(p: LegParams, x: ArrayLike, gamma: int, foot_radius: float = 0.0
                ) -> tuple[np.ndarray, np.ndarray]:
    """(a, b) in O2x''y'' of the centre of a round foot of radius ``foot_radius`` (m) built to touch the
    plane at P in the pose of foot position x: P + r n, n the plane's normal (the paper's +y), which in
    link 2's axes is (−cos(q1 + q2), sin(q1 + q2)). r = 0 gives P = (l2, 0)."""
    c = inverse_kinematics(p, x, gamma)
    return _centre(p, c, _foot_radius(p, foot_radius))


def _centre(p: LegParams, c: Configuration, r: float) -> tuple[np.ndarray, np.ndarray]:
    return p.l2 - r * c.c12, r * c.s12


def _torques(name: str, M: ArrayLike, shape: tuple[int, ...]) -> np.ndarray:
    Ma = _real_array(name, M, "torques, N·m")
    try:
        return np.broadcast_to(Ma, np.broadcast_shapes(Ma.shape, shape))
    except ValueError as exc:
        raise InvalidParameterError(f"{name} (shape {Ma.shape}) must broadcast with x (shape {shape})"
                                    ) from exc


@dataclass(frozen=True)
class _Path:
    """The pose, the forces and their derivatives along the slip path at s = 0 (arrays)."""

    config: Configuration
    F: np.ndarray
    N: np.ndarray
    dF: np.ndarray
    dN: np.ndarray
    t: np.ndarray  # dq/ds, shape + (2,)
    Binv: np.ndarray  # B⁻¹, shape + (2, 2)
    centre: tuple[np.ndarray, np.ndarray]


def _solve2(A: np.ndarray, b: np.ndarray) -> np.ndarray:
    """A⁻¹ b for stacks of 2×2 matrices A (…, 2, 2) and vectors b (…, 2)."""
    det = A[..., 0, 0] * A[..., 1, 1] - A[..., 0, 1] * A[..., 1, 0]
    return np.stack([(A[..., 1, 1] * b[..., 0] - A[..., 0, 1] * b[..., 1]) / det,
                     (A[..., 0, 0] * b[..., 1] - A[..., 1, 0] * b[..., 0]) / det], axis=-1)


def _path(p: LegParams, x: ArrayLike, gamma: int, M1: ArrayLike, M2: ArrayLike, r: float) -> _Path:
    k = force_coefficients(p, x, gamma)  # validates x, gamma
    c = k.config
    M1 = _torques("M1", M1, c.x.shape)
    M2 = _torques("M2", M2, c.x.shape)
    shape = np.broadcast_shapes(c.x.shape, M1.shape, M2.shape)
    F, N = contact_force(p, c.x, gamma, M1, M2)
    F, N = np.broadcast_to(F, shape), np.broadcast_to(N, shape)
    af, bf = _centre(p, c, r)
    J = _jacobian(p, c.s1, c.c1, c.s12, c.c12, af, bf)  # of the centre of the foot (P if r = 0)
    t = _solve2(J, np.broadcast_to(np.array([1.0, 0.0]), J.shape[:-1]))  # J t = e_x: on the plane
    # B⁻¹ = −[[f1, f2], [n1, n2]]: (1.20) inverts B (F, N) = G − M
    Binv = -np.stack([np.stack([k.f1, k.f2], -1), np.stack([k.n1, k.n2], -1)], -2)
    # B = [[h, x], [h − l1 cos q1, x − l1 sin q1]] (1.17); its rate along the path (dx/ds = 1, dq1/ds = t1)
    t1 = t[..., 0]
    Bs_f = np.stack([N, p.l1 * c.s1 * t1 * F + (1 - p.l1 * c.c1 * t1) * N], -1)
    Gs = np.einsum("...ij,...j->...i", _gravity_stiffness(p, c.q1, c.q2), t)
    d = np.einsum("...ij,...j->...i", Binv, Gs - Bs_f)
    d = np.broadcast_to(d, shape + (2,))
    return _Path(config=c, F=F, N=N, dF=d[..., 0], dN=d[..., 1], t=t, Binv=Binv, centre=(af, bf))


def _check_pressed(p: LegParams, path: _Path) -> None:
    bad = ~(path.N > 0)
    if np.any(bad):
        raise InvalidParameterError(
            f"the torques must press the foot on the plane (N > 0 in (1.20)) for F/(mu N) to be defined; got "
            f"N = {path.N[bad].ravel()[:5].tolist()} N at x = "
            f"{np.broadcast_to(path.config.x, path.N.shape)[bad].ravel()[:5].tolist()} m")


@validate.declare(validate.Broadcast("x", "M1", "M2"), p=LEG, x=X, gamma=GAMMA,
                  M1=validate.Reals(-20.0, unit="N·m"),
                  M2=validate.Reals(8.6, unit="N·m"), foot_radius=FOOT_RADIUS)
def slip_slope(p: LegParams, x: ArrayLike, gamma: int, M1: ArrayLike, M2: ArrayLike,
               foot_radius: float = 0.0) -> np.ndarray:
    """d(F/(μN))/ds at fixed torques (M1, M2): the rate (1/m) at which the ratio of the demanded friction
    to the friction available changes when the foot slips by s along +x of O1xy, kept on the plane, the
    pose following by inverse kinematics on the knee branch γ. F, N are those of (1.20) (signed F).

    Args:
        p: leg parameters (the statics: masses and g enter through G of (1.16)).
        x: foot position(s) (m). gamma: knee bend ±1. M1, M2: torques (N·m), broadcast with x.
        foot_radius: radius r ≥ 0 of a round foot built to touch the plane at P in this pose (m).

    Returns:
        Array shaped like broadcast(x, M1, M2).

    Raises:
        UnreachableFootError, SingularConfigurationError: as :func:`inverse_kinematics`.
        InvalidParameterError: non-finite torques, a bad radius, or N ≤ 0 (the foot not pressed).
    """
    r = _foot_radius(p, foot_radius)
    path = _path(p, x, gamma, M1, M2, r)
    _check_pressed(p, path)
    return (path.dF * path.N - path.F * path.dN) / (p.mu * path.N**2)


# --------------------------------------------------------------------------------------------
# The verdict at the optimum of Problem 2.1
# --------------------------------------------------------------------------------------------


class SlipStability(enum.Enum):
    """How the optimum of Problem 2.1 responds to a small slip of the foot (torques fixed)."""

    UNSTABLE = "unstable: on the friction edge, a slip raises the demand above mu N"
    STABLE = "stable: on the friction edge, a slip lowers the demand below mu N"
    NEUTRAL = "neutral to first order: on the friction edge, the slope is zero"
    MARGIN = "inside the friction cone: no slip starts"


@validate.record
@dataclass(frozen=True)
class SlipStabilityResult:
    """The stability of the optimum against slip at each foot position (arrays shaped like x).

    Attributes:
        x: foot positions (m). gamma: knee bend. foot_radius: r (m).
        regime: object array of :class:`~legval.theory.static_force.Regime` of the optimum.
        F, N, M1, M2: the optimum F*, N* (N) and its torques (N·m).
        friction_sign: σ = sign F* (+1, or −1 for F* < 0): friction points along σ·x and resists a slip
            along −σ·x, the direction the foot slides if it slips.
        slope: d(F/(μN))/ds at the optimum's torques (1/m), slip s along +x.
        margin: 1 − |F*|/(μN*) (0 on a friction edge to round-off, > 0 at a box vertex).
        verdict: object array of :class:`SlipStability`.
    """

    x: np.ndarray
    gamma: int
    foot_radius: float
    regime: np.ndarray
    F: np.ndarray
    N: np.ndarray
    M1: np.ndarray
    M2: np.ndarray
    friction_sign: np.ndarray
    slope: np.ndarray
    margin: np.ndarray
    verdict: np.ndarray


def _verdicts(regime: np.ndarray, slope: np.ndarray) -> np.ndarray:
    edge = np.vectorize(lambda g: g.friction_edge, otypes=[bool])(regime)
    verdict = np.empty(regime.shape, dtype=object)
    verdict[...] = SlipStability.MARGIN
    verdict[edge & (slope < 0)] = SlipStability.UNSTABLE
    verdict[edge & (slope > 0)] = SlipStability.STABLE
    verdict[edge & (slope == 0)] = SlipStability.NEUTRAL
    return verdict


def _at_optimum(p: LegParams, x: ArrayLike, gamma: int, foot_radius: float
                ) -> tuple[SlipStabilityResult, _Path]:
    r = _foot_radius(p, foot_radius)
    opt = max_friction(p, x, gamma)  # validates; raises where Problem 2.1 has no solution
    path = _path(p, opt.x, gamma, opt.M1, opt.M2, r)
    _check_pressed(p, path)
    slope = (path.dF * path.N - path.F * path.dN) / (p.mu * path.N**2)
    sign = np.where(opt.F < 0, -1.0, 1.0)
    res = SlipStabilityResult(x=opt.x, gamma=opt.gamma, foot_radius=r, regime=opt.regime, F=opt.F, N=opt.N,
                              M1=opt.M1, M2=opt.M2, friction_sign=sign, slope=slope,
                              margin=1 - np.abs(opt.F) / (p.mu * opt.N), verdict=_verdicts(opt.regime, slope))
    return res, path


@validate.declare(p=LEG, x=X, gamma=GAMMA, foot_radius=FOOT_RADIUS)
def slip_stability(p: LegParams, x: ArrayLike, gamma: int, foot_radius: float = 0.0) -> SlipStabilityResult:
    """The slope d(F/(μN))/ds, the friction direction and the verdict at the optimum of Problem 2.1.

    On a friction edge ((2.19)/(2.20), F* = μN*) the optimum is UNSTABLE where slope < 0 (for either
    friction sign: the demand σF/(μN) rises along the sliding direction −σ exactly when d(F/(μN))/ds < 0)
    and STABLE where slope > 0. At a box vertex (2.21) it is MARGIN, with ``margin`` = 1 − F*/(μN*) > 0.

    Raises:
        as :func:`~legval.theory.static_force.max_friction` and :func:`slip_slope`.
    """
    return _at_optimum(p, x, gamma, foot_radius)[0]


# --------------------------------------------------------------------------------------------
# Linearized slip dynamics
# --------------------------------------------------------------------------------------------


@validate.record
@dataclass(frozen=True)
class SlipDynamics:
    """The linearized slip of the foot from the optimum (arrays shaped like x).

    ``m_eff ü = k u`` for the slip u = −σ s in the sliding direction, while the foot slides under kinetic
    friction μN with the torques fixed.

    Attributes:
        stability: the :class:`SlipStabilityResult` at the optimum.
        k: dD/du, D = σF − μN the demand in excess of the friction available (N/m); = −μN*·slope on a
            friction edge. k > 0: the excess grows with the slip.
        m_tangential: b_x, the leg's mass along the plane with the foot kept on it (kg) — Λ_xx of the
            foot's operational-space inertia for a point foot.
        m_eff: b_x − σμ b_y (kg): b_x less the share of kinetic friction taken by the normal reaction's
            dynamic part; the mass that the growth rate uses.
        growth_rate: λ = √(k/m_eff) (1/s) where the verdict is UNSTABLE (and m_eff > 0), else 0.
        e_folding: 1/λ (s), +inf where λ = 0.
    """

    stability: SlipStabilityResult
    k: np.ndarray
    m_tangential: np.ndarray
    m_eff: np.ndarray
    growth_rate: np.ndarray
    e_folding: np.ndarray


@validate.declare("+inf e-folding times where the optimum does not slip", p=LEG, inertia=INERTIA, x=X,
                  gamma=GAMMA, foot_radius=FOOT_RADIUS)
def slip_dynamics(p: LegParams, inertia: LegInertia, x: ArrayLike, gamma: int,
                  foot_radius: float = 0.0) -> SlipDynamics:
    """The growth rate of a slip perturbation at the optimum of Problem 2.1 (see the module's text).

    Args:
        p: leg parameters (the statics). inertia: the leg's masses (e.g. :func:`rod_inertia`); the foot
            mass sits at P, or at the centre of the round foot. x: foot position(s) (m). gamma: ±1.
        foot_radius: radius of a round foot touching the plane at P in each pose (m), 0 = point foot.

    Raises:
        InvalidParameterError: ``inertia`` is not a LegInertia; the leg's dynamics are inconsistent
            (m_eff ≤ 0 where the verdict is UNSTABLE: a Painlevé-type case this linearization cannot treat).
        and as :func:`slip_stability`.
    """
    res, path = _at_optimum(p, x, gamma, foot_radius)
    c = path.config
    Mq = _mass_matrix(p, inertia, c.q2, *path.centre)
    b = np.einsum("...ij,...jk,...k->...i", path.Binv, Mq, path.t)  # (ΔF, ΔN) per unit ẍ
    sign = res.friction_sign
    k = -sign * (sign * path.dF - p.mu * path.dN)
    m_eff = b[..., 0] - sign * p.mu * b[..., 1]
    unstable = res.verdict == SlipStability.UNSTABLE
    if np.any(unstable & ~(m_eff > 0)):
        bad = np.flatnonzero((unstable & ~(m_eff > 0)).ravel())[0]
        raise InvalidParameterError(
            f"the linearized slip needs m_eff = b_x - sigma mu b_y > 0; got {m_eff.ravel()[bad]:.6g} kg at "
            f"x = {c.x.ravel()[bad]} m (friction too large for this inertia: a Painlevé-type case)")
    with np.errstate(invalid="ignore", divide="ignore"):
        lam = np.where(unstable, np.sqrt(np.where(unstable, k / m_eff, 0.0)), 0.0)
        efold = np.where(lam > 0, 1 / np.where(lam > 0, lam, 1.0), math.inf)
    return SlipDynamics(stability=res, k=k, m_tangential=b[..., 0], m_eff=m_eff, growth_rate=lam,
                        e_folding=efold)


@validate.declare(p=LEG, inertia=INERTIA, x=X, gamma=GAMMA, foot_radius=FOOT_RADIUS)
def effective_mass(p: LegParams, inertia: LegInertia, x: ArrayLike, gamma: int,
                   foot_radius: float = 0.0) -> np.ndarray:
    """The leg's mass along the plane with the foot kept on it (kg), shaped like x: tᵀ M(q) t for the
    slip path t = dq/ds (J t = e_x), which for a point foot is Λ_xx = 1/(mobility_xx − mobility_xy²/
    mobility_yy) of the foot's operational-space inertia Λ = (J M⁻¹ Jᵀ)⁻¹ — the kinetic energy of the
    constrained 1-DOF leg is ½ m ṡ². For a round foot it is that of the centre's path."""
    c = inverse_kinematics(p, x, gamma)
    af, bf = _centre(p, c, _foot_radius(p, foot_radius))
    J = _jacobian(p, c.s1, c.c1, c.s12, c.c12, af, bf)
    t = _solve2(J, np.broadcast_to(np.array([1.0, 0.0]), J.shape[:-1]))
    Mq = _mass_matrix(p, inertia, c.q2, af, bf)
    return np.einsum("...i,...ij,...j->...", t, Mq, t)
