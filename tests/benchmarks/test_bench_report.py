"""Report benchmarks: what they time is the report, its numbers unchanged (never their speed).

Run on one cheap section (``points`` below 1000): three report runs in subprocesses, ~30 s.
"""

import json

from legval.experiments import commands as cli
from legval.experiments.bench.cli import run
from legval.experiments.bench.core import BenchConfig
from legval.experiments.bench.report import SMALL_SECTIONS, compare_reports


def test_report_benchmarks_compare_the_same_numbers_and_reuse_every_section(tmp_path, capsys):
    config = BenchConfig(points=10, baseline_points=1, repeat=1, progress=False)
    concurrent, cached = run(config, ["report-concurrent", "report-cache"])
    assert concurrent.details["exit_code"] == 0 and concurrent.details["sections"] == list(SMALL_SECTIONS)
    # the concurrent and the one-after-another runs compute the same numbers: every CSV cell and JSON
    # value of the section's files compared, none may differ (the sections are deterministic)
    assert concurrent.max_rel_diff == 0.0, concurrent.details["worst"]
    assert concurrent.details["only_in_one"] == []
    assert concurrent.details["ratio"] == concurrent.candidate_s / concurrent.baseline_s
    assert cached.details["reused"] == list(SMALL_SECTIONS), "an unchanged rerun reuses every section"
    assert cached.max_rel_diff == 0.0 and cached.details["ratio"] > 0


def test_compare_reports_finds_a_changed_cell(tmp_path):
    for name, value in (("a", "1.5"), ("b", "1.5000001")):
        (tmp_path / name / "sec").mkdir(parents=True)
        (tmp_path / name / "sec" / "t.csv").write_text(f"# provenance: x\nq,v\nfoo,{value}\n")
        (tmp_path / name / "sec" / "r.json").write_text(json.dumps({"v": [1, 2], "provenance": {"t": name}}))
    cmp = compare_reports(tmp_path / "a", tmp_path / "b")
    assert cmp["files"] == 2 and cmp["values"] == 4
    assert abs(cmp["max_rel_diff"] - 0.1 / 1.5000001 * 1e-6) < 1e-12
    assert cmp["worst"][0][:2] == ("sec/t.csv", "row 0 v")


def test_bench_json_carries_the_ratio(monkeypatch, tmp_path, capsys):
    from legval.experiments.bench import core

    def fake(config):
        return core.BenchResult("report-cache", "d", "c", "b", 1, 1, 1.0, 4.0, False, 4.0, 0.0,
                                {"ratio": 0.25})

    monkeypatch.setitem(core.BENCHMARKS, "report-cache", core.Benchmark("report-cache", "d", fake))
    assert cli.main(["bench", "--only", "report-cache", "--out", str(tmp_path), "--json", "--quiet"]) == 0
    payload = json.loads(capsys.readouterr().out)
    assert payload["benchmarks"][0]["details"]["ratio"] == 0.25
    assert payload["benchmarks"][0]["speedup"] == 4.0
