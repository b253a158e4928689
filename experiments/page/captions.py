"""Captions of the report's figures and videos: what is plotted, which line is the simulation and
which the theory, and the key number (read from the section's own JSON). Standard library only."""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

from legval.experiments.page.tables import num

Data = dict[str, Any]


def _get(data: Data, file: str, *keys: str | int) -> Any:
    v: Any = data.get(file, {})
    for k in keys:
        try:
            v = v[k]
        except (KeyError, IndexError, TypeError):
            return None
    return v


def _static_fig(n: int) -> Callable[[Data], str]:
    def cap(data: Data) -> str:
        listed = _get(data, "static-figures/figures_static.json", "curves")
        curves = [c for c in listed if c.get("figure") == f"fig{n}"] if isinstance(listed, list) else []
        if n == 2:
            what = ("F*(x), the largest friction force of Problem 2.1, against the foot position x for "
                    "l2 = l1 + 0.01(i − 1), i = 1…8 (curve labels), γ = +1, h = 0.24 m, μ = 0.2")
        else:
            knee = "γ = +1 (knee forward)" if n in (3, 4) else "γ = −1 (knee backward)"
            m2 = 10 if n in (3, 5) else 30
            what = (f"F*(x) for {knee}, M2⁰ = {m2} N·m, one panel per (h, μ) and one coloured line per l2 "
                    "(legend under the panels)")
        return (f"Fig. {n} of Bolotnik & Kumakshev, from theory only: {what}; black: the bound (3.12), "
                "grey: x = 0 (dotted) and x = −μh (solid)." + (f" {len(curves)} curves." if curves else "")
                + " The simulated points on these panels are in the friction section.")
    return cap


def _friction_panels(data: Data) -> str:
    worst = _get(data, "friction/friction.json", "summary", "chosen", "max_abs_rel_err_F")
    margin = _get(data, "friction/friction.json", "summary", "chosen", "edge_margin")
    lam, slipped, cases, rate = (_get(data, "friction/friction.json", "summary", "chosen", k) for k in
                                 ("growth_lambda", "slipped_as_predicted", "slip_growth_cases",
                                  "max_abs_rel_err_growth"))
    return ("The panels of Figs. 2–6 that the MuJoCo sweep covers, drawn as in the paper: lines are the "
            "theory F*(x) (one colour per l2), circles the simulated F at the optimal torques M1*, M2* "
            f"(chosen contact settings; on a friction edge F = μN, moved {num(margin, 1)} inside the cone: "
            "exactly on it the foot is in limiting equilibrium, unstable against slip, and round-off "
            "decides). "
            f"Worst |F/F* − 1| = {num(worst, 3)}, written on each panel. Just outside the cone "
            f"(λ = 1 + {num(lam - 1 if lam is not None else None, 1)}) {num(slipped)} of {num(cases)} "
            "friction-edge threshold cases slipped along −sign F*, as the stability of the optimum predicts, "
            f"the slip growing as exp(σt), σ = √(k/m_eff) of the rigid leg, to within "
            f"{'—' if rate is None else num(100 * rate, 2)} % "
            "(MuJoCo's soft contact slows the fastest slips; the contact model doc has the theory and the "
            "convergence as the contact stiffens).")


def _friction_all(data: Data) -> str:
    s = _get(data, "friction/friction.json", "summary") or {}
    return ("Every curve of the sweep, heavy rods on inclined planes included: black line the theory F*(x), "
            "circles the sim with the chosen contact settings, crosses the sim with MuJoCo's defaults "
            f"(baseline; {s.get('default', {}).get('diverged', '—')} of "
            f"{s.get('default', {}).get('cases', '—')} "
            f"runs diverged). Worst |F/F* − 1| with the chosen settings: "
            f"{num(s.get('chosen', {}).get('max_abs_rel_err_F'), 3)}.")


