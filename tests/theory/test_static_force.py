"""Independent checks of theory/static_force.py (Bolotnik & Kumakshev 1997, §1–§3).

Every oracle here is built from the geometry of §1 without the implementation's formulas:
the joint angles from the triangle O1 O2 P, the contact force from ``np.linalg.solve`` of the
equilibrium (1.15) J^T (F, N) = G − M, the gravity torques from a complex-step derivative of the
potential energy of the two centres of mass, and F* from ``scipy.optimize.linprog`` (HiGHS) of
Problem 2.1.
"""

from __future__ import annotations

import itertools

import numpy as np
import pytest
import sympy as sp
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from numpy.testing import assert_allclose
from scipy.optimize import linprog

from legval.theory.errors import (
    InfeasibleTorqueLimitsError,
    InvalidParameterError,
    SingularConfigurationError,
    UnreachableFootError,
)
from legval.theory.static_force import (
    LegParams,
    Regime,
    contact_force,
    force_coefficients,
    friction_bound,
    friction_bound_heavy,
    gravity_torques,
    inverse_kinematics,
    jamming,
    max_friction,
    no_solution_conditions,
    sufficient_condition,
    torques_for_force,
)

#: the leg of Fig. 2 (4.1): l1 = 0.15 m, M1⁰ = 43 N·m, M2⁰ = 8.6 N·m, μ = 0.2, h = 0.24 m
FIG2 = LegParams.uniform_rods(l1=0.15, l2=0.17, mu=0.2, h=0.24, M1max=43.0, M2max=8.6)

# ------------------------------------------------------------------------------------------
# Independent oracles (geometry only)
# ------------------------------------------------------------------------------------------


def oracle_angles(p: LegParams, x: np.ndarray, gamma: int) -> tuple[np.ndarray, np.ndarray]:
    """(q1, q2) from the triangle O1O2P: law of cosines for q2 (sign −γ, §1), and q1 = the
    direction θ of O1P from the −y ray minus the angle of P seen from link 1."""
    r2 = x**2 + p.h**2
    q2 = -gamma * np.arccos((r2 - p.l1**2 - p.l2**2) / (2 * p.l1 * p.l2))
    theta = np.arctan2(x, p.h)  # O1P = r (sin θ, −cos θ)
    q1 = theta - np.arctan2(p.l2 * np.sin(q2), p.l1 + p.l2 * np.cos(q2))
    return q1, q2


def _unit(angle):
    """Unit vector at ``angle`` from the −y ray, counter-clockwise: (sin, −cos)."""
    return np.sin(angle), -np.cos(angle)


def oracle_potential(p: LegParams, q1, q2):
    """U = −Σ m_i (g, r_Ci) (1.2) from the CoM positions; works on complex arguments.

    In O1xy the world's vertical Y is (sin δ, cos δ) (x is rotated by δ from the horizontal),
    so gravity is g·(−sin δ, −cos δ).
    """
    e1, n1 = _unit(q1), _unit(q1 + np.pi / 2)  # link-1 axis x' and its normal y'
    e2, n2 = _unit(q1 + q2), _unit(q1 + q2 + np.pi / 2)
    c1 = [p.a1 * e1[k] + p.b1 * n1[k] for k in range(2)]
    c2 = [p.l1 * e1[k] + p.a2 * e2[k] + p.b2 * n2[k] for k in range(2)]
    gvec = (-p.g * np.sin(p.delta), -p.g * np.cos(p.delta))
    return -sum(m * (gvec[0] * c[0] + gvec[1] * c[1]) for m, c in ((p.m1, c1), (p.m2, c2)))


def oracle_gravity(p: LegParams, q1, q2):
    """(G1, G2) = ∂U/∂q by the complex-step derivative (exact to round-off, no subtraction)."""
    h = 1e-30
    return (oracle_potential(p, q1 + 1j * h, q2).imag / h,
            oracle_potential(p, q1, q2 + 1j * h).imag / h)


def oracle_jacobian(p: LegParams, q1, q2) -> np.ndarray:
    """∂r_P/∂(q1, q2) of the foot r_P = l1 e(q1) + l2 e(q1 + q2); shape (..., 2, 2)."""
    J = np.empty(np.shape(q1) + (2, 2))
    J[..., 0, 0] = p.l1 * np.cos(q1) + p.l2 * np.cos(q1 + q2)
    J[..., 1, 0] = p.l1 * np.sin(q1) + p.l2 * np.sin(q1 + q2)
    J[..., 0, 1] = p.l2 * np.cos(q1 + q2)
    J[..., 1, 1] = p.l2 * np.sin(q1 + q2)
    return J


def oracle_force(p: LegParams, x, gamma: int, M1, M2) -> tuple[np.ndarray, np.ndarray]:
    """(F, N) solving the virtual-work equilibrium (1.1), (1.11), (1.12): J^T (F, N) = G − M."""
    q1, q2 = oracle_angles(p, np.asarray(x, dtype=float), gamma)
    G1, G2 = oracle_gravity(p, q1, q2)
    rhs = np.stack(np.broadcast_arrays(G1 - M1, G2 - M2), axis=-1)[..., None]
    FN = np.linalg.solve(np.swapaxes(oracle_jacobian(p, q1, q2), -1, -2), rhs)[..., 0]
    return FN[..., 0], FN[..., 1]


