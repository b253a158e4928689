"""``legval report``'s section cache: a section is reused while its key (options, sources it can import,
package versions, contact settings) is unchanged, and recomputed — alone — when any part changes.

The sections here are tiny fake commands in a temporary package (registered for the test), so the
test runs in seconds; the code path (planning, keying, running in worker processes, storing,
reusing, rendering) is the report's own.
"""

from __future__ import annotations

import json
import sys
from pathlib import Path

import pytest

from legval.experiments import commands as cli
from legval.experiments import report
from legval.experiments.common import cache

#: a fake section command: counts its runs in a file next to the package and writes one JSON
#: result from a helper module (the code the test edits)
_SECTION = '''
import argparse, json
from pathlib import Path
from fakesections.helper import value


def configure(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--full", action="store_true")


def run_cli(args: argparse.Namespace) -> int:
    runs = Path(__file__).with_name(f"runs-{args.out.split('/')[-1]}.txt")
    runs.write_text(str(int(runs.read_text()) + 1 if runs.exists() else 1))
    Path(args.out).mkdir(parents=True, exist_ok=True)
    (Path(args.out) / "result.json").write_text(json.dumps({"value": value(), "full": args.full}))
    print("fake section ran")
    return 0
'''


@pytest.fixture
def fake_sections(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> Path:
    """Two fake sections, ``one`` (module fakesections.one) and ``two`` (fakesections.two), both
    importing fakesections.helper; ``two`` also imports fakesections.only_two."""
    pkg = tmp_path / "src" / "fakesections"
    pkg.mkdir(parents=True)
    (pkg / "__init__.py").write_text("")
    (pkg / "helper.py").write_text("def value():\n    return 1\n")
    (pkg / "only_two.py").write_text("X = 2\n")
    (pkg / "one.py").write_text(_SECTION)
    (pkg / "two.py").write_text(_SECTION + "\nfrom fakesections import only_two  # noqa: E402,F401\n")
    monkeypatch.syspath_prepend(str(tmp_path / "src"))
    monkeypatch.setitem(cli.COMMANDS, ("fake-one",), ("fakesections.one", "fake section one"))
    monkeypatch.setitem(cli.COMMANDS, ("fake-two",), ("fakesections.two", "fake section two"))
    monkeypatch.setattr(report, "SECTIONS", (("one", ("fake-one",), "Fake one"),
                                             ("two", ("fake-two",), "Fake two")))
    return pkg


def _runs(pkg: Path) -> dict[str, int]:
    return {s: int((pkg / f"runs-{s}.txt").read_text()) if (pkg / f"runs-{s}.txt").exists() else 0
            for s in ("one", "two")}


def _report(out: Path, *extra: str, jobs: int = 1) -> dict:
    """``legval report`` on the fake sections, as a fresh process would see their sources."""
    for name in [m for m in sys.modules if m.split(".")[0] == "fakesections"]:
        del sys.modules[name]
    assert cli.main(["report", "--out", str(out), "--quiet", "--jobs", str(jobs), *extra]) == 0
    return {s["id"]: s for s in json.loads((out / "results.json").read_text())["sections"]}


def test_an_option_a_section_does_not_take_is_a_note_not_an_error(fake_sections: Path,
                                                                  tmp_path: Path) -> None:
    """``report --full`` with a section whose command has no --full: it runs at its one size, and
    the page and results.json say so as a note, kept when the section is reused."""
    one = _SECTION.replace('parser.add_argument("--full", action="store_true")', "pass")
    (fake_sections / "one.py").write_text(one.replace('"full": args.full', '"full": None'))
    out = tmp_path / "report"
    for rerun in (False, True):
        res = _report(out, "--full")
        assert res["one"]["status"] == "ok" and res["one"]["reused"] is rerun
        assert res["one"]["error"] == "" and "takes no --full" in res["one"]["note"], res["one"]
        assert res["two"]["note"] == "" and res["two"]["error"] == "", "two takes --full"
        page = (out / "index.html").read_text()
        assert "<p class='note'>This section has one size: its command takes no --full" in page
        assert "class='error'" not in page
    assert report.unknown_options_note(["--video", "x"]) == \
        "Its command does not take --video x, so it ran without them."


@pytest.mark.parametrize("jobs", [1, 2])
def test_unchanged_rerun_reuses_and_a_change_recomputes_only_the_affected_section(
        fake_sections: Path, tmp_path: Path, jobs: int) -> None:
    out = tmp_path / "report"
    first = _report(out, jobs=jobs)
    assert _runs(fake_sections) == {"one": 1, "two": 1}
    assert not first["one"]["reused"] and first["one"]["cache"] == "not computed before"

    again = _report(out, jobs=jobs)
    assert _runs(fake_sections) == {"one": 1, "two": 1}, "an unchanged rerun must not run the sections"
    assert again["one"]["reused"] and again["two"]["reused"]
    assert again["one"]["computed_at"] == first["one"]["computed_at"]
    page = (out / "index.html").read_text()
    assert page.count(f"reused, computed at {first['one']['computed_at']}") >= 1
    assert again["one"]["files"] == ["one/result.json"], "a reused section still lists its files"

    # the code of section two alone changes: only two is recomputed
    (fake_sections / "only_two.py").write_text("X = 3\n")
    third = _report(out, jobs=jobs)
    assert _runs(fake_sections) == {"one": 1, "two": 2}
    assert third["one"]["reused"] and not third["two"]["reused"]
    assert third["two"]["cache"] == "changed: sources:fakesections.only_two"

    # code both import: both recomputed
    (fake_sections / "helper.py").write_text("def value():\n    return 2\n")
    _report(out, jobs=jobs)
    assert _runs(fake_sections) == {"one": 2, "two": 3}
    assert json.loads((out / "one" / "result.json").read_text())["value"] == 2

    # --no-cache forces a fresh run
    _report(out, "--no-cache", jobs=jobs)
    assert _runs(fake_sections) == {"one": 3, "two": 4}


def test_a_parameter_or_a_mujoco_version_change_recomputes(fake_sections: Path, tmp_path: Path,
                                                           monkeypatch: pytest.MonkeyPatch) -> None:
    out = tmp_path / "report"
    _report(out, "--only", "one")
    _report(out, "--only", "one", "--full")          # a parameter: --full
    assert _runs(fake_sections)["one"] == 2
    assert json.loads((out / "one" / "result.json").read_text())["full"] is True
    _report(out, "--only", "one", "--full")
    assert _runs(fake_sections)["one"] == 2, "same parameters: reused"

    real = cache.versions
    monkeypatch.setattr(cache, "versions", lambda: {**real(), "mujoco": "999.0.0"})
    sections = _report(out, "--only", "one", "--full")
    assert _runs(fake_sections)["one"] == 3
    assert sections["one"]["cache"] == "changed: versions"


def test_a_missing_or_edited_output_recomputes(fake_sections: Path, tmp_path: Path) -> None:
    out = tmp_path / "report"
    _report(out, "--only", "one")
    (out / "one" / "result.json").write_text("{}")
    sections = _report(out, "--only", "one")
    assert _runs(fake_sections)["one"] == 2
    assert sections["one"]["cache"] == "output one/result.json missing or modified"


def test_the_key_holds_what_can_change_the_results(fake_sections: Path) -> None:
    argv = ["fake-one", "--out", "/a/report/one", "--quiet", "--video", "/a/report/one/v.mp4"]
    key = cache.section_key(argv, ["legval.experiments.commands", "fakesections.one"])
    assert key["argv"] == ["fake-one", "--video", "v.mp4"], "folder and --quiet do not change results"
    assert {"legval.experiments.commands", "legval.theory.errors", "fakesections.one",
            "fakesections.helper"} <= set(key["sources"])
    assert "fakesections.only_two" not in key["sources"]
    assert {"mujoco", "numpy", "scipy", "matplotlib"} <= set(key["versions"])
    assert key["contact"]["chosen"]["timestep"] > 0 and key["package"]
    # a section's own module and what it imports lazily, inside functions, are in its closure
    closure = cache.import_closure("legval.experiments.biped.standing")
    assert {"legval.sim.biped", "legval.experiments.biped.video", "legval.models.biped"} <= set(closure)
    assert "legval.experiments.leg.friction" not in closure
    assert "legval.models/biped.xml" in cache.source_digests(["legval.models.biped"])


def test_an_edited_import_changes_the_closure_in_the_same_process(fake_sections: Path) -> None:
    """The closure parses each source text once per process: an edit that adds an import (the
    report process keys its sections once per run, a test process many times) must still reach
    the closure."""
    for name in [m for m in sys.modules if m.split(".")[0] == "fakesections"]:
        del sys.modules[name]  # an earlier test's package of that name lies in another folder
    packages = ("legval", "fakesections")
    before = cache.import_closure("fakesections.one", packages)
    assert "fakesections.helper" in before and "fakesections.only_two" not in before
    (fake_sections / "one.py").write_text(_SECTION + "\nfrom fakesections import only_two  # noqa\n")
    assert "fakesections.only_two" in cache.import_closure("fakesections.one", packages)
    (fake_sections / "one.py").write_text(_SECTION)
    assert cache.import_closure("fakesections.one", packages) == before


def test_cache_changed_parts_names_the_modules() -> None:
    old = {"argv": ["a"], "sources": {"m.x": "1", "m.y": "2"}, "versions": {"mujoco": "1"}}
    new = {"argv": ["a"], "sources": {"m.x": "1", "m.y": "3", "m.z": "4"}, "versions": {"mujoco": "2"}}
    assert cache.changed_parts(old, new) == ["sources:m.y", "sources:m.z", "versions"]
    assert cache.changed_parts(old, old) == []
