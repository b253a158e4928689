"""The headline of the report page: per paper the verdicts and errata, per experiment the key
agreement figures beside their targets — as the experiments judged them (their JSON's
``"headline"``); nothing here judges.

Every number is read from what the run wrote (the sections' JSON files, as carried in
``results.json``) or from the docs ledgers; each :class:`Figure` names its source as
``<file>#<key>.<key>…`` so that a reader (and the browser test) can trace it.
Standard library only.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

from legval.experiments.common.equations import PAPERS, errata_counts
from legval.experiments.common.registry import CLAIMS  # claims section -> the paper it judges
from legval.experiments.common.targets import HEADLINE_KEY, Target, Verdict, number

VERDICTS = ("confirmed", "contradicted", "qualified", "error")


@dataclass(frozen=True)
class Figure:
    """One key figure: what it is, its value(s), the target and whether it is met.

    Attributes:
        section: the section id it links to. label: what it is (plain text).
        values: the number(s) as read (a range has two). sources: where each was read,
            ``<file>#<dotted keys>``. scale, unit: shown value = value × scale, in unit.
        target: the target as text (from the run's own ``targets``). passed: True/False, or None
            for a baseline shown for comparison (MuJoCo's default settings).
        count: for "n of m" figures, the total (values then holds n). digits: significant
            figures shown.
    """

    section: str
    label: str
    values: tuple[float, ...]
    sources: tuple[str, ...]
    target: str
    passed: bool | None
    scale: float = 1.0
    unit: str = ""
    count: int | None = None
    digits: int = 3  # significant figures shown


@dataclass(frozen=True)
class PaperHeadline:
    """One paper: claim verdict counts, errata counts by kind, equation-ledger counts, and the
    report section of its claims ledger."""

    key: str
    title: str
    claims: dict[str, int]
    claims_source: str
    errata: dict[str, int]
    equations: dict[str, int]
    section: str


def lookup(data: dict[str, Any], source: str) -> Any:
    """The value at ``<file>#<k1>.<k2>…`` in a section's data (file -> parsed JSON)."""
    file, _, keys = source.partition("#")
    value: Any = data[file]
    for k in keys.split(".") if keys else ():
        value = value[int(k)] if isinstance(value, list) else value[k]
    return value


def papers(sections: dict[str, dict[str, Any]], errata_text: str,
           equations: dict[str, dict[str, int]]) -> list[PaperHeadline]:
    """Per paper: verdict counts (0 where its claims section has not run), errata kinds, equation
    statuses."""
    errata = errata_counts(errata_text) if errata_text else {}
    out = []
    for sid, key in CLAIMS.items():
        file = f"{sid}/claims.json"
        claims = sections.get(sid, {}).get(file, {}).get("claims", [])
        counts = {v: sum(c.get("verdict") == v for c in claims) for v in VERDICTS}
        out.append(PaperHeadline(key, PAPERS[key], counts, f"{file}#claims", errata.get(key, {}),
                                 equations.get(key, {}), sid))
    return out


def figures(sections: dict[str, dict[str, Any]]) -> list[Figure]:
    """The key figures every section that ran wrote (its JSON's ``"headline"``: the experiment's
    own :class:`~legval.experiments.common.targets.Target` list, verdicts included), in the
    sections' order; each value read at the key the target names."""
    out: list[Figure] = []
    for sid, data in sections.items():
        for file, content in data.items():
            if not (isinstance(content, dict) and isinstance(content.get(HEADLINE_KEY), list)):
                continue
            for t in map(Target.from_json, content[HEADLINE_KEY]):
                sources = tuple(f"{file}#{k}" for k in t.keys)
                values = tuple(number(lookup(data, k)) for k in sources)
                passed = None if t.verdict is Verdict.NOT_JUDGED else t.verdict is Verdict.PASSED
                out.append(Figure(sid, t.label, values, sources, t.limit, passed, scale=t.scale, unit=t.unit,
                                  count=t.count, digits=t.digits))
    return out
