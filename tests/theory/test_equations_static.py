"""Equations of Bolotnik & Kumakshev (1997) that no other test checks, derived afresh.

Each test derives a numbered equation from the definitions of §1 (the frames and angles as the
text defines them, the geometry of the triangle O1 O2 P) or checks it against an oracle (scipy's
linprog of the linear programs of §2 and §3), and compares with the printed form. The printed
forms are transcribed here literally; the symbols are the paper's.

Geometric definitions used throughout (§1): the frame O1xy has y from the plane towards O1; an
axis "at the angle q from the negative y ray, counter-clockwise" has the unit vector R(q)(0, −1),
R the counter-clockwise rotation; the y-axis of each frame is its x-axis turned by +90°. The
inclination δ turns the horizontal X into the plane's direction x counter-clockwise (the reading
under which Γ1 of (1.8) is a rotation and (1.10) holds; the plane rises along +x for δ > 0).
"""

from __future__ import annotations

import numpy as np
import pytest
import sympy as sp
from numpy.testing import assert_allclose
from scipy.optimize import linprog

from legval.theory.static_force import (
    LegParams,
    contact_force,
    force_coefficients,
    gravity_torques,
    inverse_kinematics,
    max_friction,
)

q1, q2, d = sp.symbols("q1 q2 delta", real=True)
l1, l2, h = sp.symbols("l1 l2 h", positive=True)
a1, b1, a2, b2 = sp.symbols("a1 b1 a2 b2", real=True)
m1, m2, g = sp.symbols("m1 m2 g", nonnegative=True)
F, N, M1, M2 = sp.symbols("F N M1 M2", real=True)


def _rot(t) -> sp.Matrix:
    """Counter-clockwise rotation by t."""
    return sp.Matrix([[sp.cos(t), -sp.sin(t)], [sp.sin(t), sp.cos(t)]])


DOWN = sp.Matrix([0, -1])  # the negative y ray of O1xy
#: unit vectors of x', y' (link 1) and x'', y'' (link 2) in O1xy, from the definitions of §1
EX1 = _rot(q1) * DOWN
EY1 = _rot(sp.pi / 2) * EX1
EX2 = _rot(q1 + q2) * DOWN
EY2 = _rot(sp.pi / 2) * EX2
#: the horizontal X and the vertical Y in O1xy: x = X turned by δ, so X = x turned by −δ
EX_WORLD = _rot(-d) * sp.Matrix([1, 0])
EY_WORLD = _rot(-d) * sp.Matrix([0, 1])


def _zero(expr) -> bool:
    """True when a trigonometric expression (or every entry of a matrix) simplifies to 0."""
    entries = list(expr) if isinstance(expr, sp.MatrixBase) else [expr]
    return all(sp.simplify(sp.expand_trig(sp.expand(e))) == 0 for e in entries)


# ------------------------------------------------------------------------------------------
# §1: (1.8), (1.9), (1.13)–(1.17), (1.21), (1.23)–(1.24)
# ------------------------------------------------------------------------------------------