def oracle_affine(p: LegParams, x: float, gamma: int) -> tuple[np.ndarray, np.ndarray]:
    """(F, N) as affine maps of (M1, M2): rows (coef M1, coef M2, constant), from three solves."""
    F0, N0 = oracle_force(p, x, gamma, 0.0, 0.0)
    F1, N1 = oracle_force(p, x, gamma, 1.0, 0.0)
    F2, N2 = oracle_force(p, x, gamma, 0.0, 1.0)
    return (np.array([F1 - F0, F2 - F0, F0], dtype=float),
            np.array([N1 - N0, N2 - N0, N0], dtype=float))


def lp_optimum(p: LegParams, x: float, gamma: int) -> dict | None:
    """Problem 2.1 by linprog (HiGHS), polished to the exact vertex; None if infeasible.

    HiGHS's primal feasibility tolerance is ~1e-7, far above the 1e-9 we compare to. So the LP
    is solved in scaled variables u_i = M_i/M_i⁰ ∈ [−1, 1] with unit-norm constraint rows, and
    its vertex is then *polished*: the two active constraints (slack < 1e-6) are solved as
    equalities by np.linalg.solve, which is exact to round-off. The optimum is unique when the
    objective lies strictly inside the cone of the two active normals (KKT multipliers > 0).
    """
    f, n = oracle_affine(p, x, gamma)
    scale = np.array([p.M1max, p.M2max])
    fu, nu = f[:2] * scale, n[:2] * scale
    vu, v0 = p.mu * nu - fu, p.mu * n[2] - f[2]
    # rows a·u ≤ b: the box (2.1), F ≥ 0 (2.2), F ≤ μN (2.3)/(2.5)
    rows = [(np.array([1.0, 0.0]), 1.0, "M1"), (np.array([-1.0, 0.0]), 1.0, "M1"),
            (np.array([0.0, 1.0]), 1.0, "M2"), (np.array([0.0, -1.0]), 1.0, "M2")]
    for a, b, name in ((-fu, f[2], "F>=0"), (-vu, v0, "friction")):
        norm = np.linalg.norm(a)
        rows.append((a / norm, b / norm, name))
    A = np.array([r[0] for r in rows[4:]])
    b = np.array([r[1] for r in rows[4:]])
    c = -fu / np.linalg.norm(fu)
    res = linprog(c, A_ub=A, b_ub=b, bounds=[(-1, 1), (-1, 1)], method="highs")
    if res.status == 2:
        return None
    assert res.status == 0, res.message
    slack = np.array([bb - a @ res.x for a, bb, _ in rows])
    active = [i for i in range(len(rows)) if slack[i] < 1e-6]
    pairs = [(i, j) for i, j in itertools.combinations(active, 2)
             if abs(np.linalg.det(np.array([rows[i][0], rows[j][0]]))) > 1e-6]
    i, j = max(pairs, key=lambda ij: abs(np.linalg.det(np.array([rows[ij[0]][0], rows[ij[1]][0]]))))
    Aact = np.array([rows[i][0], rows[j][0]])
    u = np.linalg.solve(Aact, np.array([rows[i][1], rows[j][1]]))
    lam = np.linalg.solve(Aact.T, -c)  # −c = Σ λ a (maximizing fu·u)
    exact_slack = np.array([bb - a @ u for a, bb, _ in rows])
    M = u * scale
    F = f[:2] @ M + f[2]
    return {"F": F, "N": n[:2] @ M + n[2], "M1": M[0], "M2": M[1],
            "unique": bool(np.all(lam > 1e-6)),
            "active": {rows[k][2] for k in range(len(rows)) if exact_slack[k] < 1e-9},
            "scale": np.abs(f[:2]) @ scale + abs(f[2])}


# ------------------------------------------------------------------------------------------
# Random legs (hypothesis)
# ------------------------------------------------------------------------------------------


@st.composite
def legs(draw, massless: bool = False):
    """(LegParams, x, gamma) with the foot reachable and ≥ 1e-3 of the reach interval away
    from the singular ends ±x*, ±x_* (where the coefficients blow up like 1/sqrt(distance))."""
    unit = st.floats(0.0, 1.0)
    l1, l2 = draw(st.floats(0.05, 1.0)), draw(st.floats(0.05, 1.0))
    h = (l1 + l2) * draw(st.floats(0.05, 0.95))
    lo = np.sqrt(max((l1 - l2) ** 2 - h**2, 0.0))
    hi = np.sqrt((l1 + l2) ** 2 - h**2)
    x = draw(st.sampled_from([1.0, -1.0])) * (lo + (hi - lo) * (1e-3 + (1 - 2e-3) * draw(unit)))
    mass = st.just(0.0) if massless else st.floats(0.0, 5.0)
    p = LegParams(
        l1=l1, l2=l2, h=h,
        a1=l1 * draw(st.floats(-1.0, 1.0)), b1=l1 * draw(st.floats(-0.3, 0.3)),
        a2=l2 * draw(st.floats(-1.0, 1.0)), b2=l2 * draw(st.floats(-0.3, 0.3)),
        m1=draw(mass), m2=draw(mass), g=9.81, delta=draw(st.floats(-1.2, 1.2)),
        mu=draw(st.floats(0.05, 2.0)), M1max=draw(st.floats(0.5, 100.0)),
        M2max=draw(st.floats(0.5, 100.0)))
    return p, float(x), draw(st.sampled_from([1, -1]))


