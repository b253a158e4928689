"""Standing on one unfixed leg — Beletsky & Golubitskaya.

A heavy rigid body (mass M, centre of mass C at distance ρ from the hip O, moment of inertia J
about O) stands on one massless leg whose hip O = (0, H) and foot S = (d, 0) are held fixed by
the servo-constraint hip torque Q. The body turns about O by the angle θ measured from the
vertical-up ray to OC, counter-clockwise in the (Y, Z) plane seen with Y to the right and Z up:
C = O + ρ(−sin θ, cos θ). The paper restricts θ to [−2π, 0].

Nondimensional variables (1.1): τ = √(Mρg/J)·t, j = J/(Mρ²) ≥ 1, δ = d/ρ, h = H/ρ,
q = Q/(Mgρ), R = R_S/(Mg); θ' = dθ/dτ. Every pointwise law below takes ``(theta, [omega,]
j, delta, h)`` — θ (rad) and θ' (rad per unit τ) as floats or broadcastable arrays, j, δ, h as
scalars — and returns an array of the broadcast shape (a float for scalar input).

Independent derivation (tests/theory/test_standing.py checks it with sympy): the massless leg is
in equilibrium, so the force of the leg on the body at O equals the ground force R_S, and the
hip torque on the body is Q = (S − O) × R_S (z-component); Newton for the body gives
R_S = M(a_C − g). The body's angular momentum about the fixed O gives J θ̈ = Mgρ sin θ + Q, and
eliminating Q yields (1.2). Printed disagreements are recorded in docs/errata.md.

At a critical angle Φ(θ) = 0 the laws that divide by Φ return ±inf (or NaN for 0/0) without a
warning; :func:`liftoff` stops before reaching such a point.

Modules: :mod:`.law` — pointwise laws (Phi, dPhi, d2Phi, theta_ddot, F_potential, first_integral,
hip_torque, vertical_reaction, horizontal_reaction; SupportLaw, the last three fused for control
loops), parameters and units (BipedParams, to_si, to_nondimensional — every τ, θ', q, R result
converts through these two); :mod:`.portraits` — §2 stationary_points, critical_points,
stability_bound_h, lower_equilibrium_stable, linear_coefficient, continuous_passage (2.8),
omega_at_critical (2.9), c_star, theta_ddot_at_critical, classify (Portrait); §3 kappa_f, kappa,
kappa_poles, kappa_roots, kappa_type (KappaType), rz_positive, stability_deltas, fig5_region
(Fig5Region); §4 single_connected(_si); :mod:`.orbits` — lift-off: liftoff (LiftoffResult),
liftoff_many (LiftoffBatch); periods: period_lower, period_lower_linear.
"""

from legval.theory.standing.law import (  # noqa: F401
    ArrayLike,
    BipedParams,
    F_potential,
    NondimValues,
    Phi,
    SIValues,
    SupportLaw,
    as_output,
    check_jdh,
    d2Phi,
    dPhi,
    first_integral,
    hip_torque,
    horizontal_reaction,
    theta_ddot,
    to_nondimensional,
    to_si,
    vertical_reaction,
)
from legval.theory.standing.orbits import (  # noqa: F401
    REASON_CODES,
    LiftoffBatch,
    LiftoffReason,
    LiftoffResult,
    LiftoffResultSI,
    check_start,
    liftoff,
    liftoff_many,
    period_lower,
    period_lower_linear,
)
from legval.theory.standing.portraits import (  # noqa: F401
    Fig5Region,
    KappaType,
    Portrait,
    c_star,
    classify,
    continuous_passage,
    critical_points,
    fig5_region,
    kappa,
    kappa_f,
    kappa_poles,
    kappa_roots,
    kappa_type,
    linear_coefficient,
    lower_equilibrium_stable,
    omega_at_critical,
    rz_positive,
    single_connected,
    single_connected_si,
    stability_bound_h,
    stability_deltas,
    stationary_points,
    theta_ddot_at_critical,
)