def test_1_8_direction_cosines_and_1_9_centre_of_mass():
    # symbolic identities: exact (no tolerance)
    G1 = sp.Matrix([[sp.cos(d), sp.sin(d)], [-sp.sin(d), sp.cos(d)]])       # printed (1.8)
    G2 = sp.Matrix([[sp.sin(q1), sp.cos(q1)], [-sp.cos(q1), sp.sin(q1)]])
    G3 = sp.Matrix([[sp.sin(q1 + q2), sp.cos(q1 + q2)], [-sp.cos(q1 + q2), sp.sin(q1 + q2)]])
    # the columns of a direction-cosine matrix are the frame's axes expressed in O1xy
    assert _zero(G1 - EX_WORLD.row_join(EY_WORLD)), "Γ1 of (1.8)"
    assert _zero(G2 - EX1.row_join(EY1)), "Γ2 of (1.8)"
    assert _zero(G3 - EX2.row_join(EY2)), "Γ3 of (1.8)"
    for name, G in (("Γ1", G1), ("Γ2", G2), ("Γ3", G3)):
        assert _zero(G.T * G - sp.eye(2)) and _zero(G.det() - 1), f"{name} is a rotation"
    # (1.9): m r_C and g in O1xy, against (1.3)–(1.7) assembled from the axis vectors
    mrC_printed = m1 * G2 * sp.Matrix([a1, b1]) + m2 * (G2 * sp.Matrix([l1, 0])
                                                       + G3 * sp.Matrix([a2, b2]))
    mrC = m1 * (a1 * EX1 + b1 * EY1) + m2 * (l1 * EX1 + a2 * EX2 + b2 * EY2)
    assert _zero(mrC_printed - mrC), "m r_C of (1.9)"
    g_printed = G1 * sp.Matrix([0, -g])
    assert _zero(g_printed + g * EY_WORLD), "g of (1.9): −g times the vertical"
    # (1.9) in (1.2) gives the printed (1.10)
    U = -g_printed.dot(mrC_printed)
    U_printed = g * (m1 * (-a1 * sp.cos(q1 + d) + b1 * sp.sin(q1 + d))
                     + m2 * (-l1 * sp.cos(q1 + d) - a2 * sp.cos(q1 + q2 + d) + b2 * sp.sin(q1 + q2 + d)))
    assert _zero(U - U_printed), "(1.9) substituted into (1.2) is (1.10)"


def test_1_13_1_14_generalized_reaction_forces():
    # symbolic identities: exact
    rP = l1 * EX1 + l2 * EX2                                                # O1O2 + O2P
    rP_printed = sp.Matrix([l1 * sp.sin(q1) + l2 * sp.sin(q1 + q2),
                            -l1 * sp.cos(q1) - l2 * sp.cos(q1 + q2)])       # (1.13)
    assert _zero(rP - rP_printed), "r_P of (1.13)"
    FP = sp.Matrix([F, N])
    R = [FP.dot(rP.diff(q)) for q in (q1, q2)]                              # the rule (1.12)
    R_printed = [F * (l1 * sp.cos(q1) + l2 * sp.cos(q1 + q2)) + N * (l1 * sp.sin(q1) + l2 * sp.sin(q1 + q2)),
                 l2 * (F * sp.cos(q1 + q2) + N * sp.sin(q1 + q2))]         # (1.14)
    assert _zero(R[0] - R_printed[0]), "R_q1 of (1.14)"
    assert _zero(R[1] - R_printed[1]), "R_q2 of (1.14)"
    # (1.12) is virtual work: the work of F_P on a small displacement of the joints, numerically
    vals = {q1: 0.4, q2: -1.1, l1: 0.15, l2: 0.19, F: 3.0, N: 7.0}
    f = sp.lambdify((q1, q2), FP.dot(rP).subs({k: v for k, v in vals.items() if k not in (q1, q2)}))
    e = 1e-6
    for i, q in enumerate((q1, q2)):
        dq = np.eye(2)[i] * e
        work = (f(vals[q1] + dq[0], vals[q2] + dq[1]) - f(vals[q1] - dq[0], vals[q2] - dq[1])) / (2 * e)
        # central difference of a smooth O(1) function: truncation ~e² = 1e-12, round-off ~1e-10
        assert abs(work - float(R_printed[i].subs(vals))) < 1e-8, f"virtual work of F_P along {q}"


