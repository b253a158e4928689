"""Every parameter of the public surface (``legval``'s names, the public methods of its classes,
the functions and classes of ``legval.envs``) is documented in its docstring's Args/Attributes,
and every real-valued one states its unit in parentheses — ``(m)``, ``(N·m)``, ``(rad/s)``, … or
``(dimensionless)`` — so that a reader of ``help()`` never guesses between metres and millimetres
or radians and degrees. Counts (int), flags (bool), names (str) and objects need no unit.
"""

from __future__ import annotations

import inspect
import re
from collections.abc import Callable, Iterator

import pytest

import legval

#: the units the docstrings use; one of them stands inside a parenthesis of the parameter's entry
UNITS = ("m", "kg", "s", "N", "N·m", "rad", "rad/s", "m/s", "m/s²", "kg·m²", "dimensionless")
_UNIT = re.compile(r"\((?:[^()]*?[\s,;(])?(?:" + "|".join(re.escape(u) for u in UNITS)
                   + r")(?=[\s,;)])[^()]*\)")
_SECTION = re.compile(r"^(Args|Attributes)\b[^:]*:$")
_OTHER_SECTION = re.compile(r"^[A-Z][\w ]*:$")


def entries(doc: str, names: set[str]) -> dict[str, str]:
    """{parameter: its text} from the Args/Attributes sections of a Google-style docstring. An entry
    starts with ``name:`` or ``a, b:`` (names of the signature only) at the section's indent or after
    a sentence's full stop on any line; it runs to the next entry or section."""
    found: dict[str, str] = {}
    current: list[str] = []
    inside = False
    start = re.compile(r"(?:^|(?<=\. ))((?:\w+)(?:, \w+)*): ")
    for line in doc.splitlines():
        s = line.strip()
        if _SECTION.match(s):
            inside, current = True, []
            continue
        if inside and _OTHER_SECTION.match(s):
            inside = False
        if not inside or not s:
            continue
        pos = 0
        for m in start.finditer(s):
            group = m.group(1).split(", ")
            if not set(group) <= names:
                continue
            for n in current:
                found[n] += " " + s[pos:m.start()]
            current, pos = group, m.end()
            for n in current:
                found.setdefault(n, "")
        for n in current:
            found[n] += " " + s[pos:]
    return found


def _real(annotation: object) -> bool:
    a = str(annotation)
    return any(t in a for t in ("float", "ArrayLike", "ndarray")) and "bool" not in a


def _surface() -> Iterator[tuple[str, Callable]]:
    for name in legval.__all__:
        obj = getattr(legval, name)
        if inspect.isclass(obj) and issubclass(obj, BaseException):
            continue  # errors take a message
        if inspect.isclass(obj):
            yield name, obj
            for mname, member in inspect.getmembers(obj):
                if not mname.startswith("_") and (inspect.isfunction(member) or inspect.ismethod(member)):
                    yield f"{name}.{mname}", member
        elif inspect.isfunction(obj):
            yield name, obj
        elif inspect.ismodule(obj):
            for mname, member in inspect.getmembers(obj):
                if (not mname.startswith("_") and (inspect.isfunction(member) or inspect.isclass(member))
                        and member.__module__ == obj.__name__):
                    yield f"{name}.{mname}", member


SURFACE = dict(_surface())


def _parameters(fn: Callable) -> list[inspect.Parameter]:
    return [p for p in inspect.signature(fn).parameters.values()
            if p.name not in ("self", "cls") and p.kind not in (p.VAR_POSITIONAL, p.VAR_KEYWORD)]


def test_the_parser_reads_grouped_and_inline_entries():
    doc = ("Title.\n\nArgs:\n    p: the leg. x: foot position (m). gamma: knee bend,\n        +1 or −1.\n"
           "    a, b: lengths (m).\n\nReturns:\n    c: not a parameter (kg).\n")
    got = entries(doc, {"p", "x", "gamma", "a", "b", "c"})
    assert got.keys() == {"p", "x", "gamma", "a", "b"}
    assert _UNIT.search(got["x"]) and _UNIT.search(got["a"]) and not _UNIT.search(got["gamma"])
    assert not _UNIT.search("(mass)") and _UNIT.search("(N·m, MJCF sign)") and _UNIT.search("(s), > 0")


@pytest.mark.parametrize("name", sorted(SURFACE))
def test_every_public_parameter_is_documented_with_its_unit(name):
    fn = SURFACE[name]
    params = _parameters(fn)
    doc = inspect.getdoc(fn) or ""
    found = entries(doc, {p.name for p in params})
    missing = [p.name for p in params if p.name not in found]
    no_unit = [p.name for p in params
               if p.name in found and _real(p.annotation) and not _UNIT.search(found[p.name])]
    assert not missing and not no_unit, f"{name}: undocumented {missing}, real without a unit {no_unit}"