_STANDING_FIGS = {
    "fig2.png": "Fig. 2 of Beletsky & Golubitskaya, from theory: the types а–д of the phase portrait in the "
                "planes j = 1.5 and j = 3 over (δ, h), with the surfaces δ = 1, (2.6) and r = j.",
    "fig3.png": "Fig. 3, from theory: phase portraits of types а–д on θ ∈ [−2π, 0]; shaded R_z > 0 "
                "(corrected "
                "(1.8)), grey level sets of (1.4), black separatrices, orange θ'(c*₂, θ), green dashed ±κ(θ) "
                "(3.3), red the critical angles θ*₁,₂ (2.1), dots the stationary points (filled: stable).",
    "fig4.png": "Fig. 4, from theory: the three variants 1°–3° of the curve κ(θ) = ±√f(θ) of (3.4) at j = "
                "1.2, "
                "with the poles (dotted) and the roots of f (squares).",
    "fig5.png": "Fig. 5, from theory: the strips 1°–3° of the κ-curve (solid lines) and the portrait sectors "
                "(dashed) for j = 1.2 and j = 2, each region labelled as in the paper.",
    "fig6.png": "Fig. 6, from theory: the regions R_z > 0 in the sectors 2°б and 2°в of strip 2° (top: whole "
                "plane, bottom: zoom on the critical angles); same key as Fig. 3.",
    "fig7.png": "Fig. 7, from theory: the region R_z > 0 in sector 3°в (left: whole plane, right: zoom); "
                "same key as Fig. 3.",
}


def _standing(name: str) -> Callable[[Data], str]:
    def cap(data: Data) -> str:
        c = _get(data, "standing/standing.json", "summary", "chosen") or {}
        if name == "theta_Rz.png":
            return ("θ(t) and R_z(t) of each oscillation run with the chosen settings: thick black the "
                    "theory "
                    "(ODE (1.2), corrected (1.8)), thin red dashed MuJoCo; the lower panels of each pair "
                    "show "
                    "the residual sim − theory, which the upper panels cannot resolve. Worst θ error "
                    f"{num(100 * (c.get('theta_err_over_amplitude_max') or float('nan')), 3)} % of the "
                    f"amplitude, worst |ΔR_z| {num(c.get('Rz_err_max'), 3)} Mg.")
        if name == "period_amplitude.png":
            return ("Period against amplitude, per parameter set: black the quadrature of (1.4), grey dotted "
                    "the linearization (2.3), red dots MuJoCo. Worst |T/T_(1.4) − 1| = "
                    f"{num(c.get('period_rel_err_max'), 3)}.")
        if name == "phase_plane.png":
            return ("The simulated orbits (red) on the theory's phase plane: grey level sets of the first "
                    "integral (1.4), shaded where R_z ≤ 0; one panel per parameter set.")
        if name == "liftoff.png":
            e = c.get("liftoff_err_s") or [None, None]
            return ("R_z(t) up to lift-off for each lift-off start: solid the theory (corrected (1.8) along "
                    "(1.2)), dashed MuJoCo, one colour per start (legend); vertical lines the predicted "
                    f"lift-off. Sim minus theory: {num(1e3 * e[0] if e[0] is not None else None, 3)} … "
                    f"{num(1e3 * e[1] if e[1] is not None else None, 3)} ms.")
        return name
    return cap


def _walking(name: str) -> Callable[[Data], str]:
    def cap(data: Data) -> str:
        s = _get(data, "walking/walking.json", "summary") or {}
        if name == "fig8_regions.png":
            return ("Fig. 8 of Beletsky & Golubitskaya with the simulation: the region of controllability "
                    "of each type 1°–4° (grey, theory), the curve κ where R_z = 0 (red dashed, theory) and "
                    "the "
                    "simulated orbits (solid: walks, dotted: a start outside the region; × where the foot "
                    f"lifted off). {s.get('walked_without_fall', '—')} of {s.get('walks', '—')} walks "
                    "without a fall.")
        if name == "fig9_types.png":
            return ("Fig. 9, from theory: the types 1°–4° of the region of controllability over (δ, h) for "
                    "each j (colour key in the legend), with δ = 1 and δ = δ_p(j, h); dots the simulated "
                    "parameter sets.")
        if name == "period_amplitude.png":
            return ("Period against amplitude of walking in place: lines the quadrature of the glued "
                    "portrait "
                    "(theory), black dots MuJoCo. Worst |T/T_th − 1| = "
                    f"{num(s.get('max_abs_period_rel_err'), 3)}.")
        return name
    return cap