def test_1_15_1_16_1_17_equilibrium_from_virtual_work():
    # symbolic identities: exact
    U = g * (m1 * (-a1 * sp.cos(q1 + d) + b1 * sp.sin(q1 + d))
             + m2 * (-l1 * sp.cos(q1 + d) - a2 * sp.cos(q1 + q2 + d) + b2 * sp.sin(q1 + q2 + d)))
    u1, u12 = q1 + d, q1 + q2 + d
    G_printed = [g * (m1 * (a1 * sp.sin(u1) + b1 * sp.cos(u1))
                      + m2 * (l1 * sp.sin(u1) + a2 * sp.sin(u12) + b2 * sp.cos(u12))),
                 m2 * g * (a2 * sp.sin(u12) + b2 * sp.cos(u12))]            # (1.16)
    R = [F * (l1 * sp.cos(q1) + l2 * sp.cos(q1 + q2)) + N * (l1 * sp.sin(q1) + l2 * sp.sin(q1 + q2)),
         l2 * (F * sp.cos(q1 + q2) + N * sp.sin(q1 + q2))]                 # (1.14)
    for i, (q, M) in enumerate(((q1, M1), (q2, M2))):
        assert _zero(G_printed[i] - U.diff(q)), f"G{i + 1} of (1.16) is ∂U/∂q{i + 1} of (1.10)"
        # (1.1) with (1.11): −∂U/∂q + M + R = 0  ⇔  the printed row of (1.15): R = −M + G
        assert _zero((-U.diff(q) + M + R[i]) - (R[i] - (-M + G_printed[i]))), f"row {i + 1} of (1.15)"
    # (1.17): the rows of (1.15) with x from (1.13) and y = −h
    x_ = l1 * sp.sin(q1) + l2 * sp.sin(q1 + q2)
    h_ = l1 * sp.cos(q1) + l2 * sp.cos(q1 + q2)
    lhs17 = [F * h_ + N * x_, F * (h_ - l1 * sp.cos(q1)) + N * (x_ - l1 * sp.sin(q1))]
    assert _zero(lhs17[0] - R[0]) and _zero(lhs17[1] - R[1]), "(1.17) is (1.15) with y = −h"


@pytest.mark.parametrize("q2_value", [0, sp.pi], ids=["straight q2=0", "folded q2=pi"])
def test_1_21_compatibility_of_the_straight_or_folded_leg(q2_value):
    # (1.15) reads J^T (F, N) = G − M with J^T from the geometry (∂r_P/∂q); at sin q2 = 0 it is
    # singular and solvable iff G − M lies in its column space
    rP = l1 * EX1 + l2 * EX2
    JT = sp.Matrix([[rP[0].diff(q), rP[1].diff(q)] for q in (q1, q2)]).subs(q2, q2_value)
    JT = sp.simplify(JT)
    assert sp.simplify(JT.det()) == 0, "J^T is singular at sin q2 = 0 (exact)"
    c2 = sp.cos(q2_value)
    # the printed (1.21) as the vanishing of w·(G − M) with w = (l2 cos q2, −(l1 + l2 cos q2))
    w = sp.Matrix([[l2 * c2, -(l1 + l2 * c2)]])
    assert _zero(w * JT), "w annihilates J^T: it is the compatibility condition's normal"
    # numerically, with l1 ≠ l2 (l1 + l2 cos q2 ≠ 0): lstsq residual vs (1.21)
    rng = np.random.default_rng(21)
    JTn = sp.lambdify((q1, l1, l2), JT)
    for _ in range(50):
        L1, L2, Q1 = rng.uniform(0.1, 1.0), rng.uniform(0.1, 1.0), rng.uniform(-np.pi, np.pi)
        lever = L1 + L2 * float(c2)                        # l1 + l2 cos q2, the denominator of (1.21)
        if abs(lever) < 0.05:
            continue                                       # folded with l1 ≈ l2: (1.21) degenerates
        A = np.array(JTn(Q1, L1, L2), dtype=float)
        G1, G2, M1v = rng.uniform(-5, 5, 3)
        M2_ok = G2 + L2 * float(c2) / lever * (M1v - G1)                  # printed (1.21)
        offset = rng.uniform(0.5, 2.0)
        off_distance = abs(lever) * offset / np.hypot(L2 * float(c2), lever)     # |w·Δb|/|w|
        for M2v, expected in ((M2_ok, 0.0), (M2_ok + offset, off_distance)):
            b = np.array([G1 - M1v, G2 - M2v])
            z = np.linalg.lstsq(A, b, rcond=None)[0]
            # the residual of (1.15) is the distance of G − M from the column space of J^T:
            # 0 on (1.21), |w·(G − M)|/|w| off it; lstsq on O(1) numbers: round-off 1e-10
            assert abs(np.linalg.norm(A @ z - b) - expected) < 1e-10, f"(1.21), M2 − M2(1.21) = {M2v - M2_ok}"


