"""The key figures an experiment judges, decided once, by the experiment: each a frozen
:class:`Target` with what it is, where its value(s) stand in the experiment's own JSON, the limit
it is held to, the unit and the :class:`Verdict`. The experiment writes them (``"headline"`` in its
JSON, :func:`as_json`); the report page only displays them (``legval.experiments.page.headline``)
— it holds no threshold and no experiment's name.
"""

from __future__ import annotations

import enum
import math
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass
from typing import Any

#: the JSON key under which an experiment's targets are written
HEADLINE_KEY = "headline"
#: the JSON key under which an experiment writes its figures' and video's captions ({file name: text})
CAPTIONS_KEY = "captions"


class Verdict(enum.Enum):
    """A key figure's verdict."""

    PASSED = "passed"          #: the value meets its limit
    FAILED = "failed"          #: it does not
    NOT_JUDGED = "not judged"  #: shown for comparison (a baseline, a report-only figure)

    @classmethod
    def of(cls, passed: bool | None) -> Verdict:
        """PASSED/FAILED for a judged figure, NOT_JUDGED for None."""
        return cls.NOT_JUDGED if passed is None else (cls.PASSED if passed else cls.FAILED)

    @classmethod
    def of_group(cls, verdicts: Iterable[Verdict]) -> Verdict:
        """A group of rows' verdict: FAILED if one failed, NOT_JUDGED if none was judged, else PASSED."""
        vs = set(verdicts)
        return cls.FAILED if cls.FAILED in vs else (cls.NOT_JUDGED if vs <= {cls.NOT_JUDGED} else cls.PASSED)


@dataclass(frozen=True)
class Target:
    """One key figure of an experiment, judged by it.

    Attributes:
        label: what it is (plain text).
        keys: where each value stands in the experiment's JSON, as dotted keys
            (``summary.chosen.max_abs_rel_err_F``; a list index is a number); a range has two.
        limit: the target as text (``≤ 0.0001``, ``all``, ``within [0.998, 1.002]``, ``—``).
        verdict: :class:`Verdict`.
        scale, unit: shown value = value × scale, in unit (e.g. 100, ``%``).
        count: for an "n of m" figure, m (the value is n). digits: significant figures shown.
    """

    label: str
    keys: tuple[str, ...]
    limit: str
    verdict: Verdict
    scale: float = 1.0
    unit: str = ""
    count: int | None = None
    digits: int = 3

    def as_json(self) -> dict[str, Any]:
        """The target as the experiment writes it."""
        return {"label": self.label, "keys": list(self.keys), "limit": self.limit,
                "verdict": self.verdict.value, "scale": self.scale, "unit": self.unit,
                "count": self.count, "digits": self.digits}

    @classmethod
    def from_json(cls, d: Mapping[str, Any]) -> Target:
        """The inverse of :meth:`as_json`."""
        count = None if d.get("count") is None else int(d["count"])
        return cls(label=str(d["label"]), keys=tuple(d["keys"]), limit=str(d["limit"]),
                   verdict=Verdict(d["verdict"]), scale=float(d.get("scale", 1.0)),
                   unit=str(d.get("unit", "")), count=count, digits=int(d.get("digits", 3)))


def target(label: str, keys: str | Sequence[str], limit: str, passed: bool | None, **kw: Any) -> Target:
    """A :class:`Target` whose verdict is ``passed`` (None: not judged)."""
    return Target(label, (keys,) if isinstance(keys, str) else tuple(keys), limit, Verdict.of(passed), **kw)


def number(v: Any) -> float:
    """``float(v)``, NaN for what is not a number (a missing or text value)."""
    try:
        return float(v)
    except (TypeError, ValueError):
        return math.nan


def as_json(targets: Sequence[Target]) -> list[dict[str, Any]]:
    """The targets as the experiment writes them under :data:`HEADLINE_KEY`."""
    return [t.as_json() for t in targets]


__all__ = ["CAPTIONS_KEY", "HEADLINE_KEY", "Target", "Verdict", "as_json", "number", "target"]