RANDOM = settings(max_examples=2000, deadline=None, derandomize=True,
                  suppress_health_check=[HealthCheck.too_slow])


# ------------------------------------------------------------------------------------------
# (1.15)–(1.20): the map (M1, M2) -> (F, N)
# ------------------------------------------------------------------------------------------


def test_ik_matches_triangle_oracle():
    # both are closed forms of the same triangle: 1e-12 rad is round-off on O(1) angles
    rng = np.random.default_rng(0)
    x = rng.uniform(-0.99, 0.99, 200) * FIG2.x_star
    for gamma in (1, -1):
        c = inverse_kinematics(FIG2, x, gamma)
        q1, q2 = oracle_angles(FIG2, x, gamma)
        assert_allclose(c.q1, q1, atol=1e-12, err_msg=f"q1 (1.22), gamma={gamma}")
        assert_allclose(c.q2, q2, atol=1e-12, err_msg=f"q2 (1.22), gamma={gamma}")


@settings(max_examples=300, deadline=None, derandomize=True)
@given(leg=legs(), m=st.tuples(st.floats(-1, 1), st.floats(-1, 1)))
def test_force_map_matches_numerical_equilibrium(leg, m):
    p, x, gamma = leg
    M1, M2 = m[0] * p.M1max, m[1] * p.M2max
    F, N = contact_force(p, x, gamma, M1, M2)
    Fo, No = oracle_force(p, x, gamma, M1, M2)
    # the 2x2 solve loses ~cond(J) ≤ ~1e3 (feet ≥ 1e-3 from the singular ends) × ulp digits:
    # 1e-10 of the force scale (torques / lengths) is round-off
    scale = (p.M1max + p.M2max + p.g * (p.m1 + p.m2) * (p.l1 + p.l2)) / min(p.l1, p.l2, p.h)
    assert_allclose(F, Fo, rtol=0, atol=1e-10 * scale, err_msg="F of (1.20) vs solve of (1.15)")
    assert_allclose(N, No, rtol=0, atol=1e-10 * scale, err_msg="N of (1.20) vs solve of (1.15)")
    # (1.17) inverts (1.20): the torques that give back (F, N)
    M1b, M2b = torques_for_force(p, x, gamma, F, N)
    tscale = p.M1max + p.M2max + p.g * (p.m1 + p.m2) * (p.l1 + p.l2)
    assert_allclose([M1b, M2b], [M1, M2], rtol=0, atol=1e-9 * tscale,
                    err_msg="(M1, M2) from (1.17) at the (F, N) of (1.20)")


@settings(max_examples=300, deadline=None, derandomize=True)
@given(leg=legs())
def test_gravity_torques_match_complex_step_of_potential(leg):
    p, x, gamma = leg
    c = inverse_kinematics(p, x, gamma)
    G1, G2 = gravity_torques(p, c.q1, c.q2)
    G1o, G2o = oracle_gravity(p, c.q1, c.q2)
    # complex step is exact to round-off: 1e-12 of the largest gravity torque m g l
    scale = p.g * (p.m1 + p.m2) * (p.l1 + p.l2) + 1e-300
    assert_allclose([G1, G2], [G1o, G2o], rtol=0, atol=1e-12 * scale, err_msg="G1, G2 of (1.16)")


def _sympy_statics():
    """F, N, G1, G2 and U derived symbolically from the geometry by virtual work."""
    q1, q2, M1, M2, F, N = sp.symbols("q1 q2 M1 M2 F N", real=True)
    l1, l2, a1, b1, a2, b2, m1, m2, g, d = sp.symbols("l1 l2 a1 b1 a2 b2 m1 m2 g delta",
                                                      real=True)

    def rot(t):  # columns: a link's axis (sin t, −cos t) and its CCW normal (cos t, sin t)
        return sp.Matrix([[sp.sin(t), sp.cos(t)], [-sp.cos(t), sp.sin(t)]])

    rC1 = rot(q1) * sp.Matrix([a1, b1])
    rO2 = rot(q1) * sp.Matrix([l1, 0])
    rC2 = rO2 + rot(q1 + q2) * sp.Matrix([a2, b2])
    rP = rO2 + rot(q1 + q2) * sp.Matrix([l2, 0])
    gvec = sp.Matrix([-g * sp.sin(d), -g * sp.cos(d)])  # vertical Y = (sin δ, cos δ) in O1xy
    U = -(m1 * gvec.dot(rC1) + m2 * gvec.dot(rC2))
    G = [sp.diff(U, q) for q in (q1, q2)]
    # (1.1) with Q = M + (F_P, ∂r_P/∂q): −∂U/∂q_i + M_i + (F_P, ∂r_P/∂q_i) = 0
    eqs = [-G[i] + (M1, M2)[i] + sp.Matrix([F, N]).dot(sp.diff(rP, q)) for i, q in enumerate((q1, q2))]
    sol = sp.solve(eqs, [F, N], dict=True)[0]
    syms = (q1, q2, M1, M2, l1, l2, a1, b1, a2, b2, m1, m2, g, d)
    return syms, sol[F], sol[N], G, U