def test_1_22_1_23_1_24_3_13_3_14_radical_and_reach():
    # symbolic identities: exact
    R2 = sp.symbols("R2", positive=True)                                  # x² + h²
    A2 = 2 * (l1**2 + l2**2) * R2 - R2**2 - (l1**2 - l2**2) ** 2            # (1.23) squared
    c = sp.sqrt(R2)
    heron16 = (l1 + l2 + c) * (-l1 + l2 + c) * (l1 - l2 + c) * (l1 + l2 - c)
    # A = 4 × the area of the triangle O1 O2 P (Heron's formula, 16·area²)
    assert sp.expand(A2 - heron16) == 0, "A² of (1.23) is 16·area²(O1O2P)"
    # with cos q2 of (1.22) (the law of cosines), sin²q2 = A²/(2 l1 l2)²: |sin q2| of (1.22)
    cos_q2 = (R2 - l1**2 - l2**2) / (2 * l1 * l2)
    assert sp.simplify(1 - cos_q2**2 - A2 / (2 * l1 * l2) ** 2) == 0, "sin q2 = ∓A/(2 l1 l2)"
    # (1.24): A² ≥ 0 exactly between its roots (l1 − l2)², (l1 + l2)² (leading coefficient −1)
    assert sp.expand(A2 + (R2 - (l1 - l2) ** 2) * (R2 - (l1 + l2) ** 2)) == 0, "roots of A² (1.24)"
    # (3.13)/(3.14): at x = ±x*, ±x_* the radical vanishes and the knee is straight/folded
    for R2_end, cos_end in (((l1 + l2) ** 2, 1), ((l1 - l2) ** 2, -1)):
        assert sp.expand(A2.subs(R2, R2_end)) == 0
        assert sp.simplify(cos_q2.subs(R2, R2_end) - cos_end) == 0


# ------------------------------------------------------------------------------------------
# §2: (2.8), (2.10)–(2.17), (2.21); and (1.18)–(1.19) as encoded by Problem 2.1
# ------------------------------------------------------------------------------------------


def _random_heavy_legs(n: int, seed: int):
    """(LegParams, x, gamma): random heavy legs, the foot ≥ 1e-3 of the reach away from the
    singular ends (where the coefficients blow up like 1/√distance)."""
    rng = np.random.default_rng(seed)
    for _ in range(n):
        L1, L2 = rng.uniform(0.05, 1.0, 2)
        H = (L1 + L2) * rng.uniform(0.05, 0.95)
        p = LegParams(l1=L1, l2=L2, h=H, a1=L1 * rng.uniform(-1, 1), b1=L1 * rng.uniform(-0.3, 0.3),
                      a2=L2 * rng.uniform(-1, 1), b2=L2 * rng.uniform(-0.3, 0.3),
                      m1=rng.uniform(0, 5), m2=rng.uniform(0, 5), delta=rng.uniform(-1.2, 1.2),
                      mu=rng.uniform(0.05, 2.0), M1max=rng.uniform(0.5, 100), M2max=rng.uniform(0.5, 100))
        lo = np.sqrt(max((L1 - L2) ** 2 - H**2, 0.0))
        x = rng.choice([-1, 1]) * (lo + (p.x_star - lo) * rng.uniform(1e-3, 1 - 1e-3))
        yield p, float(x), int(rng.choice([1, -1]))


def test_2_8_zero_reaction_needs_the_gravity_torques():
    for p, x, gamma in _random_heavy_legs(300, seed=8):
        c = inverse_kinematics(p, x, gamma)
        G1, G2 = gravity_torques(p, c.q1, c.q2)
        F0, N0 = contact_force(p, x, gamma, G1, G2)                       # (1.20) at (2.8)
        k = force_coefficients(p, x, gamma)
        # F = f1 G1 + f2 G2 + f0 cancels terms of size |f_i G_i|: round-off 1e-12 of that
        scale = abs(k.f1 * G1) + abs(k.f2 * G2) + abs(k.n1 * G1) + abs(k.n2 * G2) + 1e-300
        assert abs(F0) <= 1e-12 * scale and abs(N0) <= 1e-12 * scale, "(2.8): M = G gives F = N = 0"


