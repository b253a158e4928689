"""§5 of Beletsky & Golubitskaya, last paragraph: the spatial walk of the point-mass biped.

With j = 1, walking in place is the basic regime of a walk along NX: the lateral oscillation θ(τ)
of the point mass under the ground force along S→C does not depend on the longitudinal motion
(Newton's equations in 3-D against foot placements (ξ, ξ')) and is (1.2) with j = 1 (the glued
step time of :mod:`legval.theory.walking`); MuJoCo's spatial walk keeps the period and the speed.
"""

from __future__ import annotations

import math

import numpy as np

from legval.experiments.biped.claims.oracles import PAPER
from legval.experiments.common.ledger import ClaimResult, Ledger, verdict
from legval.theory import standing

CLAIMS = Ledger(f"{PAPER}, §5")


#: (δ, h, θ'(0)) of the spatial claim's theory check, and the foot placements (ξ, ξ') at the switch
SPATIAL_CASES = ((0.5, 1.0, 0.2), (1.2, 1.0, 0.44), (0.3, 2.0, 0.12))
SPATIAL_PLACEMENTS = ((0.0, 0.0), (-0.2, 0.6), (-0.6, 2.0), (0.3, -0.5))


def _spatial_stance(delta: float, h: float, w: float, xi: float, xi_dot: float, tau: np.ndarray
                    ) -> np.ndarray:
    """θ(τ) of a point mass at C = (x, −sin θ, h + cos θ) (units ρ; O held at Y = 0, Z = h) under
    gravity and a ground force λ(C − S) from the foot S = (0, δ, 0), solved as Newton's three
    equations for (x'', θ'', λ) at every instant (no reduced formula), from θ = 0, θ' = −w,
    x = ξ, x' = ξ'."""
    from scipy.integrate import solve_ivp

    def rhs(_t, y):
        th, om, x, v = y
        s, c = math.sin(th), math.cos(th)
        cs_ = np.array([x, -s, h + c]) - np.array([0.0, delta, 0.0])
        # C'' = (x'', −c θ'' + s θ'², −s θ'' − c θ'²) = (0, 0, −1) + λ (C − S)
        a = np.array([[1.0, 0.0, -cs_[0]], [0.0, -c, -cs_[1]], [0.0, -s, -cs_[2]]])
        b = np.array([0.0, -s * om * om, -1.0 + c * om * om])
        xdd, thdd, _ = np.linalg.solve(a, b)
        return [om, thdd, v, xdd]

    sol = solve_ivp(rhs, (0.0, float(tau[-1])), [0.0, -w, xi, xi_dot], method="DOP853", rtol=1e-11,
                    atol=1e-13, t_eval=tau)
    return sol.y[0]


@CLAIMS.claim("§5, last paragraph", "with j = 1 walking in place is the basic regime of a spatial walk "
              "along NX: the lateral oscillations of C do not depend on the longitudinal motion and obey "
              "(1.2) with j = 1")
def spatial_walk_independence() -> ClaimResult:
    from legval.models.biped_3d import SPATIAL_CONTACT
    from legval.sim.spatial_walking import simulate_spatial_walking
    from legval.theory import walking

    worst = 0.0
    for delta, h, w in SPATIAL_CASES:
        tau = np.linspace(0.0, walking.step_time(1.0, delta, h, w), 201)
        ref = _spatial_stance(delta, h, w, 0.0, 0.0, tau)
        worst = max(worst, max(float(np.max(np.abs(_spatial_stance(delta, h, w, xi, v, tau) - ref)))
                               for xi, v in SPATIAL_PLACEMENTS[1:]))
        # ... and that θ(τ) is (1.2) with j = 1: the glued step time of theory.walking
        worst = max(worst, abs(float(ref[-1])))
    # MuJoCo: the type-1° body scaled to ρ = 0.1 m (δ = 0.5, h = 1) at 0.5 m/s (the Froude number of
    # 1 m/s at ρ = 0.4 m), one full cycle after the start; dt and the foot scaled with ρ (the per-τ
    # step error of the ρ = 0.4 m runs of ``legval spatial``, which also walks in place and j = 1.1)
    p = standing.BipedParams(10.0, 0.1, 0.0, 0.05, 0.1)
    contact = SPATIAL_CONTACT.replace(timestep=5e-5, solref=(2.5e-4, 1.0), foot_radius=1.25e-4)
    r = simulate_spatial_walking(p, 0.2 / p.time_scale, 0.5, 3, contact=contact)
    per = r.period / r.period_theory - 1.0
    spd = r.forward_speed / 0.5 - 1.0
    ok = worst < 1e-8 and not r.fell and abs(per) < 5e-3 and abs(spd) < 1e-2
    return verdict(ok, f"theory: θ(τ) of the 3-D point mass under R on S→C is the same for foot placements "
                   f"ξ ∈ [−0.6, 0.3], ξ' ∈ [−0.5, 2] to {worst:.1g} rad and returns to θ = 0 at (1.2)'s "
                   f"glued step time, for 3 (δ, h); MuJoCo (δ = 0.5, h = 1, ρ = 0.1 m, 0.5 m/s, one "
                   f"cycle): period {100 * per:+.3f} % vs theory.walking.period(1, δ, h, ω0), mean speed "
                   f"{100 * spd:+.2f} % of the asked (ρ = 0.4 m at 0–2.5 m/s, types 1° and 4°, and "
                   "j = 1.1: legval spatial)",
                   theory_max_theta_difference_rad=worst, cases=SPATIAL_CASES, placements=SPATIAL_PLACEMENTS,
                   period_rel_err=per, speed_rel_err=spd, switches=r.n_switches)