def test_sympy_virtual_work_gives_1_10_1_16_1_20():
    syms, Fs, Ns, G, U = _sympy_statics()
    q1, q2, M1, M2, l1, l2, a1, b1, a2, b2, m1, m2, g, d = syms
    # the printed potential (1.10) and G1, G2 (1.16), symbolically
    U_printed = g * (m1 * (-a1 * sp.cos(q1 + d) + b1 * sp.sin(q1 + d))
                     + m2 * (-l1 * sp.cos(q1 + d) - a2 * sp.cos(q1 + q2 + d) + b2 * sp.sin(q1 + q2 + d)))
    assert sp.simplify(sp.expand_trig(U - U_printed)) == 0, "potential energy (1.10)"
    G2_printed = m2 * g * (a2 * sp.sin(q1 + q2 + d) + b2 * sp.cos(q1 + q2 + d))
    assert sp.simplify(sp.expand_trig(G[1] - G2_printed)) == 0, "G2 of (1.16)"
    # the printed coefficients (1.20), symbolically
    det = l1 * l2 * sp.sin(q2)
    f1 = -sp.sin(q1 + q2) / (l1 * sp.sin(q2))
    n2 = -(l1 * sp.cos(q1) + l2 * sp.cos(q1 + q2)) / det
    assert sp.simplify(sp.diff(Fs, M1) - f1) == 0, "f1 of (1.20)"
    assert sp.simplify(sp.diff(Ns, M2) - n2) == 0, "n2 of (1.20)"
    # every coefficient at random points against the implementation, to 1e-12
    coeff = {"f1": sp.diff(Fs, M1), "f2": sp.diff(Fs, M2), "f0": Fs.subs({M1: 0, M2: 0}),
             "n1": sp.diff(Ns, M1), "n2": sp.diff(Ns, M2), "n0": Ns.subs({M1: 0, M2: 0}),
             "G1": G[0], "G2": G[1]}
    args = (q1, q2, l1, l2, a1, b1, a2, b2, m1, m2, g, d)
    fns = {k: sp.lambdify(args, v, "numpy") for k, v in coeff.items()}
    rng = np.random.default_rng(1)
    for trial in range(20):
        p = LegParams(l1=rng.uniform(0.1, 0.5), l2=rng.uniform(0.1, 0.5), a1=rng.uniform(-0.2, 0.4),
                      b1=rng.uniform(-0.1, 0.1), a2=rng.uniform(-0.2, 0.4), b2=rng.uniform(-0.1, 0.1),
                      m1=rng.uniform(0, 3), m2=rng.uniform(0, 3), delta=rng.uniform(-0.8, 0.8),
                      mu=0.5, h=0.2, M1max=10.0, M2max=5.0)
        p = p.replace(h=0.6 * (p.l1 + p.l2))
        lo = np.sqrt(max((p.l1 - p.l2) ** 2 - p.h**2, 0.0))
        x = rng.choice([-1, 1], 9) * rng.uniform(lo + 0.05 * (p.x_star - lo), 0.95 * p.x_star, 9)
        for gamma in (1, -1):
            k = force_coefficients(p, x, gamma)
            c = k.config
            vals = (c.q1, c.q2, p.l1, p.l2, p.a1, p.b1, p.a2, p.b2, p.m1, p.m2, p.g, p.delta)
            for name, fn in fns.items():
                # exact formulas on both sides, feet ≥ 5% away from singular ends: round-off
                assert_allclose(getattr(k, name), fn(*vals), rtol=1e-12, atol=1e-12,
                                err_msg=f"{name} of (1.16)/(1.20), trial {trial}, gamma={gamma}")


def test_v_coefficients_and_determinant_identity_2_5_2_18():
    # (2.5) v_i = μ n_i − f_i and (2.18) f2 v1 − f1 v2 = 2μ/(γA), both exact identities
    x = np.linspace(-0.95, 0.95, 101) * FIG2.x_star
    for gamma in (1, -1):
        k = force_coefficients(FIG2, x, gamma)
        # (2.18) is an algebraic identity in the (1.20) coefficients: round-off at 1e-10 rel
        assert_allclose(k.f2 * k.v1 - k.f1 * k.v2, 2 * FIG2.mu / (gamma * k.config.A),
                        rtol=1e-10, err_msg=f"(2.18) f2 v1 - f1 v2, gamma={gamma}")
        assert_allclose(k.v1, FIG2.mu * k.n1 - k.f1, rtol=1e-14, err_msg="v1 of (2.5)")