def _lp_literal(p: LegParams, k: dict) -> tuple[float, np.ndarray]:
    """max F over the box (2.1) subject to F ≥ 0 (2.2), N ≥ 0 (1.18) and |F| ≤ μN (1.19) written
    as its two inequalities — the constraints of §1 literally, not the reduced (2.2)–(2.3).
    Solved in u = M/M⁰ ∈ [−1, 1]² with unit-norm rows (HiGHS tolerances ~1e-7 then apply to
    quantities of order 1). ``k``: the (1.20) coefficients as floats. Returns (F*, M*)."""
    s = np.array([p.M1max, p.M2max])
    f, n = np.array([k["f1"], k["f2"]]) * s, np.array([k["n1"], k["n2"]]) * s
    f0, n0, mu = k["f0"], k["n0"], p.mu
    rows = [(-f, f0), (-n, n0), (f - mu * n, mu * n0 - f0), (-f - mu * n, mu * n0 + f0)]
    A = np.array([r / np.linalg.norm(r) for r, _ in rows])
    b = np.array([bb / np.linalg.norm(r) for r, bb in rows])
    res = linprog(-f / np.linalg.norm(f), A_ub=A, b_ub=b, bounds=[(-1, 1), (-1, 1)], method="highs")
    assert res.status == 0, res.message
    return float(f @ res.x + f0), res.x * s


def test_2_10_to_2_13_and_2_21_printed_vertex_rule_against_linprog():
    vertex_cases = line_cases = 0
    for p, x, gamma in _random_heavy_legs(600, seed=10):
        coef = force_coefficients(p, x, gamma)
        k = {n: float(getattr(coef, n)) for n in ("G1", "G2", "f0", "f1", "f2", "n0", "n1", "n2",
                                                  "v0", "v1", "v2")}
        if not (abs(k["G1"]) <= p.M1max and abs(k["G2"]) <= p.M2max):
            continue                                       # the paper assumes (2.9) from here on
        F_lp, M_lp = _lp_literal(p, k)
        f0, f1, f2, v0, v1, v2, M10, M20 = (k["f0"], k["f1"], k["f2"], k["v0"], k["v1"], k["v2"],
                                            p.M1max, p.M2max)
        s = abs(f1) * M10 + abs(f2) * M20 + abs(f0)                       # size of the terms of F
        groups = [f1 >= 0 and f2 >= 0 and v1 * M10 + v2 * M20 + v0 >= 0,          # (2.11), printed
                  f1 >= 0 and f2 <= 0 and v1 * M10 - v2 * M20 + v0 >= 0,
                  f1 <= 0 and f2 >= 0 and -v1 * M10 + v2 * M20 + v0 >= 0,
                  f1 <= 0 and f2 <= 0 and -v1 * M10 - v2 * M20 + v0 >= 0]
        # HiGHS solves the scaled LP to ~1e-7: 1e-6 of the size of F's terms
        if any(groups):
            vertex_cases += 1
            F_vertex = abs(f1) * M10 + abs(f2) * M20 + f0                  # (2.12)
            assert abs(F_lp - F_vertex) <= 1e-6 * s, "(2.11) holds: the optimum is the vertex (2.12)"
            M_vertex = np.array([M10 * np.sign(f1), M20 * np.sign(f2)])       # (2.21), one of (2.10)
            assert abs(f1 * M_vertex[0] + f2 * M_vertex[1] + f0 - F_vertex) <= 1e-12 * s
            assert v1 * M_vertex[0] + v2 * M_vertex[1] + v0 >= -1e-12 * s, "(2.21) satisfies (2.5)"
        else:
            line_cases += 1
            # "only then": otherwise the optimum lies on the friction line (2.13)
            slack = v1 * M_lp[0] + v2 * M_lp[1] + v0
            scale_v = abs(v1) * M10 + abs(v2) * M20 + abs(v0)
            assert abs(slack) <= 1e-6 * scale_v, f"(2.11) fails but the optimum is off (2.13): {slack}"
        # Problem 2.1 with the reduced (2.2)–(2.3) has the same optimum as with (1.18)–(1.19)
        assert abs(F_lp - float(max_friction(p, x, gamma).F)) <= 1e-6 * s, "(2.2)–(2.3) ⇔ (1.18)–(1.19)"
    # both branches of the rule must have been exercised for the test to mean anything
    assert vertex_cases >= 30 and line_cases >= 30, (vertex_cases, line_cases)