def _spatial(name: str) -> Callable[[Data], str]:
    def cap(data: Data) -> str:
        s = _get(data, "spatial/spatial.json", "summary") or {}
        if name == "spatial_theta.png":
            return ("The spatial walk (point-mass body, j = 1) walking along NX: θ(t) of the lateral sway at "
                    "several forward speeds (MuJoCo, coloured) over the walk in place (black), with the "
                    "planar glued period (theory). Worst |T/T_th − 1| = "
                    f"{num(s.get('max_abs_period_rel_err'), 3)}; spread of the periods between speeds "
                    f"{num(s.get('max_period_spread_rel'), 3)}.")
        if name == "spatial_speed.png":
            return ("Mean forward speed of the hip against the asked speed (MuJoCo dots, the identity line "
                    "the target) and its swing within a step; worst |v/v_asked − 1| = "
                    f"{num(s.get('max_abs_speed_rel_err'), 3)}.")
        return name
    return cap


def _robot_leg(data: Data) -> str:
    s = _get(data, "robot-leg/robot_leg.json", "summary") or {}
    return ("The traction limit F*(x) of legval's quadruped leg read from its own MJCF (round foot, off-axis "
            "mass centres, the knee's asymmetric limit), forward and backward, with the weight-limited "
            f"line N ≤ m g = {num(s.get('weight_limit_N'), 4)} N; circles: held in MuJoCo on the robot's own "
            f"model (legval's contact settings {s.get('legval_held', '—')}, the file's own "
            f"{s.get('shipped_held', '—')}), crosses: crept or slipped.")


#: (section, file) -> caption maker
FIGURES: dict[tuple[str, str], Callable[[Data], str]] = {
    **{("static-figures", f"fig{n}.png"): _static_fig(n) for n in range(2, 7)},
    ("friction", "figs_sim.png"): _friction_panels,
    ("friction", "friction.png"): _friction_all,
    **{("standing-figures", k): (lambda data, v=v: v) for k, v in _STANDING_FIGS.items()},
    **{("standing", k): _standing(k) for k in ("theta_Rz.png", "period_amplitude.png", "phase_plane.png",
                                               "liftoff.png")},
    **{("walking", k): _walking(k) for k in ("fig8_regions.png", "fig9_types.png", "period_amplitude.png")},
    **{("spatial", k): _spatial(k) for k in ("spatial_theta.png", "spatial_speed.png")},
    ("robot-leg", "robot_leg.png"): _robot_leg,
}

VIDEOS = {
    "friction": "The two-link leg of Fig. 2 pressing on the plane at the optimum (M1*, M2*): watch the foot "
                "hold with F = F* (arrow inside the friction cone); then the torques are pushed 3 % past the "
                "optimum and the foot slips (slow motion, speed written on each frame).",
    "standing": "The biped balancing on one leg under the servo (1.7): watch the sim's R_z beside the "
                "theory's "
                "at the same state (both ≈ 1 Mg at rest); then a start that leaves the R_z > 0 region: the "
                "foot lifts off within a fraction of a millisecond of the predicted time (slow motion).",
    "walking": "Walking in place, type 1°: the support leg (highlighted) switches at θ = 0; watch the "
               "measured "
               "half period beside the quadrature's step time and the ground-force arrows.",
    "robot-leg": "legval's quadruped, its own MJCF with the trunk held level: the front right leg pushes "
                 "at its traction limit F* (arrow inside the friction cone) and the foot holds; then the "
                 "torques are pushed 3 % past the limit and the foot slips (slow motion, speed written on "
                 "each frame).",
    "spatial": "The spatial biped (a point mass on a massless rod, j = 1) walking forward along NX, the "
               "camera following: watch the support leg (highlighted) switch at θ = 0 while the body "
               "sways sideways exactly as in the walk in place.",
}


def figure_caption(section: str, file: str, data: Data) -> str:
    """The caption of a figure ``<section>/<file>``; a plain description when none is defined."""
    make = FIGURES.get((section, file))
    if make is not None:
        return make(data)
    return f"Figure of the {section} section ({file.rsplit('.', 1)[0].replace('_', ' ')})."
