"""Independent checks of theory/static_stability.py: the optimum's stability against a slip of the foot.

Oracles: a central finite difference of ``contact_force`` along the inverse-kinematics path; a sympy
derivation of the demanded ratio F/(μN) as a function of the slip from the geometry of §1 alone (the
triangle O1 O2 P, the foot's position differentiated for its Jacobian, the potential energy for G);
a sympy Lagrangian of the two-link arm for M(q); a ladder whose slope is worked out by hand; and an
integration of the nonlinear sliding dynamics (scipy) for the growth rate.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
import sympy as sp
from numpy.testing import assert_allclose
from scipy.integrate import solve_ivp

from legval.theory.errors import InvalidParameterError, SingularConfigurationError, UnreachableFootError
from legval.theory.static_force import (
    LegParams,
    Regime,
    contact_force,
    force_coefficients,
    inverse_kinematics,
    max_friction,
)
from legval.theory.static_stability import (
    LegInertia,
    SlipStability,
    effective_mass,
    foot_centre,
    gravity_stiffness,
    mass_matrix,
    point_jacobian,
    rod_inertia,
    slip_dynamics,
    slip_slope,
    slip_stability,
)

#: the leg of Fig. 2 (4.1), massless; and the same lengths with heavy uniform rods
FIG2 = LegParams.uniform_rods(l1=0.15, l2=0.17, mu=0.2, h=0.24, M1max=43.0, M2max=8.6)
HEAVY = LegParams.uniform_rods(l1=0.15, l2=0.17, m1=0.6, m2=0.4, mu=0.2, h=0.24, M1max=43.0, M2max=8.6)
#: a leg with off-axis centres of mass on an incline, so that every term of G and M is exercised
SKEW = LegParams(l1=0.15, l2=0.19, a1=0.06, b1=0.01, a2=0.1, b2=-0.015, m1=0.7, m2=0.5, delta=0.1,
                 mu=0.5, h=0.24, M1max=43.0, M2max=8.6)
#: the simulated massless leg's dynamics: links of 0.5 kg, a 0.05 kg foot sphere of radius 3 mm
SIM_INERTIA = rod_inertia(FIG2, 0.5, 0.5, foot_mass=0.05, foot_inertia=0.4 * 0.05 * 0.003**2)
#: the five friction-edge optima where the simulated foot was seen to slide off
EDGE_CASES = [(0.127, 1), (0.0, 1), (-0.1, -1), (0.05, 1), (0.127, -1)]


def _fd_ratio(p: LegParams, x: float, gamma: int, M1: float, M2: float, d: float = 1e-5) -> float:
    """Central difference of F/(μN) from contact_force along the IK path (same γ)."""
    (Fp, Np), (Fm, Nm) = (contact_force(p, x + e, gamma, M1, M2) for e in (d, -d))
    return float((Fp / (p.mu * Np) - Fm / (p.mu * Nm)) / (2 * d))


# ------------------------------------------------------------------------------------------
# The slope against finite differences and a sympy derivation
# ------------------------------------------------------------------------------------------


@pytest.mark.parametrize("p", [FIG2, HEAVY, SKEW], ids=["fig2", "heavy", "skew"])
@pytest.mark.parametrize("gamma", [1, -1])
def test_slope_is_the_finite_difference_of_contact_force(p, gamma):
    # the ratio is smooth on the scale l ~ 0.1 m: truncation (d/l)² ~ 1e-8 relative for d = 1e-5 m,
    # round-off eps/d ~ 1e-11·|ratio| per metre; rtol 1e-6 leaves two orders for either
    xs = np.array([-0.15, -0.05, 0.0, 0.05, 0.127])
    opt = max_friction(p, xs, gamma)
    rng = np.random.default_rng(3)
    M1r, M2r = rng.uniform(-43, 43, xs.size), rng.uniform(-8.6, 8.6, xs.size)
    for M1, M2 in ((opt.M1, opt.M2), (M1r, M2r)):
        N = contact_force(p, xs, gamma, M1, M2)[1]
        keep = N > 1.0  # the ratio needs a pressed foot
        slope = slip_slope(p, xs[keep], gamma, M1[keep], M2[keep])
        fd = [_fd_ratio(p, x, gamma, a, b) for x, a, b in zip(xs[keep], M1[keep], M2[keep], strict=True)]
        assert_allclose(slope, fd, rtol=1e-6, atol=1e-9)


def _sympy_ratio(p: LegParams, gamma: int, r: float, x0: float, M1: float, M2: float):
    """F/(μN) and its derivative in the slip s at s = 0, for a round foot of radius r (r = 0: the point foot),
    from the geometry of §1 only: the foot's centre C is fixed in link 2 at P + r n (n the plane's
    normal in the pose x0), stays at y = −h + r, the contact point is below it; the generalized force
    of the contact force is (∂Q/∂q)ᵀ(F, N) for the material point Q of link 2 at the contact."""
    s = sp.Symbol("s", real=True)
    l1, l2, h = (sp.Float(v) for v in (p.l1, p.l2, p.h))
    c0 = inverse_kinematics(p, x0, gamma)
    q12_0 = float(c0.q1 + c0.q2)
    q1, q2, a, b = sp.symbols("q1 q2 a b", real=True)
    ex = lambda t: sp.Matrix([sp.sin(t), -sp.cos(t)])  # noqa: E731 — the axis at angle t from the −y ray
    ey = lambda t: sp.Matrix([sp.cos(t), sp.sin(t)])  # noqa: E731
    K = l1 * ex(q1)
    # centre of the foot in link 2's axes: P + r n, n = the paper's +y in (x'', y'') at the pose x0
    ac, bc = p.l2 - r * math.cos(q12_0), r * math.sin(q12_0)
    # its distance from the knee and its angle from link 2's axis: the triangle O1 K C
    lc, alpha = math.hypot(ac, bc), math.atan2(bc, ac)
    xc, yc = sp.Float(x0) + s, -h + sp.Float(r)
    rc2 = xc**2 + yc**2
    qc = -gamma * sp.acos((rc2 - l1**2 - lc**2) / (2 * l1 * lc))  # knee angle of the segment K C
    q1_s = sp.atan2(xc, -yc) - sp.atan2(lc * sp.sin(qc), l1 + lc * sp.cos(qc))
    q2_s = qc - alpha
    # the contact point as a point of link 2 with coordinates (a, b): its Jacobian at fixed (a, b)
    Q = K + a * ex(q1 + q2) + b * ey(q1 + q2)
    Jq = Q.jacobian([q1, q2])
    # (a, b) of the point below the centre: C − r·(paper +y), in link 2's axes at the pose
    a_s = sp.Float(ac) - sp.Float(r) * (-sp.cos(q1 + q2))
    b_s = sp.Float(bc) - sp.Float(r) * sp.sin(q1 + q2)
    # potential energy of the links' centres of mass (1.2) in O1xy, gravity g(−sin δ, −cos δ)
    gvec = p.g * sp.Matrix([-sp.sin(p.delta), -sp.cos(p.delta)])
    r1 = p.a1 * ex(q1) + p.b1 * ey(q1)
    r2 = K + p.a2 * ex(q1 + q2) + p.b2 * ey(q1 + q2)
    U = -(p.m1 * (gvec.T * r1)[0] + p.m2 * (gvec.T * r2)[0])
    G = sp.Matrix([sp.diff(U, q1), sp.diff(U, q2)])
    # equilibrium (1.1): −∂U/∂q + M + Jᵀ(F, N) = 0, i.e. A (F, N) = G − M with A = Jᵀ; (F, N) by
    # Cramer's rule in the six entries e of (A, G − M), then the chain rule s → q → e → F/(μN)
    entries = list(Jq.subs({a: a_s, b: b_s}).T) + list(G - sp.Matrix([M1, M2]))
    e = sp.symbols("e0:6", real=True)
    det = e[0] * e[3] - e[1] * e[2]
    ratio_e = ((e[4] * e[3] - e[1] * e[5]) / det) / (p.mu * (e[0] * e[5] - e[2] * e[4]) / det)
    at_q = {q1: q1_s.subs(s, 0), q2: q2_s.subs(s, 0)}
    dq_ds = {q1: sp.diff(q1_s, s).subs(s, 0), q2: sp.diff(q2_s, s).subs(s, 0)}
    values = {ei: ent.subs(at_q) for ei, ent in zip(e, entries, strict=True)}
    de_ds = {ei: sum(sp.diff(ent, q).subs(at_q) * dq_ds[q] for q in (q1, q2))
             for ei, ent in zip(e, entries, strict=True)}
    slope = sum(sp.diff(ratio_e, ei).subs(values) * de_ds[ei] for ei in e)
    return float(ratio_e.subs(values).evalf(30)), float(sp.N(slope, 30))


@pytest.mark.parametrize("p,gamma,x,r", [(FIG2, 1, 0.0, 0.0), (FIG2, -1, -0.1, 0.0), (HEAVY, 1, 0.127, 0.0),
                                         (SKEW, -1, 0.05, 0.0), (FIG2, 1, 0.0, 0.003),
                                         (FIG2, -1, 0.127, 0.003), (SKEW, 1, -0.05, 0.01)],
                         ids=["fig2+", "fig2-", "heavy+", "skew-", "fig2+r3mm", "fig2-r3mm", "skew+r1cm"])
def test_slope_matches_a_sympy_derivation_from_the_geometry(p, gamma, x, r):
    # the same quantity by two routes: the sympy one exact and evaluated with 30 digits, the module's
    # in double precision with round-off ~1e-13 of its terms; 1e-9 relative leaves a wide margin
    opt = max_friction(p, x, gamma)
    M1, M2 = float(opt.M1), float(opt.M2)
    ratio, expected = _sympy_ratio(p, gamma, r, x, M1, M2)
    assert ratio == pytest.approx(float(opt.F / (p.mu * opt.N)), rel=1e-9)
    assert float(slip_slope(p, x, gamma, M1, M2, foot_radius=r)) == pytest.approx(expected, rel=1e-9)


def test_round_foot_is_the_point_foot_of_its_centre_with_a_moment():
    # a second route for r > 0: a point-foot leg whose foot is the sphere's centre (l2' = |O2C|, h − r,
    # link 2's centre of mass turned into the axis O2C) bears the contact force at C plus its moment
    # r·F about C, so F = F'/(1 − r(f1' + f2')), N = N' + rF(n1' + n2') with the primed (1.20)
    p, r = SKEW, 0.01
    for gamma, x in ((1, -0.05), (-1, 0.08)):
        opt = max_friction(p, x, gamma)
        ac, bc = (float(v) for v in foot_centre(p, x, gamma, r))
        al = math.atan2(bc, ac)
        q = p.replace(l2=math.hypot(ac, bc), h=p.h - r, a2=p.a2 * math.cos(al) + p.b2 * math.sin(al),
                      b2=-p.a2 * math.sin(al) + p.b2 * math.cos(al))
        # the same pose at s = 0: the knee angle q1 agrees
        assert float(inverse_kinematics(q, x, gamma).q1) == pytest.approx(float(opt.q1), abs=1e-12)

        def ratio(xc, gamma=gamma, q=q, opt=opt):
            k = force_coefficients(q, xc, gamma)
            Fe, Ne = contact_force(q, xc, gamma, opt.M1, opt.M2)
            F = Fe / (1 - r * (k.f1 + k.f2))
            return F / (p.mu * (Ne + r * F * (k.n1 + k.n2)))

        assert float(ratio(x)) == pytest.approx(float(opt.F / (p.mu * opt.N)), rel=1e-12)
        fd = (ratio(x + 1e-5) - ratio(x - 1e-5)) / 2e-5  # rtol as in the point-foot finite difference
        assert float(slip_slope(p, x, gamma, opt.M1, opt.M2, r)) == pytest.approx(float(fd), rel=1e-6)


def test_ladder_by_hand_fixes_the_sign():
    # Link 1 horizontal (knee level with the hip), knee free (M2 = 0), massless: link 2 is a two-force
    # member, a ladder whose top (the knee, on a circle about O1 whose tangent there is vertical) slides
    # on a wall to first order. The plane pushes the foot along P→K: F/N = (l1 − x)/(y_K + h) =
    # tan(lean). The foot at x < l1 has F > 0, so friction resists a slip along −x; slipping that way
    # the ladder leans more and needs more friction: d(F/(μN))/ds = −l2²/(μ (l2² − (l1 − x)²)^{3/2}) < 0,
    # i.e. the ladder's classic instability.
    p = LegParams.uniform_rods(l1=0.15, l2=0.3, mu=0.8, h=0.24, M1max=43.0, M2max=8.6)
    x = 0.15 - math.sqrt(0.3**2 - 0.24**2)  # = −0.03: the knee at (l1, 0)
    gamma = next(g for g in (1, -1) if abs(float(inverse_kinematics(p, x, g).q1) - math.pi / 2) < 1e-12)
    F, N = contact_force(p, x, gamma, -1.0, 0.0)
    assert float(F) > 0 and float(N) > 0 and float(F / N) == pytest.approx(0.18 / 0.24, rel=1e-12)
    by_hand = -(0.3**2) / (0.8 * (0.3**2 - 0.18**2) ** 1.5)
    assert float(slip_slope(p, x, gamma, -1.0, 0.0)) == pytest.approx(by_hand, rel=1e-12)


# ------------------------------------------------------------------------------------------
# Verdicts at the optimum
# ------------------------------------------------------------------------------------------


def test_friction_edge_optima_of_fig2_are_unstable_and_box_vertices_hold_a_margin():
    for gamma in (1, -1):
        xs = np.linspace(-0.2, 0.2, 81)
        st = slip_stability(FIG2, xs, gamma)
        edge = np.array([g.friction_edge for g in st.regime])
        assert np.all(st.friction_sign == 1.0) and np.all(st.F > 0)  # Problem 2.1: F* ≥ 0
        # on the friction edge F* = μN* to round-off, and the slope decides the verdict
        assert_allclose(st.margin[edge], 0.0, atol=1e-12)
        assert np.all((st.verdict[edge] == SlipStability.UNSTABLE) == (st.slope[edge] < 0))
        vertex = np.array([g == Regime.BOX_VERTEX for g in st.regime])
        assert np.all(st.verdict[vertex] == SlipStability.MARGIN)
        assert np.all(st.margin[vertex] > 0)
    # γ = −1 has box-vertex optima near x = −0.14 m (docs: −0.146 < x < −0.133)
    st = slip_stability(FIG2, -0.14, -1)
    assert st.regime[()] == Regime.BOX_VERTEX and st.verdict[()] == SlipStability.MARGIN
    assert float(st.margin) == pytest.approx(1 - float(st.F / (FIG2.mu * st.N)), rel=1e-12)


def test_the_five_simulated_optima_are_unstable_with_slopes_between_20_and_35_per_metre():
    for x, gamma in EDGE_CASES:
        st = slip_stability(FIG2, x, gamma)
        assert st.verdict[()] == SlipStability.UNSTABLE
        assert -35 < float(st.slope) < -20


# ------------------------------------------------------------------------------------------
# Inertia: M(q) from a sympy Lagrangian, the constrained mass
# ------------------------------------------------------------------------------------------


def _sympy_mass_matrix(p: LegParams, m: LegInertia, foot: tuple[float, float]) -> sp.Matrix:
    q1, q2, w1, w2 = sp.symbols("q1 q2 w1 w2", real=True)
    ex = lambda t: sp.Matrix([sp.sin(t), -sp.cos(t)])  # noqa: E731
    ey = lambda t: sp.Matrix([sp.cos(t), sp.sin(t)])  # noqa: E731
    K = p.l1 * ex(q1)
    pts = [(m.m1, m.com1[0] * ex(q1) + m.com1[1] * ey(q1)),
           (m.m2, K + m.com2[0] * ex(q1 + q2) + m.com2[1] * ey(q1 + q2)),
           (m.foot_mass, K + foot[0] * ex(q1 + q2) + foot[1] * ey(q1 + q2))]
    qd = sp.Matrix([w1, w2])
    T = sum(mass * ((r.jacobian([q1, q2]) * qd).T * (r.jacobian([q1, q2]) * qd))[0] / 2 for mass, r in pts)
    T += m.I1 * w1**2 / 2 + (m.I2 + m.foot_inertia) * (w1 + w2) ** 2 / 2
    return sp.hessian(T, (w1, w2)), (q1, q2)


def test_mass_matrix_is_the_hessian_of_the_sympy_kinetic_energy():
    m = LegInertia(m1=0.7, com1=(0.06, 0.01), I1=2e-3, m2=0.45, com2=(0.1, -0.015), I2=1.1e-3,
                   foot_mass=0.05, foot_inertia=1e-6)
    foot = (0.19, 0.004)
    Ms, (q1, q2) = _sympy_mass_matrix(SKEW, m, foot)
    rng = np.random.default_rng(7)
    Q1, Q2 = rng.uniform(-3, 3, 6), rng.uniform(-3, 3, 6)
    got = mass_matrix(SKEW, m, Q1, Q2, foot=foot)
    assert got.shape == (6, 2, 2)
    for i in range(6):  # exact algebra both ways: agreement to round-off
        want = np.array(Ms.subs({q1: Q1[i], q2: Q2[i]}).evalf(), dtype=float)
        assert_allclose(got[i], want, rtol=1e-12, atol=1e-15)


def test_effective_mass_is_the_tangential_inertia_with_the_foot_on_the_plane():
    # sympy: t = J⁻¹ e_x from the Jacobian of the foot's position, m = tᵀ M t; and the same number
    # as the inverse of the Schur complement of the mobility J M⁻¹ Jᵀ (tangential, normal constrained)
    for gamma, x in ((1, 0.0), (-1, -0.1), (1, 0.127)):
        c = inverse_kinematics(FIG2, x, gamma)
        Ms, (q1, q2) = _sympy_mass_matrix(FIG2, SIM_INERTIA, (FIG2.l2, 0.0))
        P = FIG2.l1 * sp.Matrix([sp.sin(q1), -sp.cos(q1)]) + FIG2.l2 * sp.Matrix([sp.sin(q1 + q2),
                                                                                -sp.cos(q1 + q2)])
        at = {q1: float(c.q1), q2: float(c.q2)}
        J = np.array(P.jacobian([q1, q2]).subs(at).evalf(), dtype=float)
        M = np.array(Ms.subs(at).evalf(), dtype=float)
        t = np.linalg.solve(J, [1.0, 0.0])
        W = J @ np.linalg.solve(M, J.T)  # the foot's mobility
        m_schur = 1 / (W[0, 0] - W[0, 1] ** 2 / W[1, 1])
        got = float(effective_mass(FIG2, SIM_INERTIA, x, gamma))
        assert got == pytest.approx(t @ M @ t, rel=1e-12)
        assert got == pytest.approx(m_schur, rel=1e-10)
        # for the point foot the dynamics' b_x is the same mass; m_eff subtracts μ Λ_yx
        d = slip_dynamics(FIG2, SIM_INERTIA, x, gamma)
        Lam = np.linalg.inv(W)
        assert float(d.m_tangential) == pytest.approx(got, rel=1e-10)
        assert float(d.m_eff) == pytest.approx(Lam[0, 0] - FIG2.mu * Lam[1, 0], rel=1e-10)


def test_point_jacobian_and_gravity_stiffness_against_finite_differences():
    # central differences with step 1e-6 rad of smooth trigonometric functions: error ~1e-12
    from legval.theory.static_force import forward_kinematics, gravity_torques
    q1, q2, e = np.array([0.3, -1.2]), np.array([-0.9, 2.0]), 1e-6
    J = point_jacobian(SKEW, q1, q2)
    for j, (d1, d2) in enumerate(((e, 0), (0, e))):
        plus, minus = forward_kinematics(SKEW, q1 + d1, q2 + d2), forward_kinematics(SKEW, q1 - d1, q2 - d2)
        for i in range(2):
            assert_allclose(J[:, i, j], (plus[i] - minus[i]) / (2 * e), atol=1e-9)
        gp, gm = gravity_torques(SKEW, q1 + d1, q2 + d2), gravity_torques(SKEW, q1 - d1, q2 - d2)
        H = gravity_stiffness(SKEW, q1, q2)
        for i in range(2):
            assert_allclose(H[:, i, j], (gp[i] - gm[i]) / (2 * e), atol=1e-8)


# ------------------------------------------------------------------------------------------
# The growth rate against the nonlinear sliding dynamics
# ------------------------------------------------------------------------------------------


def _slide(p: LegParams, m: LegInertia, x0: float, gamma: int, v0: float, t_end: float) -> float:
    """Foot displacement at t_end of the two-link leg sliding on the plane from the optimum at x0 with an
    initial foot velocity v0 along −x (friction +μN), torques fixed: M q̈ + c = M_τ − G + Jᵀ(μN, N),
    with the foot kept on the plane by the normal force N (a 3×3 solve per step)."""
    opt = max_friction(p, x0, gamma)
    tau = np.array([float(opt.M1), float(opt.M2)])
    c0 = inverse_kinematics(p, x0, gamma)
    q0 = np.array([float(c0.q1), float(c0.q2)])
    from legval.theory.static_force import forward_kinematics, gravity_torques

    def rhs(_t, z):
        q, w = z[:2], z[2:]
        M = mass_matrix(p, m, q[0], q[1])
        dM = (mass_matrix(p, m, q[0], q[1] + 1e-6) - mass_matrix(p, m, q[0], q[1] - 1e-6)) / 2e-6
        c = dM @ w * w[1] - 0.5 * np.array([0.0, w @ dM @ w])  # Ṁ q̇ − ½ ∂(q̇ᵀ M q̇)/∂q
        J = point_jacobian(p, q[0], q[1])
        e1 = np.array([math.sin(q[0]), -math.cos(q[0])])
        e12 = np.array([math.sin(q.sum()), -math.cos(q.sum())])
        Jdw = -p.l1 * w[0] ** 2 * e1 - p.l2 * w.sum() ** 2 * e12
        G = np.array([float(v) for v in gravity_torques(p, q[0], q[1])])
        A = np.zeros((3, 3))
        A[:2, :2], A[:2, 2], A[2, :2] = M, -(J.T @ np.array([p.mu, 1.0])), J[1]
        sol = np.linalg.solve(A, np.concatenate([tau - G - c, [-Jdw[1]]]))
        return np.concatenate([w, sol[:2]])

    w0 = np.linalg.solve(point_jacobian(p, q0[0], q0[1]), [-v0, 0.0])
    z = solve_ivp(rhs, (0, t_end), np.concatenate([q0, w0]), rtol=1e-11, atol=1e-16, method="DOP853").y[:, -1]
    return float(forward_kinematics(p, z[0], z[1])[0]) - x0


@pytest.mark.parametrize("p,m,x,gamma", [(FIG2, SIM_INERTIA, 0.0, 1), (FIG2, SIM_INERTIA, -0.1, -1),
                                         (HEAVY, rod_inertia(HEAVY, 0.6, 0.4), 0.127, 1)],
                         ids=["fig2+0", "fig2-", "heavy+"])
def test_growth_rate_is_that_of_the_nonlinear_slide(p, m, x, gamma):
    # The linear slip from a kick v0 is u = (v0/λ) sinh(λt). After 6 e-foldings the slip is ~200 v0/λ ~
    # 1e-6 m, so the nonlinear terms are ~u/l ~ 1e-5 relative; the ODE is integrated to 1e-11. rtol 1e-3
    # then tests λ to ~2e-4; using the tangential mass b_x without the friction share −μ b_y shifts λ by
    # 3–6 % here and fails it by far.
    d = slip_dynamics(p, m, x, gamma)
    lam, v0 = float(d.growth_rate), 1e-7
    assert d.stability.verdict[()] == SlipStability.UNSTABLE and lam > 0
    t = 6 / lam
    u = -_slide(p, m, x, gamma, v0, t)
    assert u == pytest.approx(v0 / lam * math.sinh(lam * t), rel=1e-3)
    assert float(d.e_folding) == pytest.approx(1 / lam, rel=1e-15)


def test_k_is_minus_mu_N_times_the_slope_on_the_friction_edge():
    d = slip_dynamics(HEAVY, rod_inertia(HEAVY, 0.6, 0.4), np.array([-0.1, 0.0, 0.1]), 1)
    st = d.stability
    assert_allclose(d.k, -HEAVY.mu * st.N * st.slope, rtol=1e-10)


def test_foot_radius_is_a_first_order_correction_of_size_r_over_l2():
    # the 3 mm foot moves the slope and λ by O(r/l2) = 1.8 % at most; it is not negligible to 1e-3
    r = 0.003
    for x, gamma in EDGE_CASES:
        a, b = (slip_dynamics(FIG2, SIM_INERTIA, x, gamma, foot_radius=v) for v in (0.0, r))
        rel = abs(float(b.growth_rate) / float(a.growth_rate) - 1)
        assert 1e-5 < rel < r / FIG2.l2


def test_margin_entries_have_no_growth():
    d = slip_dynamics(FIG2, SIM_INERTIA, np.array([-0.14, 0.0]), -1)
    assert d.stability.verdict[0] == SlipStability.MARGIN
    assert d.growth_rate[0] == 0 and d.e_folding[0] == math.inf
    assert d.growth_rate[1] > 0


# ------------------------------------------------------------------------------------------
# Vectorization and bad input
# ------------------------------------------------------------------------------------------


def test_vectorized_over_x_like_the_scalar_calls():
    xs = np.array([[-0.1, 0.0, 0.05], [0.1, 0.127, -0.05]])
    d = slip_dynamics(HEAVY, rod_inertia(HEAVY, 0.6, 0.4), xs, 1, foot_radius=0.003)
    assert d.growth_rate.shape == d.k.shape == d.stability.slope.shape == xs.shape
    for idx in np.ndindex(xs.shape):
        e = slip_dynamics(HEAVY, rod_inertia(HEAVY, 0.6, 0.4), float(xs[idx]), 1, foot_radius=0.003)
        for name in ("k", "m_eff", "m_tangential", "growth_rate"):
            assert float(getattr(d, name)[idx]) == pytest.approx(float(getattr(e, name)), rel=1e-13)
    assert slip_slope(FIG2, xs, 1, -20.0, np.array([6.0, 7.0, 8.0])).shape == xs.shape


@pytest.mark.parametrize("call,match", [
    (lambda: slip_slope(FIG2, 0.0, 0, -5.0, 8.6), "gamma"),
    (lambda: slip_slope(FIG2, 0.0, 1, float("nan"), 8.6), "M1"),
    (lambda: slip_slope(FIG2, 0.0, 1, -5.0, "8.6"), "M2"),
    (lambda: slip_slope(FIG2, np.zeros(3), 1, np.zeros(2), 8.6), "broadcast"),
    (lambda: slip_slope(FIG2, 0.0, 1, 5.0, -8.6), "N > 0"),
    (lambda: slip_slope(FIG2, 0.0, 1, -5.0, 8.6, foot_radius=-1e-3), "foot_radius"),
    (lambda: slip_slope(FIG2, 0.0, 1, -5.0, 8.6, foot_radius=0.2), "foot_radius"),
    (lambda: slip_slope(FIG2, 0.0, 1, -5.0, 8.6, foot_radius=True), "foot_radius"),
    (lambda: slip_dynamics(FIG2, "0.5 kg", 0.0, 1), "LegInertia"),
    (lambda: effective_mass(FIG2, None, 0.0, 1), "LegInertia"),
    (lambda: rod_inertia(FIG2, -0.5, 0.5), "m1"),
    (lambda: rod_inertia("fig2", 0.5, 0.5), "LegParams"),
    (lambda: LegInertia(m1=0.5, com1=(0.1, 0.0), I1=0.0, m2=0.0, com2=(0.1, 0.0), I2=0.0), "link 2"),
    (lambda: LegInertia(m1=0.5, com1=[0.1, 0.0], I1=0.0, m2=0.5, com2=(0.1, 0.0), I2=0.0), "com1"),
    (lambda: LegInertia(m1=0.5, com1=(0.1, 0.0), I1=-1.0, m2=0.5, com2=(0.1, 0.0), I2=0.0), "I1"),
    (lambda: mass_matrix(FIG2, SIM_INERTIA, 0.1, float("inf")), "q2"),
    (lambda: point_jacobian(FIG2, 0.1, 0.2, foot=(0.1,)), "foot"),
    (lambda: gravity_stiffness(FIG2, [0.1, 0.2], [0.1, 0.2, 0.3]), "broadcast"),
])
def test_bad_input_raises_a_typed_error_naming_the_parameter(call, match):
    with pytest.raises(InvalidParameterError, match=match):
        call()


def test_unreachable_and_singular_feet_raise_their_errors():
    with pytest.raises(UnreachableFootError):
        slip_stability(FIG2, 0.3, 1)
    with pytest.raises(SingularConfigurationError):
        slip_slope(FIG2, FIG2.x_star, 1, 1.0, 1.0)
