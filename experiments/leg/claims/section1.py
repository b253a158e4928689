"""§1 of Bolotnik & Kumakshev (1997): the conditions of equilibrium — and the stability, which the
paper does not discuss, of the equilibrium that Problem 2.1's optimum makes.

(1.15)–(1.19) are the complete conditions of equilibrium, and the optimum F* of Problem 2.1 lies on
them; on a friction edge ((2.19)/(2.20), F* = μN*) it is a limiting equilibrium. Whether a small slip
of the foot (torques fixed) raises the demanded F/(μN) above 1 or lowers it decides whether the foot,
once disturbed, slides away or sticks again (:mod:`legval.theory.static_stability`). The claim below
counts the verdicts over the legs of the paper's Figs. 3–6 and random legs of its domain.
"""

from __future__ import annotations

from collections import Counter

import numpy as np

from legval.experiments.common.ledger import ClaimResult, Ledger, Verdict
from legval.experiments.leg.claims.oracles import N_RANDOM, PAPER, SEED, info, paper_legs, random_legs
from legval.theory.static_atlas import reach_grid
from legval.theory.static_stability import SlipStability, slip_stability

CLAIMS = Ledger(f"{PAPER}, §1")
#: foot positions per leg and knee bend
N_STABILITY = 400


@CLAIMS.claim("§1 equilibrium (1.15)–(1.19)",
              "«Система уравнений (1.15), (1.16) (или (1.17)) с неравенствами (1.18) и (1.19) есть полная "
              "совокупность условий равновесия двузвенника»")
def equilibrium_at_the_optimum() -> ClaimResult:
    legs = paper_legs(10.0) + paper_legs(30.0) + random_legs(N_RANDOM, None, SEED + 1)
    counts: Counter[SlipStability] = Counter()
    example = None
    for p in legs:
        x = reach_grid(p, N_STABILITY)
        for g in (1, -1):
            r = slip_stability(p, x, g)
            counts.update(r.verdict.ravel())
            unstable = r.verdict == SlipStability.UNSTABLE
            if example is None and unstable.any():  # the unstable foot nearest x = 0, away from the ends
                i = int(np.argmin(np.where(unstable, np.abs(x), np.inf)))
                example = {"leg": info(p), "gamma": g, "x": float(x[i]), "slope": float(r.slope[i]),
                           "F": float(r.F[i])}
    edge = counts[SlipStability.UNSTABLE] + counts[SlipStability.STABLE] + counts[SlipStability.NEUTRAL]
    n_unstable = counts[SlipStability.UNSTABLE]
    evidence = {"legs": len(legs), "feet": sum(counts.values()), "friction_edge": edge,
                "counts": {v.name: counts[v] for v in SlipStability}, "example": example}
    if n_unstable == 0:
        return ClaimResult(Verdict.CONFIRMED, f"no friction-edge optimum is unstable against slip ({edge} "
                                              "checked)", evidence)
    return ClaimResult(
        Verdict.QUALIFIED,
        f"complete conditions of equilibrium, but not of a stable one: at {n_unstable} of the {edge} "
        f"friction-edge optima ({100 * n_unstable / edge:.1f} %; {len(legs)} legs of Figs. 3-6 and random, "
        f"{N_STABILITY} feet per leg and gamma) a slip of the foot at fixed torques raises F/(mu N) above 1 "
        "(d(F/(mu N))/ds < 0 along the slide): a leg run exactly at F* slides away under any disturbance, "
        f"growing as exp(sqrt(k/m_eff) t) — MuJoCo measures the predicted rate (legval friction, slip "
        f"growth); {counts[SlipStability.STABLE]} are stable (the foot sticks again; near x = x* and on "
        f"some mu = 1 panels) and {counts[SlipStability.MARGIN]} box-vertex optima keep a friction margin",
        evidence)
