"""``--json`` prints JSON only on stdout, for every command: progress bars and logs go to stderr.

Each command runs in this process with its smallest options (progress bars on, i.e. without
``--quiet``, since they are what used to leak onto stdout), and its whole stdout must parse with
``json.loads``. The commands whose smallest run still takes tens of seconds are marked slow.
"""

from __future__ import annotations

import dataclasses
import json

import pytest

from legval.experiments import commands as cli

#: command words -> (extra arguments, patch(monkeypatch) making the run small, or None)


def _small_standing(mp):
    from legval.experiments.biped import standing as exp

    lift = exp.liftoff_cases(False)[:1]   # one 24 ms lift-off run, one oscillation of 1.6 periods
    osc = [dataclasses.replace(c, duration=1.6 * c.duration / 5.05) for c in exp.oscillation_cases(False)[:1]]
    mp.setattr(exp, "oscillation_cases", lambda full: osc)
    mp.setattr(exp, "liftoff_cases", lambda full: lift)
    mp.setattr(exp, "slip_cases", lambda full: [])
    mp.setattr(exp, "legmass_cases", lambda full: [])


def _small_walking(mp):
    from legval.experiments.biped import walking as exp

    one = [dataclasses.replace(c, n_steps=2) for c in exp.cases(False)[:1]]  # one walk, 2 switches
    mp.setattr(exp, "cases", lambda full: one)


def _small_spatial(mp):
    from legval.experiments.biped import spatial as exp

    one = [dataclasses.replace(c, n_steps=2) for c in exp.cases(False)[:1]]  # one walk in place, 2 switches
    mp.setattr(exp, "cases", lambda full: one)


CASES = {
    "report": (["--only", "static-figures"], None),
    "figures static": (["--quick", "--figures", "2"], None),
    "figures standing": ([], None),
    "claims static": ([], None),
    "claims standing": ([], None),
    "friction": (["--curves", r"heavy delta=\+0.3 g=\+1", "--points", "2", "--threshold-points", "1",
                  "--no-default"], None),
    "standing": (["--jobs", "1"], _small_standing),
    "walking": (["--jobs", "1"], _small_walking),
    "spatial": (["--jobs", "1"], _small_spatial),
    "bench": (["--only", "static-lp", "--points", "2000", "--baseline-points", "20", "--repeat", "1"], None),
    "atlas static": (["--points", "5", "--sim", "0", "--pool", "thread"], None),
    "atlas standing": (["--pool", "thread", "--max-chunks", "1"], None),
    "design leg": (["--n-l2", "3", "--n-M2", "2", "--step", "0.08", "--sim-points", "0"], None),
    "robot-leg": (["--points", "5", "--sim-points", "1"], None),
}
SLOW = {"report", "figures standing", "claims static", "claims standing", "walking", "spatial"}


def test_every_command_is_covered():
    assert {" ".join(w) for w in cli.COMMANDS} - set(CASES) == {"view"}, \
        "a command without a --json case (view is interactive: tested below)"


@pytest.mark.parametrize("words", [pytest.param(w, marks=pytest.mark.slow) if w in SLOW else w
                                   for w in CASES])
def test_json_stdout_parses(words, tmp_path, capsys, monkeypatch):
    extra, patch = CASES[words]
    if patch is not None:
        patch(monkeypatch)
    rc = cli.main([*words.split(), "--json", "--out", str(tmp_path), *extra])
    out = capsys.readouterr().out
    assert rc == 0, f"legval {words} exited {rc}"
    try:
        payload = json.loads(out)
    except json.JSONDecodeError as exc:
        pytest.fail(f"stdout of legval {words} --json is not JSON ({exc}): {out[:300]!r}")
    assert isinstance(payload, dict | list) and payload, f"legval {words} --json printed an empty value"


def test_view_writes_nothing_and_takes_no_output_options(tmp_path, capsys):
    # the viewer writes no file and prints no summary: --out and --json would be options that do
    # nothing, so it refuses them as a usage error
    with pytest.raises(SystemExit) as exc:
        cli.main(["view", "leg", "--json", "--out", str(tmp_path)])
    captured = capsys.readouterr()
    assert exc.value.code == 2 and captured.out == "" and "unrecognized arguments" in captured.err
