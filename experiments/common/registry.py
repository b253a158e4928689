"""The experiments of legval, registered once each: a command (its words, the module that provides
``configure(parser)`` and ``run_cli(args)``, its one-line help) and the report sections it runs
(id, title, the command's options, the measured wall times, the optional extra it needs).

The ``legval`` command line (:mod:`legval.experiments.commands`), the report's sections and their
start order (:mod:`legval.experiments.report`) and the time estimates the help quotes
(:mod:`legval.experiments.common.options`) are all built from these registrations; the page shows
whatever a section wrote (its JSON's ``"headline"`` targets, ``"captions"`` and ``"tables"``
declarations, its CSVs and figures). Adding an experiment is its module and one :func:`register`
call here (or anywhere before the command line is built; :func:`registered` for a test)::

    register(("my-exp",), "mypackage.my_exp", "what it checks",
             sections=(Section("my-exp", "My experiment", expected_s=5.0, expected_full_s=20.0),))

Nothing here imports an experiment module: ``legval --help`` stays fast.
"""

from __future__ import annotations

import contextlib
import importlib
import math
from collections.abc import Callable, Iterator
from dataclasses import dataclass
from typing import Any


@dataclass(frozen=True)
class Section:
    """One section of the report, run by its experiment's command.

    Attributes:
        sid: the section's id (its folder in the report, its anchor on the page).
        title: its heading on the page.
        options: options after the command's words (e.g. ``("--engine", "drake")``).
        expected_s, expected_full_s: its measured wall time (s) on the project's 2-core machine,
            quick and with ``--full`` (the report starts the longest first; the help quotes them).
        extra: (install hint, module whose ``available()`` says it is installed) of an optional
            extra it needs, or None; without it the section is shown as skipped with the hint.
        order: its place on the page (smaller first; registration order breaks ties).
        paper: for a claims ledger, the key of the paper it judges (``common.equations.PAPERS``):
            the page's headline counts its verdicts for that paper.
        judged: its experiment writes key figures as targets (its JSON's ``"headline"``): the page's
            headline shows a line for the section while it runs and when it failed.
    """

    sid: str
    title: str
    options: tuple[str, ...] = ()
    expected_s: float = 10.0
    expected_full_s: float = 10.0
    extra: tuple[str, str] | None = None
    order: float = math.inf
    paper: str | None = None
    judged: bool = False


#: (command words) -> (module, one-line help), in registration order
COMMANDS: dict[tuple[str, ...], tuple[str, str]] = {}
#: the commands that write no files: no ``--out``, ``--json`` or ``--quiet``
NO_OUTPUT: set[tuple[str, ...]] = set()
#: (section id, command words + options, title) in page order
SECTIONS: list[tuple[str, tuple[str, ...], str]] = []
#: section id -> expected wall time (s), quick and ``--full``
EXPECTED_S: dict[str, float] = {}
EXPECTED_FULL_S: dict[str, float] = {}
#: claims section id -> the paper it judges (Section.paper)
CLAIMS: dict[str, str] = {}
#: the sections whose experiments write headline targets (Section.judged), in page order of registration
JUDGED: list[str] = []
#: section id -> (install hint, whether the extra is installed)
NEEDS_EXTRA: dict[str, tuple[str, Callable[[], Any]]] = {}
_ORDER: dict[str, float] = {}


def _available(module: str) -> Callable[[], Any]:
    return lambda: importlib.import_module(module).available()


def register(words: tuple[str, ...], module: str, help: str, *, sections: tuple[Section, ...] = (),
             writes_files: bool = True) -> None:
    """Register an experiment's command and its report sections.

    Raises:
        ValueError: the words or a section id are registered already (a programming error).
    """
    if words in COMMANDS:
        raise ValueError(f"the command {' '.join(words)!r} is registered already")
    for s in sections:
        if s.sid in _ORDER:
            raise ValueError(f"the report section {s.sid!r} is registered already")
    COMMANDS[words] = (module, help)
    if not writes_files:
        NO_OUTPUT.add(words)
    for s in sections:
        _ORDER[s.sid] = s.order
        SECTIONS.append((s.sid, (*words, *s.options), s.title))
        SECTIONS.sort(key=lambda e: _ORDER[e[0]])  # stable: registration order breaks ties
        EXPECTED_S[s.sid], EXPECTED_FULL_S[s.sid] = s.expected_s, s.expected_full_s
        if s.extra is not None:
            NEEDS_EXTRA[s.sid] = (s.extra[0], _available(s.extra[1]))
        if s.paper is not None:
            CLAIMS[s.sid] = s.paper
        if s.judged:
            JUDGED.append(s.sid)


def unregister(words: tuple[str, ...]) -> None:
    """Remove a registered command and its sections."""
    COMMANDS.pop(words, None)
    NO_OUTPUT.discard(words)
    for sid in [sid for sid, argv, _ in SECTIONS if argv[:len(words)] == words]:
        SECTIONS[:] = [e for e in SECTIONS if e[0] != sid]
        JUDGED[:] = [j for j in JUDGED if j != sid]
        for table in (EXPECTED_S, EXPECTED_FULL_S, NEEDS_EXTRA, CLAIMS, _ORDER):
            table.pop(sid, None)