@pytest.mark.parametrize("gamma", [1, -1], ids=["gamma+1", "gamma-1"])
def test_corrected_3_19_coefficients(gamma):
    # (3.19) as derived from (1.22) into (1.20); the printed f1 has "+γx" where "−γx" is right
    # (docs/errata.md). Round-off only: 1e-10 relative.
    p = FIG2
    x = np.linspace(-0.99, 0.99, 99) * p.x_star
    k = force_coefficients(p, x, gamma)
    A, r2, w = k.config.A, x**2 + p.h**2, x**2 + p.h**2 - p.l1**2 + p.l2**2
    assert_allclose(k.f1, -(p.h * A - gamma * x * w) / (r2 * A), rtol=1e-10, err_msg="f1 (3.19)")
    assert_allclose(k.f2, -2 * gamma * x / A, rtol=1e-10, err_msg="f2 (3.19)")
    assert_allclose(k.n1, -(x * A + gamma * p.h * w) / (r2 * A), rtol=1e-10, err_msg="n1 (3.19)")
    assert_allclose(k.n2, 2 * gamma * p.h / A, rtol=1e-10, err_msg="n2 (3.19)")
    printed_f1 = -(p.h * A + gamma * x * w) / (r2 * A)
    # the printed sign is wrong wherever x ≠ 0: it misses by far more than round-off
    assert np.max(np.abs(printed_f1 - k.f1)) > 1.0, "printed (3.19) f1 should differ"


# ------------------------------------------------------------------------------------------
# Problem 2.1 against linprog
# ------------------------------------------------------------------------------------------

_REGIME_OF_ACTIVE = {frozenset({"M1", "M2"}): Regime.BOX_VERTEX,
                     frozenset({"friction", "M2"}): Regime.FRICTION_EDGE_M2,
                     frozenset({"friction", "M1"}): Regime.FRICTION_EDGE_M1}


@RANDOM
@given(leg=legs())
def test_max_friction_matches_linprog(leg):
    p, x, gamma = leg
    opt = max_friction(p, x, gamma, errors="report")
    lp = lp_optimum(p, x, gamma)
    if lp is None:
        assert opt.regime[()] is Regime.INFEASIBLE, f"linprog: infeasible; got {opt.regime[()]}"
        return
    assert opt.regime[()] is not Regime.INFEASIBLE, f"linprog found F*={lp['F']}"
    # both sides are exact vertices of the same LP: 1e-9 of the size of the terms of F
    assert_allclose(opt.F, lp["F"], rtol=1e-9, atol=1e-9 * lp["scale"], err_msg="F* vs linprog")
    if lp["unique"]:
        tol = 1e-9 * (p.M1max + p.M2max)
        assert_allclose([opt.M1, opt.M2], [lp["M1"], lp["M2"]], rtol=0, atol=tol,
                        err_msg="optimal torques (M1*, M2*) vs linprog")
        expected = _REGIME_OF_ACTIVE.get(frozenset(lp["active"]))
        if expected is not None:  # a vertex with 3 active constraints fits two regimes
            assert opt.regime[()] is expected, f"regime: LP active set {lp['active']}"
    # (2.2), (2.3) at the optimum, to round-off of the force scale
    assert opt.F >= -1e-9 * lp["scale"] and opt.F <= p.mu * opt.N + 1e-9 * lp["scale"] * (1 + p.mu)


_SPECIAL = {
    "x=0 (f2=0)": lambda p: 0.0,
    "x=-mu h (jamming edge)": lambda p: -p.mu * p.h,
    "x=x0 (f1=0, link 2 normal to the plane)": lambda p: np.sqrt(p.l1**2 - (p.h - p.l2) ** 2),
    "x=-x0": lambda p: -np.sqrt(p.l1**2 - (p.h - p.l2) ** 2),
}


@pytest.mark.parametrize("heavy", [False, True], ids=["massless", "heavy"])
@pytest.mark.parametrize("where", list(_SPECIAL))
def test_max_friction_at_degenerate_points_matches_linprog(where, heavy):
    # points where a coefficient vanishes, so a sign in (2.21)/(2.19) is a tie
    p = FIG2.replace(m1=0.5, m2=0.5, delta=0.1) if heavy else FIG2
    x = float(_SPECIAL[where](p))
    for gamma in (1, -1):
        opt, lp = max_friction(p, x, gamma), lp_optimum(p, x, gamma)
        # exact vertices of the same LP: 1e-9 of the size of the terms of F
        assert_allclose(opt.F, lp["F"], rtol=1e-9, atol=1e-9 * lp["scale"],
                        err_msg=f"F* at {where}, gamma={gamma}")


@settings(max_examples=300, deadline=None, derandomize=True)
@given(leg=legs())
def test_sufficient_condition_2_9_implies_solvable(leg):
    p, x, gamma = leg
    if sufficient_condition(p, x, gamma):
        opt = max_friction(p, x, gamma, errors="report")
        assert opt.regime[()] is not Regime.INFEASIBLE, "(2.9) holds but no solution"
    c26, c27 = no_solution_conditions(p, x, gamma)
    if c26 or c27:
        assert lp_optimum(p, x, gamma) is None, "(2.6)/(2.7) hold but linprog is feasible"


