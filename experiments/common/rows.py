"""Typed result rows of the experiments: a :class:`Status` enum and :func:`row_dict`.

An experiment's ``evaluate(case)`` returns one frozen dataclass row. Units convention (as in the
CSV columns): a field's name ends in its SI unit (``_s``, ``_m``, ``_rad``, ``_rad_s``, ``_kg``);
a name without a unit suffix is dimensionless (a ratio, a relative error such as
``period_rel_err``, a count, a flag) or in the named nondimensional units of the theory (e.g.
``omega0_tau``: per unit τ; forces ``Rz_err_max``: units of M·g). An optional field holds None
(or NaN) exactly where the experiment has no value.

The writers (:mod:`legval.experiments.common.provenance`) take dict rows: convert with
:func:`row_dict` at that boundary.
"""

from __future__ import annotations

import dataclasses
import enum
from typing import Any

__all__ = ["Status", "row_dict"]


class Status(enum.StrEnum):
    """Outcome of one experiment run; the value is the exact text written to CSV and JSON."""

    OK = "ok"            # ran and was compared with the theory
    FAILED = "failed"    # could not run (the row's ``error`` says why)
    WALKED = "walked"    # a walk that made all its support changes
    FELL = "fell"        # a walk that fell (or, started outside the region, lifted off)
    ERROR = "error"      # a walk refused or aborted with an error (the row's ``error`` says why)
    DIVERGED = "diverged"  # the simulation diverged (legval friction; the row's ``message`` says how)
    NO_STATIC_START = "no static start"  # no pre-load reached the static start (legval friction)


def row_dict(row: Any) -> dict[str, Any]:
    """The dict the CSV/JSON writers take: every field of the frozen dataclass ``row``, by name,
    in field order, values as they are (shallow: unlike :func:`dataclasses.asdict`, nested
    values such as a ``trace`` of arrays are neither copied nor converted; nothing is dropped)."""
    return {f.name: getattr(row, f.name) for f in dataclasses.fields(row)}
