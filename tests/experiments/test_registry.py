"""An experiment is its module and one registration (legval.experiments.common.registry): a
throwaway experiment registered in a test, and nothing else, is a command in ``legval --help``, a
section of the report, and a judged figure on the page."""

from __future__ import annotations

import json

import pytest

from legval import cli
from legval.experiments.common import registry

THROWAWAY = '''
"""A throwaway experiment: one number, judged against its target by the experiment itself, and a
table of two tries it declares for the page (and a CSV it declares no table for)."""
import json
from pathlib import Path

from legval.experiments.common import tables
from legval.experiments.common.targets import HEADLINE_KEY, as_json, target


def configure(parser):
    parser.add_argument("--full", action="store_true", help="a bigger run (default: the quick one)")


def run_cli(args):
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    summary = {"answer": 42.0}
    targets = [target("the throwaway answer", "summary.answer", "= 42", summary["answer"] == 42.0)]
    (out / "tries.csv").write_text("# provenance: none\\ntry,answer,right,verdict\\n"
                                   "1,41.99999,False,failed\\n2,42.0,True,passed\\n")
    (out / "raw.csv").write_text("try,answer\\n1,41.99999\\n")
    declared = tables.SummaryTable("tries.csv", "The throwaway tries",
                                   (tables.text("try", "try"), tables.col("answer (-)", "answer", digits=3),
                                    tables.text("right", "right", tables.CellFormat.YES_NO)))
    (out / "throwaway.json").write_text(json.dumps({"summary": summary, HEADLINE_KEY: as_json(targets),
                                                    tables.TABLES_KEY: tables.as_json([declared])}))
    return 0
'''


def test_a_throwaway_experiment_through_the_registry_alone(tmp_path, monkeypatch, capsys):
    (tmp_path / "throwaway_exp.py").write_text(THROWAWAY)
    monkeypatch.syspath_prepend(str(tmp_path))
    section = registry.Section("throwaway", "The throwaway experiment", expected_s=1.0, expected_full_s=2.0)
    with registry.registered(("throwaway",), "throwaway_exp", "a throwaway experiment", sections=(section,)):
        with pytest.raises(SystemExit):
            cli.main(["--help"])
        assert "a throwaway experiment" in capsys.readouterr().out
        out = tmp_path / "report"
        assert cli.main(["report", "--only", "throwaway", "--out", str(out), "--jobs", "1", "--quiet",
                         "--no-cache"]) == 0
        results = json.loads((out / "results.json").read_text())
        assert [s["id"] for s in results["sections"]] == ["throwaway"]
        assert results["sections"][0]["status"] == "ok"
        page = (out / "index.html").read_text()
        assert "The throwaway experiment" in page  # its section
        # its figure, traced to where it was read
        assert "the throwaway answer" in page and "throwaway/throwaway.json#summary.answer" in page
        # its declared table: the caption, the cells as declared (3 significant figures, yes/no), the
        # failed try marked; raw.csv, declared by no table, is linked without one
        assert "<figcaption>The throwaway tries. 2 lines from 2 CSV rows; 1 marked fail. Full table: " in page
        assert ("<tr class='fail'><td>1</td><td>42</td><td>✗ no</td><td class='tag'>fail</td></tr>"
                "<tr class=''><td>2</td><td>42</td><td>✓ yes</td><td></td></tr>") in page
        assert page.count("<table class='summary'>") == 1 and "href='throwaway/raw.csv'" in page
    assert ("throwaway",) not in registry.COMMANDS and "throwaway" not in registry.EXPECTED_S


def test_a_command_or_section_is_registered_once():
    with pytest.raises(ValueError, match="registered already"):
        registry.register(("friction",), "legval.experiments.leg.friction", "again")
    with pytest.raises(ValueError, match="'walking' is registered already"):
        registry.register(("walking-again",), "x", "again", sections=(registry.Section("walking", "again"),))
    assert ("walking-again",) not in registry.COMMANDS


@pytest.mark.parametrize("status, line", [("running", "running — the figures appear when it has finished"),
                                          ("failed", "failed: see its section")])
def test_a_judged_section_has_a_headline_line_while_it_runs_and_when_it_failed(tmp_path, status, line):
    """A section registered as judged (its experiment writes headline targets) gets a line in the
    page's headline before its targets exist; one that is not judged gets none."""
    from legval.experiments.page.render import SectionResult, SectionStatus, headline_html

    judged = registry.Section("throwaway", "The throwaway experiment", judged=True)
    plain = registry.Section("throwaway-plain", "A plain section")
    with registry.registered(("throwaway",), "throwaway_exp", "a throwaway experiment", sections=(judged,)), \
            registry.registered(("throwaway-plain",), "throwaway_plain", "a plain one", sections=(plain,)):
        results = [SectionResult(s.sid, s.title, "legval " + s.sid, SectionStatus(status))
                   for s in (judged, plain)]
        html = headline_html(results, "", {})
        assert f"<a href='#throwaway'>throwaway</a></td><td colspan='4' class='{status}'>" in html
        assert line in html
        assert "#throwaway-plain" not in html
    assert "throwaway" not in registry.JUDGED