@settings(max_examples=300, deadline=None, derandomize=True)
@given(leg=legs())
def test_printed_2_19_2_20_on_the_friction_edge(leg):
    # the printed closed forms (2.19)-(2.20) (written with (2.18)) vs the optimum, heavy legs
    p, x, gamma = leg
    opt = max_friction(p, x, gamma, errors="report")
    r = opt.regime[()]
    if not r.friction_edge:
        return
    k = opt.coefficients
    A, M10, M20 = k.config.A, p.M1max, p.M2max
    if r is Regime.FRICTION_EDGE_M2:
        assert abs(k.v2 * np.sign(gamma * k.v1) * M20 + k.v0) <= abs(k.v1) * M10 * (1 + 1e-12)
        F = 2 * p.mu * M20 / (A * abs(k.v1)) + (k.f0 * k.v1 - k.f1 * k.v0) / k.v1
        M1 = -gamma * k.v2 / abs(k.v1) * M20 - k.v0 / k.v1
        M2 = M20 * np.sign(gamma * k.v1)
    else:  # corrected condition: printed "+ v0" (docs/errata.md)
        assert abs(k.v1 * np.sign(gamma * k.v2) * M10 - k.v0) <= abs(k.v2) * M20 * (1 + 1e-12)
        F = 2 * p.mu * M10 / (A * abs(k.v2)) + (k.f0 * k.v2 - k.f2 * k.v0) / k.v2
        M1 = -M10 * np.sign(gamma * k.v2)
        M2 = gamma * k.v1 / abs(k.v2) * M10 - k.v0 / k.v2
    # a different algebraic path to the same vertex: round-off of the force/torque scale
    scale = np.abs(k.f1) * M10 + np.abs(k.f2) * M20 + np.abs(k.f0)
    assert_allclose(opt.F, F, rtol=0, atol=1e-10 * scale, err_msg="F* of (2.19)")
    assert_allclose([opt.M1, opt.M2], [M1, M2], rtol=0, atol=1e-9 * (M10 + M20),
                    err_msg="torques (2.20)")


def test_printed_2_19_second_condition_has_wrong_sign_of_v0():
    # case 2 of (2.19): M1 = −M1⁰ sign(γv2) on the line (2.13) gives M2 = (v1 M1⁰ sign(γv2) − v0)/v2,
    # so |M2| ≤ M2⁰ ⇔ |v1 sign(γv2) M1⁰ − v0| ≤ |v2| M2⁰; printed: "+ v0". A heavy leg (found by
    # hypothesis) where the optimum is case 2 (checked by linprog) and the printed test fails:
    p = LegParams(l1=1.0, l2=0.5, a1=0.0, b1=0.0, a2=-0.5, b2=0.0, m1=0.0, m2=2.0, delta=-1.0,
                  mu=1.0, h=0.75, M1max=5.0, M2max=9.0)
    x, gamma = 0.649519052838329, 1
    opt, lp = max_friction(p, x, gamma), lp_optimum(p, x, gamma)
    assert opt.regime[()] is Regime.FRICTION_EDGE_M1 and lp["active"] == {"friction", "M1"}
    assert_allclose(opt.F, lp["F"], rtol=1e-9, err_msg="F* vs linprog")
    k = opt.coefficients
    s = np.sign(gamma * k.v2)
    assert abs(k.v1 * s * p.M1max - k.v0) <= abs(k.v2) * p.M2max, "corrected condition holds"
    # (26.23 > 26.13 N·m: a margin 1e12 times the round-off)
    assert abs(k.v1 * s * p.M1max + k.v0) > abs(k.v2) * p.M2max, "printed condition fails"
    # and case 1's condition fails too, so the printed (2.19) would declare no solution
    assert abs(k.v2 * np.sign(gamma * k.v1) * p.M2max + k.v0) > abs(k.v1) * p.M1max


def test_3_2_makes_the_problem_solvable_but_gravity_still_matters():
    # §3 says that under (3.2) M_i⁰ ≥ G_i* "one may put G1 = G2 = 0 (a massless leg)". (3.2)
    # does imply (2.9) everywhere, but F* changes by about G*/M⁰ (docs/errata.md).
    base = FIG2
    heavy = FIG2.replace(m1=1.0, m2=1.0)
    G1s = heavy.g * (heavy.m1 * np.hypot(heavy.a1, heavy.b1)
                     + heavy.m2 * (heavy.l1 + np.hypot(heavy.a2, heavy.b2)))  # (3.1)
    G2s = heavy.g * heavy.m2 * np.hypot(heavy.a2, heavy.b2)
    assert G1s <= heavy.M1max and G2s <= heavy.M2max, "(3.2) holds for this leg"
    x = np.linspace(-0.999, 0.999, 2001) * heavy.x_star
    for gamma in (1, -1):
        assert np.all(sufficient_condition(heavy, x, gamma)), "(3.2) implies (2.9)"
        rel = np.abs(max_friction(heavy, x, gamma).F / max_friction(base, x, gamma).F - 1)
        # G1*/M1⁰ = 7 %, G2*/M2⁰ = 10 %: the change of F* is of that order, not round-off
        assert 0.02 < rel.max() < 0.2, f"max relative change of F* by gravity: {rel.max():.3f}"


