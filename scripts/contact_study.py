"""Contact study of the two-link leg: how closely MuJoCo's soft contact reproduces rigid Coulomb statics.

Regenerates the table of docs/contact-model.md ("Two-link leg"): starting from MuJoCo's default
settings, the chosen settings are switched on one at a time, and for each rung of the ladder and
each test case the script measures

- the relative error of F and N under the optimal torques M1*, M2* (end of a 1.5 s run),
- the pre-load penetration ε and the penetration at the end,
- the slip speed over the 1 s hold window at λ = F/(μN) = 0.5, 0.9, 0.99, 1.0, 1.01 on the path
  of :func:`legval.sim.static.torques_on_path` (creep inside the cone, slip outside),
  with the verdict of sim.static (H: holds, S: slips — slip speed > 1 µm/s, or a displacement
  > 10 µm over the run, or contact lost),
- the bisected stick/slip threshold λ (the rigid threshold is λ = 1).

Usage::

    .venv/bin/python scripts/contact_study.py [--out out/contact-study]

Writes contact_study.json (with provenance) and contact_study.md (the table); ~1 min on 2 cores.
"""

from __future__ import annotations

import argparse
import math
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

from legval.experiments.common.provenance import provenance, write_json
from legval.models.leg import CHOSEN, DEFAULT
from legval.sim.static import find_threshold, quiet_mujoco_warnings, simulate_static, torques_on_path
from legval.theory.errors import SimulationDivergedError
from legval.theory.static_force import LegParams, max_friction


def ladder() -> list:
    """Default settings, then the chosen ones switched on one at a time, ending at CHOSEN."""
    s = [DEFAULT.replace(name="1 MuJoCo default")]
    s.append(s[-1].replace(name="2 + elliptic cone", cone="elliptic"))
    s.append(s[-1].replace(name="3 + impratio 100", impratio=CHOSEN.impratio))
    s.append(s[-1].replace(name="4 + stiff solref/solimp", solref=CHOSEN.solref, solimp=CHOSEN.solimp))
    s.append(s[-1].replace(name="5 + dt 0.5 ms, implicitfast, tight solver", timestep=CHOSEN.timestep,
                           integrator=CHOSEN.integrator, tolerance=CHOSEN.tolerance,
                           iterations=CHOSEN.iterations))
    s.append(s[-1].replace(name="6 + noslip (planar, no slide)", noslip_iterations=CHOSEN.noslip_iterations,
                           noslip_tolerance=CHOSEN.noslip_tolerance))
    s.append(s[-1].replace(name="7 + lateral slide = chosen", lateral_slide=True))
    s.append(CHOSEN.replace(name="8 chosen without noslip", noslip_iterations=0))
    return s


def cases() -> list[tuple[str, LegParams, float, int]]:
    """Massless Fig. 2 leg on both friction edges; heavy rods on δ = 0.3 rad: edge and box vertex."""
    fig2 = LegParams.uniform_rods(0.15, 0.17, mu=0.2, h=0.24, M1max=43.0, M2max=8.6)
    heavy = LegParams.uniform_rods(0.15, 0.17, 2.0, 1.5, mu=0.5, h=0.24, M1max=43.0, M2max=10.0, delta=0.3)
    return [("massless x=-0.10 g=+1", fig2, -0.10, 1), ("massless x=+0.10 g=+1", fig2, 0.10, 1),
            ("heavy d=0.3 x=+0.053 g=+1", heavy, 0.0529, 1),
            ("heavy d=0.3 x=-0.159 g=-1", heavy, -0.1588, -1)]


LAMBDAS = (0.5, 0.9, 0.99, 1.0, 1.01)


def measure(settings, case) -> dict:
    label, p, x, gamma = case
    opt = max_friction(p, x, gamma)
    row = {"settings": settings.name, "case": label, "regime": opt.regime[()].name}
    try:
        r = simulate_static(p, x, gamma, float(opt.M1), float(opt.M2), settings=settings,
                            with_provenance=False)
        row |= {"rel_err_F": r.F / float(opt.F) - 1, "rel_err_N": r.N / float(opt.N) - 1,
                "penetration": r.run.penetration, "depth_end": r.run.depth_end, "status": "ok"}
    except SimulationDivergedError as exc:
        row |= {"rel_err_F": math.nan, "rel_err_N": math.nan, "penetration": math.nan, "depth_end": math.nan,
                "status": str(exc)}
    for lam in LAMBDAS:
        M1, M2 = torques_on_path(p, x, gamma, lam)
        try:
            r = simulate_static(p, x, gamma, M1, M2, settings=settings, with_provenance=False)
            v, holds = r.slip_speed, r.sticks
        except SimulationDivergedError:
            v, holds = math.inf, False  # diverged
        row[f"slip_speed_{lam}"] = v
        row[f"holds_{lam}"] = holds
    th = find_threshold(p, x, gamma, settings)
    row |= {"lam_stick": th.lam_stick, "lam_slip": th.lam_slip, "threshold_ratio": th.ratio}
    return row


def _fmt(v: float, spec: str = ".1e") -> str:
    if isinstance(v, str):
        return v
    if math.isnan(v):
        return "—"
    if math.isinf(v):
        return "NaN (diverged)"
    return format(v, spec)


def table(rows: list[dict]) -> str:
    head = ("| settings | case | \\|F/F*−1\\| | \\|N/N*−1\\| | ε (m) | depth end (m) | "
            + " | ".join(f"v(λ={lam}) (m/s)" for lam in LAMBDAS) + " | threshold λ (stick, slip) |")
    sep = "|" + "---|" * (6 + len(LAMBDAS) + 1)
    lines = [head, sep]
    for r in rows:
        if r["status"] == "ok":
            err = f"{_fmt(abs(r['rel_err_F']))} | {_fmt(abs(r['rel_err_N']))}"
        else:
            err = "diverged | diverged"
        thr = ("slips at every λ ≥ 0.25" if math.isnan(r["lam_stick"])
               else f"({r['lam_stick']:.5f}, {r['lam_slip']:.5f})")
        lines.append(f"| {r['settings']} | {r['case']} | {err} | {_fmt(r['penetration'])} | "
                     f"{_fmt(r['depth_end'])} | "
                     + " | ".join(_fmt(r[f"slip_speed_{lam}"]) + (" H" if r[f"holds_{lam}"] else " S")
                                  for lam in LAMBDAS) + f" | {thr} |")
    return "\n".join(lines) + "\n"


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", default="out/contact-study")
    ap.add_argument("--jobs", type=int, default=2)
    args = ap.parse_args()
    jobs = [(s, c) for s in ladder() for c in cases()]
    with quiet_mujoco_warnings(), ThreadPoolExecutor(max_workers=args.jobs) as pool:
        rows = list(pool.map(lambda sc: measure(*sc), jobs))
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    md = table(rows)
    (out / "contact_study.md").write_text(md)
    write_json(out / "contact_study.json",
               {"rows": rows, "settings": ladder(), "cases": cases(), "provenance": provenance()})
    print(md)


if __name__ == "__main__":
    main()