def test_2_14_2_15_v1_and_v2_never_vanish_together():
    # printed (1.20); the determinant of (2.15) is n1 f2 − n2 f1: exact symbolic identity
    s1, c1, s12, c12, s2 = sp.sin(q1), sp.cos(q1), sp.sin(q1 + q2), sp.cos(q1 + q2), sp.sin(q2)
    f1 = -s12 / (l1 * s2)
    f2 = (l1 * s1 + l2 * s12) / (l1 * l2 * s2)
    n1 = c12 / (l1 * s2)
    n2 = -(l1 * c1 + l2 * c12) / (l1 * l2 * s2)
    Delta = n1 * f2 - n2 * f1
    assert _zero(Delta + 1 / (l1 * l2 * s2)), "Δ of (2.15) = −1/(l1 l2 sin q2)"
    # so (2.15) has only the solution y = z = 0 and (2.14) cannot hold. Numerically on heavy
    # legs, the implementation's (1.20) has the same determinant:
    for p, x, gamma in _random_heavy_legs(200, seed=14):
        k = force_coefficients(p, x, gamma)
        # a product of two coefficients ~1/(l² sin² q2): round-off 1e-10 relative
        assert_allclose(k.n1 * k.f2 - k.n2 * k.f1, -1 / (p.l1 * p.l2 * k.config.s2), rtol=1e-10,
                        err_msg="Δ = −1/(l1 l2 sin q2)")


def test_2_16_2_17_friction_line_parametrizations():
    f0, f1, f2, v0, v1, v2 = sp.symbols("f0 f1 f2 v0 v1 v2", real=True)
    # (2.16): M1 on the line (2.13) as a function of M2 (v1 ≠ 0), and F along it — exact
    M1_16 = -v2 / v1 * M2 - v0 / v1
    F_16 = (f2 * v1 - f1 * v2) / v1 * M2 + (f0 * v1 - f1 * v0) / v1
    assert sp.simplify(v1 * M1_16 + v2 * M2 + v0) == 0, "(2.16) lies on (2.13)"
    assert sp.simplify(f1 * M1_16 + f2 * M2 + f0 - F_16) == 0, "F of (2.16) is (2.2) on the line"
    # (2.17): M2 as a function of M1 (v2 ≠ 0)
    M2_17 = -v1 / v2 * M1 - v0 / v2
    F_17 = (f1 * v2 - f2 * v1) / v2 * M1 + (f0 * v2 - f2 * v0) / v2
    assert sp.simplify(v1 * M1 + v2 * M2_17 + v0) == 0, "(2.17) lies on (2.13)"
    assert sp.simplify(f1 * M1 + f2 * M2_17 + f0 - F_17) == 0, "F of (2.17) is (2.2) on the line"


# ------------------------------------------------------------------------------------------
# §3: (3.1), (3.6)–(3.12); §4: (4.3)
# ------------------------------------------------------------------------------------------


