"""§4 of Beletsky & Golubitskaya: long spin, simple connectedness, and the motions of §2–§4 in time.

The region R_z > 0 simply connected iff r < j and (j < 2 ⇒ h < 2√(j − 1)), by labelling a grid
mask; the printed dimensional form (4.1) against the exact one; motions started between the
critical angles losing a constraint in finite time; type б (Fig. 3б) always lifting off; R_z > 0
covering the plane as j → ∞. Two claims of earlier sections are checked here because they too
integrate (1.2) in time, and keep their place in the ledger: §2 в (type в, foot hinged: every
phase curve broken at a critical angle, integrated in the regularized time dτ = |Φ|dσ) and §3
(small oscillations about a stable θ°₁ keep R_z > 0 for ever).
"""

from __future__ import annotations

import math

import numpy as np
from scipy.ndimage import label

from legval.experiments.biped.claims.oracles import (
    PAPER,
    SEED,
    h_curve,
    lower_equilibrium,
    phi_roots,
    restrict,
    samples,
    tally,
)
from legval.experiments.common.ledger import ClaimResult, Ledger, verdict
from legval.theory import standing

CLAIMS = Ledger(f"{PAPER}, §4")


def rz_region_topology(j: float, delta: float, h: float, n: int = 361, omega_max: float = 4.0
                       ) -> tuple[int, int]:
    """(components, holes) of the mask R_z > 0 on an n×n grid of θ ∈ [−2π, 0], |θ'| ≤ omega_max
    (4-connectivity; a hole is a component of the complement not touching the window's edge)."""
    th, om = np.meshgrid(np.linspace(-2 * math.pi, 0, n), np.linspace(-omega_max, omega_max, n))
    mask = standing.rz_positive(th, om, j, delta, h)
    _, comps = label(mask)
    lab, k = label(~mask)
    edge = set(np.unique(np.concatenate([lab[0], lab[-1], lab[:, 0], lab[:, -1]]))) - {0}
    return comps, k - len(edge)


@CLAIMS.claim("§4", "the region R_z > 0 is simply connected iff r < j and (for j < 2) h < 2√(j − 1)")
def simply_connected() -> ClaimResult:
    rows = samples(n=120, j=(1.0, 3.0), delta=(0.0, 2.0), h=(0.02, 3.0))
    rows = restrict(rows, lambda j, d, h: abs(math.hypot(d, h) - j) > 0.05 and abs(d - 1) > 0.02
                    and abs(h - 2 * math.sqrt(j - 1)) > 0.05 and abs(h - j) > 0.05)
    bad, n_true = [], 0
    for j, d, h in rows:
        comps, holes = rz_region_topology(j, d, h)
        cond = math.hypot(d, h) < j and (j >= 2 or h < 2 * math.sqrt(j - 1))
        n_true += cond
        if (comps == 1 and holes == 0) != cond:
            bad.append((float(j), float(d), float(h), comps, holes))
    return tally(rows, bad, f"components/holes of R_z > 0 on a 361² grid (θ ∈ [−2π, 0], |θ'| ≤ 4) vs "
                 f"the condition ({n_true} samples satisfy it; 0.05 margins to the surfaces)",
                 condition_true=n_true)


@CLAIMS.claim("§4 (4.1)", "in dimensional form the simple-connectedness conditions are d² + H² < K² "
              "(as printed)")
def printed_4_1() -> ClaimResult:
    rng = np.random.default_rng(SEED + 7)
    against, sufficient_fail = [], 0
    for _ in range(2000):
        rho, K = rng.uniform(0.05, 1.0), rng.uniform(0.05, 1.0)
        d, H = rng.uniform(0, 1.5), rng.uniform(0.01, 1.5)
        p = standing.BipedParams(M=1.0, rho=rho, J_C=K * K, d=d, H=H)
        j, dl, hh = p.nondimensional()
        true = math.hypot(dl, hh) < j and (j >= 2 or hh < 2 * math.sqrt(j - 1))
        printed = d * d + H * H < K * K
        if printed != true:
            against.append({"rho": rho, "K": K, "d": d, "H": H, "printed": printed, "condition": true})
        sufficient_fail += printed and not true
    ex = against[0] if against else None
    kind = ("(4.1) is sufficient, not equivalent" if against and not sufficient_fail else
            "(4.1) is not even sufficient" if sufficient_fail else "(4.1) is equivalent")
    return verdict(not against, f"(4.1) disagrees with r < j & (j < 2 ⇒ h < 2√(j − 1)) on "
                   f"{len(against)}/2000 random bodies ({len(against) - sufficient_fail} with the condition "
                   f"true and (4.1) false, "
                   f"{sufficient_fail} the other way): {kind}; the exact form is ρ√(d² + H²) < ρ² + K² and "
                   f"(K ≥ ρ or H < 2K)"
                   + (f"; counterexample ρ = {ex['rho']:.3g}, K = {ex['K']:.3g}, d = {ex['d']:.3g}, "
                      f"H = {ex['H']:.3g} (SI, m)" if ex else ""),
                   n=2000, disagreements=len(against), not_sufficient=sufficient_fail,
                   counterexamples=against[:3],
                   corrected="ρ√(d² + H²) < ρ² + K² and, when K < ρ, H < 2K", seed=SEED + 7)


