"""Summary tables are declared by the experiments (legval.experiments.common.tables) as plain data
in their JSON; a declaration is checked where it is made, and the page (legval.experiments.page
.tables) renders what it reads, nothing else."""

from __future__ import annotations

import json
import math

import pytest

from legval.experiments.common.tables import (
    RUNNER_NOTE,
    CellFormat,
    Column,
    SummaryTable,
    as_json,
    col,
    text,
    with_runner,
)
from legval.experiments.page import render, tables
from legval.experiments.page.render import SectionResult, SectionStatus
from legval.theory.errors import InvalidParameterError


def _experiment_tables() -> dict[str, list[SummaryTable]]:
    from legval.experiments.biped import standing, walking
    from legval.experiments.leg import engines, friction, robot

    return {"friction": friction.summary_tables(), "friction-engines": engines.summary_tables(),
            "robot-leg": robot.summary_tables({"path": "a.xml", "foot": "toe"}),
            "standing": standing.summary_tables(),
            "walking": walking.summary_tables()}


@pytest.mark.parametrize(("field", "kw", "says"), [
    ("format", {"format": "percent"}, "format must be one of number, text, yes-no, portrait, degrees"),
    ("digits", {"digits": 0}, "digits must be an integer >= 1; got digits=0"),
    ("digits", {"digits": 2.5}, "digits must be an integer >= 1; got digits=2.5"),
    ("scale", {"scale": math.nan}, "scale must be a finite non-zero number; got scale=nan"),
    ("scale", {"scale": 0.0}, "scale must be a finite non-zero number; got scale=0.0"),
    ("key", {"key": ""}, "key must be a non-empty string; got key=''"),
])
def test_a_bad_column_is_a_typed_error_where_it_is_declared(field, kw, says):
    args = {"header": "F* (N)", "key": "F_star"} | kw
    with pytest.raises(InvalidParameterError, match=says.replace("(", r"\(").replace(")", r"\)")):
        Column(**args)
    with pytest.raises(InvalidParameterError, match=field):  # and where a JSON is read back
        Column.from_json({"header": "F* (N)", "key": "F_star", "format": "number"} | kw)


@pytest.mark.parametrize(("kw", "says"), [
    ({"rows": "walks.json"}, "rows must name a .csv file; got rows='walks.json'"),
    ({"source": ""}, "source must name a .csv file; got source=''"),
    ({"caption": ""}, "caption must be a non-empty string"),
    ({"columns": ()}, "needs at least one Column"),
])
def test_a_bad_table_is_a_typed_error_where_it_is_declared(kw, says):
    args = {"rows": "walks.csv", "caption": "Walks", "columns": (col("j", "j"),)} | kw
    with pytest.raises(InvalidParameterError, match=says):
        SummaryTable(**args)


def test_every_experiments_declarations_survive_their_json():
    # the JSON is the contract between an experiment and the page: what the page reads back is what
    # the experiment declared, every column's format among CellFormat's
    for sid, declared in _experiment_tables().items():
        assert declared, f"{sid} declares its tables"
        back = [SummaryTable.from_json(d) for d in json.loads(json.dumps(as_json(declared)))]
        assert back == declared, sid
        assert all(isinstance(c.format, CellFormat) for t in back for c in t.columns)


def test_the_servo_tables_end_in_the_runner_column_their_caption_explains():
    # the standing and walking experiments add the runner column and say what it is; the others do not
    for sid, declared in _experiment_tables().items():
        for t in declared:
            ends = t.columns[-1] == text("runner", "runner")
            assert ends is (sid in ("standing", "walking")), (sid, t.rows)
            assert t.caption.endswith(RUNNER_NOTE) is ends, (sid, t.rows)
    plain = SummaryTable("x.csv", "X", (col("a", "a"),))
    assert with_runner(plain).caption == "X" + RUNNER_NOTE and len(with_runner(plain).columns) == 2


def test_each_cell_format_shows_its_csv_text():
    # one row, every format: what the page writes in the cell
    row = {"x": "0.0123456", "t": "0.0015", "s": "walked", "y": "True", "n": "False", "p": "g", "d": "2",
           "e": ""}
    cells = [(col("x", "x", digits=3), "0.0123"), (col("t (ms)", "t", 1e3, 3), "1.5"),
             (col("missing", "e"), "—"), (col("absent", "nowhere"), "—"), (text("s", "s"), "walked"),
             (text("y", "y", CellFormat.YES_NO), "✓ yes"), (text("n", "n", CellFormat.YES_NO), "✗ no"),
             (text("p", "p", CellFormat.PORTRAIT), "г"), (text("d", "d", CellFormat.DEGREES), "2°")]
    assert [tables.cell(c, row) for c, _ in cells] == [want for _, want in cells]
    shown = {c.format for c, _ in cells}
    assert shown == set(CellFormat), "every format is shown by the page"


def _section(tmp_path, payload: dict, csvs: dict[str, str]) -> str:
    folder = tmp_path / "demo"
    folder.mkdir()
    for name, body in csvs.items():
        (folder / name).write_text(body)
    (folder / "demo.json").write_text(json.dumps(payload))
    files = sorted([f"demo/{n}" for n in csvs] + ["demo/demo.json"])
    data = {"demo/demo.json": payload}
    r = SectionResult("demo", "Demo", "legval demo", SectionStatus.OK, files=files, data=data)
    return render.section_html(r, tmp_path)


def test_a_grouped_table_shows_its_rows_and_links_and_counts_its_source(tmp_path):
    groups = SummaryTable("by_group.csv", "Groups", (text("group", "g"), col("worst", "w", digits=2)),
                          source="full.csv")
    html = _section(tmp_path, {"tables": as_json([groups])},
                    {"full.csv": "# provenance\ng,w,verdict\na,1,passed\na,3,failed\nb,2,not judged\n",
                     "by_group.csv": "g,w,verdict\na,3,failed\nb,2,not judged\n"})
    # 2 lines (the groups) from the 3 rows of the linked full CSV; the group CSV gets no table of its own
    assert "<figcaption>Groups. 2 lines from 3 CSV rows; 1 marked fail; 1 baseline" in html
    assert "Full table: <a href='demo/full.csv'>full.csv</a>" in html
    assert "<tr class='fail'><td>a</td><td>3</td>" in html and html.count("<table class='summary'>") == 1


def test_a_section_that_declares_no_table_has_its_csvs_linked_without_one(tmp_path):
    html = _section(tmp_path, {"summary": {}}, {"walks.csv": "type,j,verdict\n1,2,passed\n"})
    assert "<table" not in html and "href='demo/walks.csv'" in html