def test_vectorized_equals_pointwise():
    # the vector path must be the scalar path elementwise (same floating operations): exact
    p = FIG2.replace(m1=1.2, m2=0.7, delta=0.1)
    x = np.linspace(-0.99, 0.99, 57).reshape(3, 19) * p.x_star
    for gamma in (1, -1):
        opt = max_friction(p, x, gamma, errors="report")
        assert opt.F.shape == x.shape and opt.regime.shape == x.shape
        for idx in np.ndindex(x.shape):
            one = max_friction(p, x[idx], gamma, errors="report")
            assert_allclose(one.F, opt.F[idx], rtol=1e-15, err_msg=f"F* at x={x[idx]}")
            assert one.regime[()] is opt.regime[idx]


# ------------------------------------------------------------------------------------------
# §3: the bound (3.12)
# ------------------------------------------------------------------------------------------


def _random_massless_legs(n: int, seed: int):
    rng = np.random.default_rng(seed)
    for _ in range(n):
        l1, l2 = rng.uniform(0.05, 1.0, 2)
        yield LegParams.uniform_rods(l1=l1, l2=l2, h=(l1 + l2) * rng.uniform(0.05, 0.95),
                                     mu=rng.uniform(0.05, 2.0), M1max=rng.uniform(0.5, 100.0),
                                     M2max=rng.uniform(0.5, 100.0))


def _interior_grid(p: LegParams, n: int = 2001) -> np.ndarray:
    x = np.linspace(-p.x_star, p.x_star, n)[1:-1]
    return x[(np.abs(x) > (p.x_sub or 0.0) * (1 + 1e-9)) & (np.abs(p.x_star - np.abs(x)) > 1e-12)]


def test_friction_bound_3_12_bounds_massless_optimum():
    for i, p in enumerate(_random_massless_legs(200, seed=2)):
        x = _interior_grid(p)
        bound = friction_bound(p, x)
        assert np.all(np.isinf(bound) == jamming(p, x)), "(3.12) is +inf exactly on -mu h <= x < 0"
        for gamma in (1, -1):
            F = max_friction(p, x, gamma).F
            # F* ≤ (3.12) is an exact inequality; 1e-9 relative allows for round-off in F*
            excess = np.max((F - bound * (1 + 1e-9))[np.isfinite(bound)], initial=-np.inf)
            assert excess <= 0, f"leg {i} gamma={gamma}: F* exceeds (3.12) by {excess} N"


def test_friction_bound_heavy_bounds_heavy_optimum():
    rng = np.random.default_rng(3)
    for p in _random_massless_legs(100, seed=4):
        p = p.replace(m1=rng.uniform(0, 3), m2=rng.uniform(0, 3), delta=rng.uniform(-0.5, 0.5))
        x = _interior_grid(p, 401)
        for gamma in (1, -1):
            opt = max_friction(p, x, gamma, errors="report")
            ok = opt.valid & ~jamming(p, x)
            bound = friction_bound_heavy(p, x[ok], gamma)
            # exact inequality of Problem 3.1 with G1: round-off allowance 1e-9 relative
            assert np.all(opt.F[ok] <= bound * (1 + 1e-9) + 1e-12), "heavy F* exceeds its bound"


@pytest.mark.parametrize("kappa", [1.0, 1.5, 4.0], ids=["kappa=1", "kappa=1.5", "kappa=4"])
def test_bound_attained_at_reach_ends_when_kappa_ge_1(kappa):
    # §3 4°: if M1⁰ l2 ≤ M2⁰ (l1 + l2), F*(x*) reaches (3.12), and so does F*(−x*) if μh < x*.
    # F* → its limit like sqrt(x* − |x|) (3.21): at 1e-12 x* from the end the gap is ~1e-6 rel.
    p = FIG2.replace(M2max=kappa * FIG2.M1max * FIG2.l2 / (FIG2.l1 + FIG2.l2))
    assert p.mu * p.h < p.x_star
    x = np.array([1.0, -1.0]) * p.x_star * (1 - 1e-12)
    bound = p.M1max * p.mu / (p.x_star + np.array([1.0, -1.0]) * p.mu * p.h)
    for gamma in (1, -1):
        assert_allclose(max_friction(p, x, gamma).F, bound, rtol=1e-5,
                        err_msg=f"F*(±x*) vs (3.12), gamma={gamma}")


def test_bound_not_attained_at_reach_ends_when_kappa_lt_1():
    # the converse of 4° (§4.1): κ < 1 ⇒ F*(±x*) = κ × (3.12) < (3.12); same 1e-5 as above
    p = FIG2  # κ = 8.6·0.32/(43·0.17) ≈ 0.376
    x = np.array([1.0, -1.0]) * p.x_star * (1 - 1e-12)
    bound = friction_bound(p, x)
    assert_allclose(max_friction(p, x, 1).F, p.kappa * bound, rtol=1e-5, err_msg="F*(±x*)/(3.12) = κ")