@contextlib.contextmanager
def registered(words: tuple[str, ...], module: str, help: str, **kw: Any) -> Iterator[None]:
    """:func:`register` for the block, :func:`unregister` after (a test's throwaway experiment)."""
    register(words, module, help, **kw)
    try:
        yield
    finally:
        unregister(words)


# --------------------------------------------------------------------------------------------
# legval's experiments (times: the quick report's sections and --full, measured from a fresh clone
# on the project's 2-core machine on 2026-12-24, docs/performance.md "Measured times")
# --------------------------------------------------------------------------------------------

register(("report",), "legval.experiments.report",
         "run every experiment (quick defaults) and write report/")
register(("figures", "static"), "legval.experiments.leg.figures",
         "reproduce Figs. 2-6 of Bolotnik & Kumakshev (F*(x) atlas)",
         sections=(Section("static-figures", "Bolotnik & Kumakshev — the atlas of F*(x) (Figs. 2–6)",
                           expected_s=10.0, expected_full_s=9.0, order=1),))
register(("figures", "standing"), "legval.experiments.biped.figures",
         "reproduce Figs. 2-7 of Beletsky & Golubitskaya (portraits)",
         sections=(Section("standing-figures", "Beletsky & Golubitskaya — portraits and regions (Figs. 2–7)",
                           expected_s=6.0, expected_full_s=19.0, order=5),))
register(("claims", "static"), "legval.experiments.leg.claims",
         "ledger of the stated results of Bolotnik & Kumakshev",
         sections=(Section("static-claims", "Bolotnik & Kumakshev — claims ledger",
                           expected_s=20.0, expected_full_s=12.0, order=2, paper="bolotnik-kumakshev"),))
register(("claims", "standing"), "legval.experiments.biped.claims",
         "ledger of the stated results of Beletsky & Golubitskaya",
         sections=(Section("standing-claims", "Beletsky & Golubitskaya — claims ledger",
                           expected_s=12.0, expected_full_s=12.0, order=6,
                           paper="beletsky-golubitskaya"),))
register(("friction",), "legval.experiments.leg.friction",
         "two-link leg in MuJoCo vs the analytic optimum F*",
         sections=(Section("friction", "Two-link leg in MuJoCo vs the analytic optimum",
                           expected_s=25.0, expected_full_s=105.0, order=3, judged=True),
                   Section("friction-engines",
                           "Two-link leg: stick/slip at F* in two engines, MuJoCo and Drake",
                           options=("--engine", "drake"), expected_s=30.0, expected_full_s=160.0,
                           extra=("pip install 'legval[drake]'", "legval.sim.drake"), order=4)))
register(("standing",), "legval.experiments.biped.standing",
         "biped on one leg in MuJoCo vs theory (R_z, lift-off)",
         sections=(Section("standing", "Biped on one leg in MuJoCo: balance, R_z, lift-off",
                           expected_s=70.0, expected_full_s=111.0, order=7, judged=True),))
register(("walking",), "legval.experiments.biped.walking",
         "walking in place in MuJoCo vs the glued portrait",
         sections=(Section("walking", "Walking in place in MuJoCo",
                           expected_s=40.0, expected_full_s=43.0, order=8, judged=True),))
register(("spatial",), "legval.experiments.biped.spatial",
         "the point-mass biped walking along NX in 3-D vs walking in place (j = 1)",
         sections=(Section("spatial",
                           "Spatial walk along NX in MuJoCo (j = 1): lateral motion vs walking in place",
                           expected_s=60.0, expected_full_s=94.0, order=9, judged=True),))
register(("bench",), "legval.experiments.bench.cli",
         "speed benchmarks, each with its baseline")
register(("atlas", "static"), "legval.experiments.leg.atlas",
         "sweep the F*(x) atlas over leg parameters (resumable)")
register(("atlas", "standing"), "legval.experiments.biped.atlas",
         "sweep portraits, lift-off and periods over (j, delta, h) (resumable)")
register(("robot-leg",), "legval.experiments.leg.robot",
         "a robot's own MJCF leg: its exact static traction limit, checked in MuJoCo",
         sections=(Section("robot-leg",
                           "A robot's own MJCF leg: legval's quadruped, its traction limit in MuJoCo",
                           expected_s=15.0, expected_full_s=15.0, order=10, judged=True),))
register(("design", "leg"), "legval.experiments.leg.design",
         "choose gamma, l2 and the stance maximizing min F*")
register(("view",), "legval.experiments.view",
         "MuJoCo's interactive viewer on a system with its analytic controller", writes_files=False)


__all__ = ["CLAIMS", "COMMANDS", "EXPECTED_FULL_S", "EXPECTED_S", "NEEDS_EXTRA", "NO_OUTPUT", "SECTIONS",
           "Section", "register", "registered", "unregister"]