@CLAIMS.claim("§4", "starting between the critical angles, θ(0) ∈ (θ*₁, θ*₂), the motion reaches Φ = 0 "
              "or R_z = 0 in finite time")
def between_critical_ends() -> ClaimResult:
    rows = restrict(samples(n=200), lambda j, d, h: math.hypot(d, h) > j + 1e-2)[:40]
    rng = np.random.default_rng(SEED + 8)
    bad, taus = [], []
    for j, d, h in rows:
        t1, t2 = phi_roots(j, d, h)
        for _ in range(3):
            th0 = rng.uniform(t1, t2)
            om0 = rng.uniform(-1, 1)
            if not float(standing.vertical_reaction(th0, om0, j, d, h)) > 1e-6:
                om0 = 0.0
                if not float(standing.vertical_reaction(th0, 0.0, j, d, h)) > 1e-6:
                    continue
            res = standing.liftoff(j, d, h, th0, om0, tau_max=200.0)
            if res.tau is None:
                bad.append((float(j), float(d), float(h), th0, om0, res.reason.value))
            else:
                taus.append(res.tau)
    return verdict(not bad, f"{len(taus)}/{len(taus) + len(bad)} motions started in (θ*₁, θ*₂) with R_z > 0 "
                   f"lose a constraint by τ = {max(taus):.3g} (standing.liftoff, tau_max 200)",
                   n=len(taus) + len(bad),
                   max_tau=max(taus), counterexamples=bad[:5], seed=SEED + 8)


def hits_critical(j: float, delta: float, h: float, theta0: float, omega0: float, tau_max: float
                  ) -> tuple[float | None, float]:
    """Foot hinged (no R_z condition): integrate (1.2) in the regularized form p = Φθ', dτ = |Φ|dσ
    (smooth through Φ = 0) until Φ = 0. Returns (τ at Φ = 0 or None before tau_max, |p| there);
    |p| > 0 at Φ = 0 means θ' = p/Φ is unbounded: the phase curve is broken there."""
    from scipy.integrate import solve_ivp

    phi0 = float(standing.Phi(theta0, j, delta, h))
    s0 = 1.0 if phi0 > 0 else -1.0

    def rhs(_s, y):
        phi = j + h * math.cos(y[0]) + delta * math.sin(y[0])
        return [s0 * y[1], s0 * j * phi * (delta + math.sin(y[0])), s0 * phi]

    def ev_phi(_s, y):
        return j + h * math.cos(y[0]) + delta * math.sin(y[0])

    def ev_tau(_s, y):
        return y[2] - tau_max

    ev_phi.terminal = ev_tau.terminal = True
    sol = solve_ivp(rhs, (0.0, 1e3 * (tau_max + 1)), [theta0, phi0 * omega0, 0.0], method="DOP853",
                    rtol=1e-10, atol=1e-12, max_step=0.05, events=[ev_phi, ev_tau])
    if sol.t_events[0].size:
        y = sol.y_events[0][0]
        return float(y[2]), abs(float(y[1]))
    return None, math.nan


@CLAIMS.claim("§2 в", "type в (r > j, δ > 1), foot hinged: from any state the body reaches a critical angle "
              "with unbounded speed in finite time (all phase curves are broken)")