# ------------------------------------------------------------------------------------------
# bad input
# ------------------------------------------------------------------------------------------


@pytest.mark.parametrize("field,value", [("l1", -0.1), ("l2", 0.0), ("h", -1.0), ("mu", -0.2),
                                         ("m1", -1.0), ("m2", -0.5), ("M1max", -43.0),
                                         ("M2max", 0.0), ("g", -9.81), ("delta", 2.0),
                                         ("a1", float("nan"))],
                         ids=lambda v: str(v))
def test_nonphysical_parameters_raise(field, value):
    with pytest.raises(InvalidParameterError, match=f"LegParams.{field}"):
        FIG2.replace(**{field: value})


def test_unreachable_foot_raises_and_is_reported():
    x = np.array([0.1, 0.5, -0.1])  # 0.5 m > x* ≈ 0.21 m
    with pytest.raises(UnreachableFootError, match=r"\(1.24\).*0.5"):
        max_friction(FIG2, x, 1)
    opt = max_friction(FIG2, x, 1, errors="report")
    assert opt.regime[1] is Regime.UNREACHABLE and np.isnan(opt.F[1]) and np.isnan(opt.M1[1])
    assert list(opt.valid) == [True, False, True]
    good = max_friction(FIG2, x[[0, 2]], 1)
    assert_allclose(opt.F[[0, 2]], good.F, rtol=0, err_msg="valid entries unaffected by a bad one")


def test_folded_leg_inside_x_sub_is_unreachable():
    p = LegParams.uniform_rods(l1=0.5, l2=0.1, mu=0.2, h=0.24, M1max=43.0, M2max=8.6)
    assert_allclose(p.x_sub, np.sqrt(0.4**2 - 0.24**2), rtol=1e-15, err_msg="x_* of (3.14)")
    with pytest.raises(UnreachableFootError, match=r"\(1.24\)"):
        max_friction(p, 0.1, 1)  # |x| < x_*: O1P shorter than l1 − l2


@pytest.mark.parametrize("where", ["x*", "-x*", "x_*"])
def test_singular_knee_raises_and_is_reported(where):
    p = LegParams.uniform_rods(l1=0.5, l2=0.1, mu=0.2, h=0.24, M1max=43.0, M2max=8.6)
    x = {"x*": p.x_star, "-x*": -p.x_star, "x_*": p.x_sub}[where]
    with pytest.raises(SingularConfigurationError, match=r"\(1.20\) requires sin q2"):
        max_friction(p, [0.45, x], -1)
    opt = max_friction(p, [0.45, x], -1, errors="report")
    assert opt.regime[1] is Regime.SINGULAR and np.isnan(opt.F[1]) and np.isfinite(opt.F[0])


def _infeasible_leg():
    """A heavy leg with tiny torque limits: gravity alone exceeds them, (2.9) fails."""
    return LegParams.uniform_rods(l1=0.3, l2=0.3, m1=5.0, m2=5.0, mu=0.3, h=0.4, M1max=0.2,
                                  M2max=0.1, delta=0.4)


@pytest.mark.parametrize("which", ["(2.6)", "(2.7)"])
def test_infeasible_torques_raise_naming_the_condition(which):
    p = _infeasible_leg()
    x = np.linspace(-0.99, 0.99, 400) * p.x_star
    found = False
    for gamma in (1, -1):
        c26, c27 = no_solution_conditions(p, x, gamma)
        mask = c26 if which == "(2.6)" else c27 & ~c26
        if not mask.any():
            continue
        found = True
        x0 = x[mask][0]
        with pytest.raises(InfeasibleTorqueLimitsError, match=rf"\{which[:-1]}\) holds"):
            max_friction(p, x0, gamma)
        assert lp_optimum(p, float(x0), gamma) is None, "linprog must agree: no solution"
    assert found, f"test leg should have feet where {which} holds"


def test_infeasible_entries_reported_per_element():
    p = _infeasible_leg()
    x = np.linspace(-0.99, 0.99, 400) * p.x_star
    opt = max_friction(p, x, 1, errors="report")
    bad = opt.regime == Regime.INFEASIBLE
    assert bad.any() and (~bad).any(), "the test leg should be infeasible only somewhere"
    assert np.all(np.isnan(opt.F[bad])) and np.all(np.isfinite(opt.F[~bad]))
    assert np.array_equal(np.isnan(opt.F), ~opt.valid), "NaN exactly where flagged, never silent"
    with pytest.raises(InfeasibleTorqueLimitsError, match=r"Problem 2.1 has no solution"):
        max_friction(p, x, 1)


@pytest.mark.parametrize("kwargs,match", [({"gamma": 0}, "gamma"), ({"gamma": 2}, "gamma"),
                                          ({"errors": "ignore"}, "errors"),
                                          ({"x": float("nan")}, "finite")],
                         ids=["gamma=0", "gamma=2", "errors=ignore", "x=nan"])
def test_bad_call_arguments_raise(kwargs, match):
    args = {"x": 0.1, "gamma": 1} | kwargs
    with pytest.raises(InvalidParameterError, match=match):
        max_friction(FIG2, **args)
