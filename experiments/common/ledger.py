"""Claims ledgers: each stated result of a paper as a function returning a verdict with numbers.

A claim function takes no required arguments (it runs on the paper's own parameters or on a
stated grid) and returns a :class:`ClaimResult`. A claim the numbers contradict is reported as
``CONTRADICTED`` with the counterexample in ``evidence`` — never bent to pass.

Usage::

    LEDGER = Ledger("Bolotnik & Kumakshev (1997)")

    @LEDGER.claim("§3 1°", "F* is finite for all 0 < x <= x*")
    def finite_forward(): ...
        return verdict(ok, "max F* over (0, x*) = ...", max_F=...)
"""

from __future__ import annotations

import enum
import traceback
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

from legval.experiments.common.provenance import to_jsonable


class Verdict(enum.Enum):
    """Outcome of checking one claim."""

    CONFIRMED = "confirmed"
    CONTRADICTED = "contradicted"
    QUALIFIED = "qualified"  # true only with a stated restriction, given in the summary
    ERROR = "error"  # the check itself failed to run (a bug, reported, not hidden)


@dataclass(frozen=True)
class ClaimResult:
    """What a claim function returns (``ref`` and ``statement`` are filled in by the ledger)."""

    verdict: Verdict
    summary: str
    evidence: dict[str, Any] = field(default_factory=dict)
    ref: str = ""
    statement: str = ""
    english: str = ""  # the statement in English when ``statement`` quotes the paper in Russian


def verdict(ok: bool, summary: str, **evidence: Any) -> ClaimResult:
    """CONFIRMED if ``ok`` else CONTRADICTED, with a one-line summary and the numbers behind it."""
    return ClaimResult(Verdict.CONFIRMED if ok else Verdict.CONTRADICTED, summary, evidence)


@dataclass
class Ledger:
    """An ordered collection of claims of one paper."""

    paper: str
    claims: list[tuple[str, str, Callable[[], ClaimResult]]] = field(default_factory=list)
    #: ref -> the statement in English, for the claims whose statement quotes the paper in Russian
    english: dict[str, str] = field(default_factory=dict)

    def claim(self, ref: str, statement: str) -> Callable[[Callable[[], ClaimResult]],
                                                          Callable[[], ClaimResult]]:
        """Decorator registering a claim function under its paper reference (e.g. "§3 1°")."""
        def register(fn: Callable[[], ClaimResult]) -> Callable[[], ClaimResult]:
            self.claims.append((ref, statement, fn))
            return fn
        return register

    def run(self, progress: bool = False) -> list[ClaimResult]:
        """Evaluate every claim; a claim that raises is reported as ``ERROR`` with the traceback."""
        from legval.experiments.common.progress import track

        out = []
        for ref, statement, fn in track(self.claims, f"claims: {self.paper}", enabled=progress):
            try:
                res = fn()
            except Exception as exc:  # noqa: BLE001 - a failing check is itself a result
                res = ClaimResult(Verdict.ERROR, f"{type(exc).__name__}: {exc}",
                                  {"traceback": traceback.format_exc()})
            out.append(ClaimResult(res.verdict, res.summary, res.evidence, ref, statement,
                                   self.english.get(ref, "")))
        return out


def results_to_json(paper: str, results: list[ClaimResult]) -> dict[str, Any]:
    """A JSON-ready ledger."""
    return {"paper": paper, "claims": [to_jsonable(r) for r in results]}


def format_ledger(paper: str, results: list[ClaimResult]) -> str:
    """A plain-text table of the ledger for the terminal."""
    lines = [f"Claims ledger — {paper}", ""]
    for r in results:
        lines.append(f"[{r.verdict.value.upper():>12}] {r.ref}: {r.statement}")
        lines.append(f"{'':15}{r.summary}")
    counts = {v: sum(r.verdict is v for r in results) for v in Verdict}
    lines.append("")
    lines.append(", ".join(f"{n} {v.value}" for v, n in counts.items()))
    return "\n".join(lines)


def ledger_cli(ledger: Ledger, args: Any) -> int:
    """Shared body of ``legval claims SYSTEM``: run, print, write ``claims.json`` under --out."""
    import json
    from pathlib import Path

    from legval.experiments.common.provenance import provenance, write_json

    results = ledger.run(progress=not args.quiet)
    payload = results_to_json(ledger.paper, results)
    payload["provenance"] = provenance()
    write_json(Path(args.out) / "claims.json", payload)
    print(json.dumps(to_jsonable(payload), indent=2) if args.json
          else format_ledger(ledger.paper, results))
    return 0