def type_v_all_broken() -> ClaimResult:
    rows = restrict(samples(n=400, delta=(1.0 + 1e-3, 2.5)),
                    lambda j, d, h: math.hypot(d, h) > j + 1e-2)[:40]
    rng = np.random.default_rng(SEED + 9)
    bad, taus, ps = [], [], []
    for j, d, h in rows:
        for _ in range(3):
            th0, om0 = rng.uniform(-2 * math.pi, 0), rng.uniform(-2, 2)
            if abs(float(standing.Phi(th0, j, d, h))) < 1e-3:
                continue
            tau, p = hits_critical(j, d, h, th0, om0, tau_max=200.0)
            if tau is None or not p > 1e-6:
                bad.append((float(j), float(d), float(h), th0, om0))
            else:
                taus.append(tau)
                ps.append(p)
    return verdict(not bad, f"{len(taus)}/{len(taus) + len(bad)} random states reach Φ = 0 by "
                   f"τ = {max(taus):.3g} with |Φθ'| ≥ {min(ps):.3g} there (θ' unbounded)",
                   n=len(taus) + len(bad), max_tau=max(taus), min_abs_p=min(ps), counterexamples=bad[:5],
                   seed=SEED + 9)


@CLAIMS.claim("§3", "small oscillations about a stable θ°₁ keep R_z > 0 for ever: the machine stands on one "
              "leg indefinitely, balancing about θ°₁")
def small_oscillations_keep_contact() -> ClaimResult:
    rows = restrict(samples(n=300, delta=(0.0, 0.95)), lambda j, d, h: h < h_curve(j, d) - 1e-2)[:60]
    bad, amps = [], []
    for j, d, h in rows:
        lo = lower_equilibrium(d)
        crit = phi_roots(j, d, h)
        room = min([abs(lo - c) for c in crit] if crit else [math.inf])
        a = min(0.05, 0.2 * room)
        res = standing.liftoff(j, d, h, lo - a, 0.0, tau_max=500.0)
        amps.append(a)
        if res.reason is not standing.LiftoffReason.BOUNDED:
            bad.append((float(j), float(d), float(h), a, res.reason.value))
    return verdict(not bad, f"{len(rows) - len(bad)}/{len(rows)} oscillations of amplitude "
                   f"min(0.05, 0.2·distance to θ*) rad (≥ {min(amps):.2g}) about a stable θ°₁ are closed "
                   f"orbits with R_z > 0 (standing.liftoff: BOUNDED)", n=len(rows), min_amplitude=min(amps),
                   counterexamples=bad[:5], seed=SEED)


@CLAIMS.claim("§4 Fig. 3б", "type б (r < j, δ > 1): every motion lifts off (R_z → 0) in finite time")
def type_b_lifts_off() -> ClaimResult:
    rows = restrict(samples(n=400, delta=(1.0 + 1e-3, 2.5)),
                    lambda j, d, h: math.hypot(d, h) < j - 1e-2)[:40]
    rng = np.random.default_rng(SEED + 10)
    bad, taus = [], []
    for j, d, h in rows:
        for _ in range(3):
            th0, om0 = rng.uniform(-2 * math.pi, 0), rng.uniform(-1, 1)
            if not float(standing.vertical_reaction(th0, om0, j, d, h)) > 1e-6:
                continue
            res = standing.liftoff(j, d, h, th0, om0, tau_max=200.0)
            if res.reason is standing.LiftoffReason.RZ_ZERO:
                taus.append(res.tau)
            else:
                bad.append((float(j), float(d), float(h), th0, om0, res.reason.value))
    return verdict(not bad, f"{len(taus)}/{len(taus) + len(bad)} random states with R_z > 0 lift off by "
                   f"τ = {max(taus):.3g} (standing.liftoff, tau_max 200)", n=len(taus) + len(bad),
                   max_tau=max(taus), counterexamples=bad[:5], seed=SEED + 10)


@CLAIMS.claim("§4", "as j → ∞ the region R_z > 0 covers the whole phase plane")
def large_j_covers_plane() -> ClaimResult:
    js = (2.0, 8.0, 32.0, 128.0, 512.0)
    th, om = np.meshgrid(np.linspace(-2 * math.pi, 0, 301), np.linspace(-3, 3, 301))
    fracs = {}
    for d, h in ((0.5, 0.5), (1.5, 1.0), (0.8, 3.0)):
        fracs[f"δ={d:g}, h={h:g}"] = [float(standing.rz_positive(th, om, j, d, h).mean()) for j in js]
    ok = all(np.all(np.diff(v) >= -1e-3) and v[-1] > 0.99 for v in fracs.values())
    return verdict(ok, "share of θ ∈ [−2π, 0], |θ'| ≤ 3 with R_z > 0 (301² grid) for j = "
                   + "/".join(f"{j:g}" for j in js) + ": "
                   + "; ".join(f"{k}: " + "/".join(f"{x:.3f}" for x in v) for k, v in fracs.items()),
                   j=js, shares=fracs)
