"""Verdicts are decided once, by the experiment: its :class:`Target` list travels in its JSON and the
page displays it as it is (no threshold on the page)."""

from __future__ import annotations

import json

from legval.experiments.common.targets import HEADLINE_KEY, Target, Verdict, as_json, target
from legval.experiments.page import headline


def test_a_target_survives_its_json():
    t = target("worst |F/F* − 1|", "summary.chosen.err", "≤ 0.0001", False, scale=100.0, unit="%", count=None)
    back = Target.from_json(json.loads(json.dumps(t.as_json())))
    assert back == t and back.verdict is Verdict.FAILED


def test_the_page_shows_what_a_throwaway_experiment_decided():
    # an experiment the page never heard of: its figures appear, values read at its keys, verdicts as written
    data = {"novel": {"novel/novel.json": {
        "summary": {"err": 0.25, "range": [0.5, 2.0], "held": 3},
        HEADLINE_KEY: as_json([target("err", "summary.err", "≤ 0.1", False),
                               target("range", ("summary.range.0", "summary.range.1"), "within [0, 3]", True),
                               target("held", "summary.held", "—", None, count=4)])}}}
    figs = headline.figures(data)
    assert [f.label for f in figs] == ["err", "range", "held"]
    assert [f.passed for f in figs] == [False, True, None]  # the experiment's verdicts, not re-judged
    assert figs[0].values == (0.25,) and figs[1].values == (0.5, 2.0) and figs[2].count == 4
    assert figs[1].sources == ("novel/novel.json#summary.range.0", "novel/novel.json#summary.range.1")


def test_friction_judges_its_own_figures():
    from legval.experiments.leg.friction import TARGETS
    from legval.experiments.leg.friction import headline as friction_headline

    e = {"cases": 4, "stuck_at_optimum": 4, "max_abs_rel_err_F": 2 * TARGETS["rel_err_F"],
         "min_lam_stick": 0.9995, "max_lam_slip": 1.0005, "edge_margin": 1e-10}
    got = {t.label.split(" (")[0]: t.verdict for t in friction_headline({"chosen": e})}
    assert got["worst |F/F* − 1|"] is Verdict.FAILED  # twice the target: failed
    assert got["feet held at the optimum F*"] is Verdict.PASSED
    assert got["stick/slip threshold λ"] is Verdict.PASSED


def test_a_table_mark_is_the_verdict_its_csv_row_holds():
    # the page's tables mark what the experiment's verdict column says (no threshold on the page)
    from legval.experiments.common.tables import SummaryTable, col, text
    from legval.experiments.page import tables

    walks = [["type", "status", "period_rel_err", "verdict"], ["1", "walked", "0.1", "passed"],
             ["2", "walked", "0.0", "failed"], ["3", "fell", "nan", "not judged"], ["4", "fell", "1", ""]]
    table = SummaryTable("walks.csv", "walks", (text("type", "type"), col("ΔT/T", "period_rel_err")))
    shown = tables.summarize(table, walks)
    assert shown.marks == ("", "fail", "baseline", "")  # a row without a verdict is shown unmarked
    assert shown.rows == (("1", "0.1"), ("2", "0"), ("3", "—"), ("4", "1"))


def test_a_group_fails_when_one_of_its_rows_failed():
    # the group rule of the experiments' grouped tables (friction's per curve and contact setting)
    P, F, N = Verdict.PASSED, Verdict.FAILED, Verdict.NOT_JUDGED
    assert Verdict.of_group([P, F, N]) is F and Verdict.of_group([F]) is F
    assert Verdict.of_group([N, N]) is N, "no row judged: a baseline"
    assert Verdict.of_group([P, N]) is P and Verdict.of_group([P]) is P