def test_3_1_gravity_torque_bounds():
    rng = np.random.default_rng(31)
    u = np.linspace(-np.pi, np.pi, 721)                      # 0.5° grid of u1 = q1 + δ, u12
    U1, U12 = np.meshgrid(u, u, indexing="ij")
    for trial in range(60):
        L1, L2 = rng.uniform(0.05, 1.0, 2)
        uniform = trial % 2 == 0                              # uniform rods: b_i = 0, a_i = l_i/2
        p = LegParams(l1=L1, l2=L2, h=0.5 * (L1 + L2), a1=L1 * (0.5 if uniform else rng.uniform(-1, 1)),
                      b1=0.0 if uniform else L1 * rng.uniform(-0.5, 0.5),
                      a2=L2 * (0.5 if uniform else rng.uniform(-1, 1)),
                      b2=0.0 if uniform else L2 * rng.uniform(-0.5, 0.5),
                      m1=rng.uniform(0, 5), m2=rng.uniform(0.1, 5), mu=0.5, M1max=1.0, M2max=1.0)
        G1s = p.g * (p.m1 * np.hypot(p.a1, p.b1) + p.m2 * (p.l1 + np.hypot(p.a2, p.b2)))   # (3.1)
        G2s = p.g * p.m2 * np.hypot(p.a2, p.b2)
        # G depends on (q1, q2, δ) only through u1 = q1 + δ and u12 = q1 + q2 + δ (1.16)
        G1, G2 = gravity_torques(p, U1, U12 - U1)
        # an inequality between exact expressions: round-off 1e-12 relative
        assert np.abs(G1).max() <= G1s * (1 + 1e-12) and np.abs(G2).max() <= G2s * (1 + 1e-12), "(3.1)"
        # G2* is attained; G1* too when C1 lies on O1O2 beyond O1 (b1 = 0, a1 ≥ 0, as for the
        # rods of §4), otherwise the maximum is g(|m1(a1 + i b1) + m2 l1| + m2 √(a2² + b2²)).
        # The 0.5° grid misses a maximum of a sinusoid by ≤ (0.5°)²/2 ≈ 4e-5 relative.
        g1_max = p.g * (abs(p.m1 * complex(p.a1, p.b1) + p.m2 * p.l1) + p.m2 * np.hypot(p.a2, p.b2))
        assert_allclose(np.abs(G1).max(), g1_max, rtol=1e-4, err_msg="max |G1| over configurations")
        assert_allclose(np.abs(G2).max(), G2s, rtol=1e-4, err_msg="max |G2| = G2*")
        if uniform:
            assert_allclose(g1_max, G1s, rtol=1e-14, err_msg="G1* is the maximum for uniform rods")


def test_3_6_3_7_problem_3_1_constraints():
    mu = sp.symbols("mu", positive=True)
    x = sp.symbols("x", real=True)
    F36 = sp.solve(sp.Eq(F * h + N * x, -M1), F)[0]                        # (3.3) solved for F
    assert sp.simplify(F36 - (-(M1 + N * x) / h)) == 0, "(3.6)"
    # (3.6) in (3.5): μN − F ≥ 0 ⇔ (M1 + N(x + μh))/h ≥ 0 ⇔ (3.7), as h > 0 (exact)
    assert sp.simplify((mu * N - F36) - (M1 + N * (x + mu * h)) / h) == 0, "(3.7)"


def _problem_3_1_lp(x: float, hh: float, mu: float, M10: float):
    """Problem 3.1 by linprog: max F = −(M1 + N x)/h over (M1, N), N free, |M1| ≤ M1⁰ (3.4),
    M1 + N(x + μh) ≥ 0 (3.7). Returns the scipy result (status 3: unbounded)."""
    return linprog(np.array([1.0, x]) / hh, A_ub=[[-1.0, -(x + mu * hh)]], b_ub=[0.0],
                   bounds=[(-M10, M10), (None, None)], method="highs")


