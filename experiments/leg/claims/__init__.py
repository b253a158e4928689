"""``legval claims static``: the stated results of Bolotnik & Kumakshev (1997) as a ledger.

One claim function per stated result of §3 (items 1°–4°), §4.1–§4.4 (the characteristic points
x1, x2, x̃, x3, x⁽¹⁾, x⁽²⁾, x⁽³⁾ and how they move) and §5 (conclusions). Each is checked on the
paper's own parameters (4.1) — l1 = 0.15 m, M1⁰ = 43 N·m, massless uniform rods — on the
panel grid of ``legval figures static`` (h ∈ {0.20, 0.24, 0.28} m × μ ∈ {0.2, 0.5, 1.0},
l2 ∈ {0.15, 0.17, 0.19, 0.21} m obeying (4.5)) and on random legs of the paper's domain
(4.2), (4.3), (4.5) drawn with a fixed seed. l1 and M1⁰ are fixed without loss of generality
(§4: they have independent dimensions).

Numerical resolution, stated once: curves are sampled at N_GRID = 2000 feet over [−x*, x*];
touch points of F* with (3.12) are refined by bisection to ~1e-9 m; "F* on (3.12)" means equal
to 1e-9 relative; limits x → ±x* are evaluated at ±x*(1 − 1e-10), where F* is within
O(√1e-10) = 1e-5 relative of its limit, so limit comparisons use 1e-4. A monotonicity
statement is checked between grid points with differences below 1e-9·F* counted as equal.

The claims live in one module per section of the paper, registered in the paper's order by
:data:`SECTIONS`: :mod:`.section1`, :mod:`.section3`, :mod:`.section41`, :mod:`.section42`,
:mod:`.section43_44`, :mod:`.section5`; the legs and helpers they share are in :mod:`.oracles`,
the English statements beside the Russian quotes in :mod:`.english`.
"""

from __future__ import annotations

import argparse

from legval.experiments.common.ledger import Ledger, ledger_cli
from legval.experiments.leg.cases import L1, M1MAX, leg
from legval.experiments.leg.claims import section1, section3, section5, section41, section42, section43_44
from legval.experiments.leg.claims.english import ENGLISH
from legval.experiments.leg.claims.oracles import (
    LIMIT_RTOL,
    N_GRID,
    N_RANDOM,
    PAPER,
    POS_TOL,
    SEED,
    Sweep,
    both,
    check_sweeps,
    cps,
    end_ratio,
    end_value,
    failures,
    growth,
    info,
    legs_ge1,
    m2_crit,
    monotone_seq,
    panels,
    paper_legs,
    random_legs,
    strictly_monotone,
    sweep_m2,
)
from legval.experiments.leg.claims.section41 import FIG2_L2

#: the sections in the paper's order: the ledger lists their claims in this order
SECTIONS = (section1, section3, section41, section42, section43_44, section5)

LEDGER = Ledger(PAPER, [c for s in SECTIONS for c in s.CLAIMS.claims], english=ENGLISH)


def configure(parser: argparse.ArgumentParser) -> None:
    """``legval claims static`` has only the common options (--out, --json, --quiet)."""


def run_cli(args: argparse.Namespace) -> int:
    """Run and print the ledger; write claims.json under --out."""
    return ledger_cli(LEDGER, args)


__all__ = ["FIG2_L2", "L1", "LEDGER", "LIMIT_RTOL", "M1MAX", "N_GRID", "N_RANDOM", "PAPER", "POS_TOL",
           "SECTIONS", "SEED", "Sweep", "both", "check_sweeps", "configure", "cps", "end_ratio",
           "end_value", "failures", "growth", "info", "leg", "legs_ge1", "m2_crit", "monotone_seq",
           "panels", "paper_legs", "random_legs", "run_cli", "strictly_monotone", "sweep_m2"]