def test_3_8_to_3_12_problem_3_1_by_linprog():
    mu, x, M10 = sp.symbols("mu x M10", real=True)
    # (3.9), (3.10): the line (3.8) meets M1 = ±M1⁰ at N = ∓M1⁰/(x + μh); (3.11): F there
    for sign, F_printed in ((1, -M10 * mu / (x + mu * h)), (-1, M10 * mu / (x + mu * h))):
        Nsol = sp.solve(sp.Eq(sign * M10 + N * (x + mu * h), 0), N)[0]
        assert sp.simplify(Nsol - (-sign * M10 / (x + mu * h))) == 0, "(3.9)/(3.10)"
        assert sp.simplify(-(sign * M10 + Nsol * x) / h - F_printed) == 0, "(3.11)"
    rng = np.random.default_rng(38)
    seen = {"x>0": 0, "x<-mu h": 0, "jamming": 0}
    for _ in range(300):
        hh, muv, M1v = rng.uniform(0.1, 1.0), rng.uniform(0.05, 2.0), rng.uniform(0.5, 100.0)
        xv = rng.uniform(-3.0, 1.0) * muv * hh
        if abs(xv) < 1e-2 * hh or abs(xv + muv * hh) < 1e-2 * hh:
            continue                  # x = 0 and x = −μh are checked exactly below
        res = _problem_3_1_lp(xv, hh, muv, M1v)
        if -muv * hh < xv < 0:
            seen["jamming"] += 1
            assert res.status == 3, "−μh < x < 0: Problem 3.1 is unbounded (no finite bound)"
            continue
        assert res.status == 0, res.message
        seen["x>0" if xv > 0 else "x<-mu h"] += 1
        bound = M1v * muv / abs(xv + muv * hh)                            # (3.12)
        # HiGHS on an LP with O(M1⁰/|x + μh|) numbers: 1e-7 relative
        assert_allclose(-res.fun, bound, rtol=1e-7, err_msg="max of Problem 3.1 = (3.12)")
        # the optimum is the point (3.10) (M1 = −M1⁰) for x > 0 and (3.9) (M1 = +M1⁰) for x < −μh
        M1_opt = -M1v if xv > 0 else M1v
        assert_allclose(res.x, [M1_opt, -M1_opt / (xv + muv * hh)], rtol=1e-7,
                        err_msg="optimum at (3.9)/(3.10), on the line (3.8)")
    assert min(seen.values()) >= 30, seen
    # x = 0: F does not depend on N, max F = M1⁰/h = F⁻ of (3.11) at x = 0
    res = _problem_3_1_lp(0.0, 0.3, 0.5, 10.0)
    assert res.status == 0 and abs(-res.fun - 10.0 / 0.3) <= 1e-7 * 10.0 / 0.3
    # x = −μh: every N is admissible, F → ∞
    assert _problem_3_1_lp(-0.5 * 0.3, 0.3, 0.5, 10.0).status == 3


def _knee_heights(p: LegParams, n: int = 4001) -> np.ndarray:
    """y of the knee O2 in O1xy, −l1 cos q1, over the reach interval (4.4), both γ."""
    x = np.linspace(-p.x_star, p.x_star, n)[1:-1]
    lo = p.x_sub or 0.0
    x = x[np.abs(x) > lo * (1 + 1e-9)]
    return np.concatenate([-p.l1 * inverse_kinematics(p, x, g).c1 for g in (1, -1)])


def test_4_3_keeps_the_knee_between_the_plane_and_the_hull():
    # sufficiency on random legs obeying (4.2)–(4.3): −h < y_O2 < 0 at every foot position
    rng = np.random.default_rng(43)
    for _ in range(100):
        H = rng.uniform(0.1, 0.5)
        L1, L2 = rng.uniform(0.05, 0.999) * H, rng.uniform(0.05, 0.999) * H
        if L1 + L2 <= H * 1.01:
            continue
        y = _knee_heights(LegParams.uniform_rods(l1=L1, l2=L2, mu=0.5, h=H, M1max=1.0, M2max=1.0))
        # exact inequalities (l1 cos q1 ≤ l1 < h; y = −h + l2 cos(q1 + q2) ≤ l2 − h < 0): 1e-12 m
        assert y.min() > -H + 1e-12 and y.max() < -1e-12, "(4.3): knee above the plane, below x"
    # necessity: l1 > h puts the knee below the plane somewhere, l2 > h above the x-axis
    y = _knee_heights(LegParams.uniform_rods(l1=0.3, l2=0.2, mu=0.5, h=0.24, M1max=1.0, M2max=1.0))
    assert y.min() < -0.24 - 1e-3, "l1 > h: some foot positions need the knee below the plane"
    y = _knee_heights(LegParams.uniform_rods(l1=0.15, l2=0.3, mu=0.5, h=0.24, M1max=1.0, M2max=1.0))
    assert y.max() > 1e-3, "l2 > h: some foot positions put the knee above the x-axis"
