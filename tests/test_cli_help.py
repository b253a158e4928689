"""Every ``legval ... --help`` tells the truth: each option's stated default is the value its parser
really gives (with and without the size switch), counts are refused at the boundary as one usage
line, ``--jobs`` is the one worker-count name, ``legval --version`` prints the installed version,
and the exit codes of an interrupted, terminated or piped run are the documented ones."""

from __future__ import annotations

import argparse
import os
import re
import signal
import subprocess
import sys
import time
from importlib import metadata
from pathlib import Path

import pytest

from legval.experiments import commands as cli
from legval.experiments.common.options import EXPECTED_FULL_S, EXPECTED_S, Preset, _Full, expected

#: positional words a command needs besides its own (``view`` asks for a system)
EXTRA = {("view",): ["leg"]}
COMMANDS = list(cli.COMMANDS)


def _sub(words: tuple[str, ...]) -> argparse.ArgumentParser:
    argv = [*words, *EXTRA.get(words, [])]
    parser = cli.build_parser(argv)
    for word in words:
        sub_action = next(a for a in parser._actions if isinstance(a, argparse._SubParsersAction))
        parser = sub_action.choices[word]
    return parser


def _parse(words: tuple[str, ...], *extra: str) -> argparse.Namespace:
    from legval.experiments.common.options import settle

    argv = [*words, *EXTRA.get(words, []), *extra]
    return settle(cli.build_parser(argv).parse_args(argv))


def _help(parser: argparse.ArgumentParser, action: argparse.Action) -> str:
    return " ".join(parser._get_formatter()._expand_help(action).split())


def _shown(value: object) -> str:
    if isinstance(value, (list, tuple)):
        return " ".join(str(v) for v in value)
    return str(value)


def _options(parser: argparse.ArgumentParser) -> list[argparse.Action]:
    return [a for a in parser._actions if a.option_strings and a.help is not argparse.SUPPRESS
            and not isinstance(a, (argparse._HelpAction, argparse._VersionAction))]


@pytest.mark.parametrize("words", COMMANDS, ids=[" ".join(w) for w in COMMANDS])
def test_every_option_states_the_default_its_parser_uses(words):
    parser = _sub(words)
    plain = _parse(words)
    switch = next((a for a in parser._actions if isinstance(a, _Full)), None)
    sized = _parse(words, switch.option_strings[0]) if switch else None
    checked = 0
    for action in _options(parser):
        if action.nargs == 0:  # a switch: off unless given, nothing to state
            continue
        text = _help(parser, action)
        m = re.search(r"(?:\(|; )default: ([^;,)]+?)(?:; with (--\w+): ([^)]+?))?[,)]", text)
        assert m, f"{' '.join(words)} {action.option_strings[0]}: no '(default: ...)' in its help: {text!r}"
        value = getattr(plain, action.dest)
        if value is None:  # the default is described in words, never printed as None
            assert m.group(1).strip() not in ("None", ""), text
        elif value == list(action.choices or ()) and m.group(1) == "all":
            pass
        else:
            assert m.group(1).strip() == _shown(value), (words, action.dest, text, value)
            checked += 1
        if m.group(3) is not None:  # a preset size: the switch's value is the one stated
            assert switch is not None and m.group(2) == switch.option_strings[0], text
            assert _shown(getattr(sized, action.dest)) == m.group(3).strip(), (words, action.dest, text)
        elif switch is not None and type(action.default) is Preset:
            raise AssertionError(f"{action.dest} follows {switch.option_strings[0]}; its help omits it")
    assert checked >= 1, "every command has at least --out with a stated value"


def test_report_out_default_is_the_folder_it_writes():
    # the report's folder is set after the common options: help must read it from the parser
    assert _parse(("report",)).out == "report"
    text = _help(_sub(("report",)), next(a for a in _sub(("report",))._actions if a.dest == "out"))
    assert "(default: report)" in text, text


@pytest.mark.parametrize("words, option, value", [
    (("atlas", "static"), "--points", "7"), (("friction",), "--threshold-points", "0"),
    (("atlas", "standing"), "--chunk-size", "1"), (("figures", "static"), "--points", "50"),
    (("bench",), "--points", "20")])
def test_a_given_size_wins_over_the_switch_in_either_order(words, option, value):
    parser = _sub(words)
    switch = next(a for a in parser._actions if isinstance(a, _Full)).option_strings[0]
    for extra in ([option, value, switch], [switch, option, value]):
        assert getattr(_parse(words, *extra), parser._option_string_actions[option].dest) == int(value), extra


def test_time_estimates_are_the_measured_expected_times():
    for section in ("friction", "standing", "walking", "spatial"):
        words = (section,)
        text = _help(_sub(words), _sub(words)._option_string_actions["--full"])
        assert expected(section) in text, text
        assert "~" not in text and "7 min" not in text, text
    # the report's sum: within the rounding of "about N min" (half a minute) of the tables
    text = _help(_sub(("report",)), _sub(("report",))._option_string_actions["--full"])
    minutes = [int(v) for v in re.findall(r"about (\d+) min", text)]
    assert len(minutes) == 2 and abs(minutes[0] * 60 - sum(EXPECTED_FULL_S.values())) <= 45, text
    assert abs(minutes[1] * 60 - sum(EXPECTED_S.values())) <= 45, text


def test_one_worker_count_name_across_commands():
    for words in COMMANDS:
        names = set(_sub(words)._option_string_actions)
        assert not names & {"--workers", "--threads"}, words
        if "--jobs" in names:
            action = _sub(words)._option_string_actions["--jobs"]
            assert action.type("3") == 3, "--jobs is a count"


@pytest.mark.parametrize("argv, option", [
    (["friction", "--threshold-points", "-1"], "--threshold-points"),
    (["friction", "--jobs", "0"], "--jobs"),
    (["standing", "--jobs", "-3"], "--jobs"),
    (["atlas", "static", "--chunk-size", "0"], "--chunk-size"),
    (["atlas", "static", "--points", "1e9"], "--points"),
    (["atlas", "static", "--points", str(10**9)], "--points"),
    (["atlas", "standing", "--chunk-size", str(10**400)], "--chunk-size"),
    (["atlas", "static", "--sim", "100000"], "--sim"),
    (["atlas", "standing", "--sim", "-1"], "--sim"),
    (["design", "leg", "--sim-points", "-1"], "--sim-points"),
    (["design", "leg", "--n-l2", "1000000000"], "--n-l2"),
    (["design", "leg", "--mu", "nan"], "--mu"),
    (["bench", "--repeat", "0"], "--repeat"),
    (["figures", "static", "--points", "2"], "--points"),
    (["figures", "static", "--figures", "7"], "--figures"),
    (["friction", "--video", "x.mp4", "--video-speed", "0"], "--video-speed"),
    (["report", "--jobs", "0"], "--jobs"),
    (["view", "leg", "--l1", "inf"], "--l1"),
])
def test_bad_numbers_are_one_usage_line_naming_the_option(argv, option, capsys):
    with pytest.raises(SystemExit) as exc:
        cli.main(argv)
    err = capsys.readouterr().err.strip()
    assert exc.value.code == 2, argv
    assert err.startswith("legval: error:") and "\n" not in err and option in err, err


def test_zero_is_used_not_replaced():
    # ``x or default`` once turned 0 into the default; the parsed value is the value used
    assert _parse(("friction",), "--threshold-points", "0").threshold_points == 0
    assert _parse(("atlas", "static"), "--sim", "0").sim == 0
    assert _parse(("design", "leg"), "--sim-points", "0").sim_points == 0
    assert _parse(("atlas", "standing"), "--max-chunks", "0").max_chunks == 0


def test_version_is_the_installed_distribution(capsys):
    with pytest.raises(SystemExit) as exc:
        cli.main(["--version"])
    assert exc.value.code == 0
    assert capsys.readouterr().out.strip() == f"legval {metadata.version('legval')}"


# --------------------------------------------------------------------------------------------
# exit codes of a run stopped from outside (real subprocesses)
# --------------------------------------------------------------------------------------------

ROOT = Path(__file__).resolve().parents[1]
#: a command that runs for tens of seconds, so it is surely running when the signal comes
LONG = ["figures", "standing", "--full", "--quiet"]


def _start(tmp_path: Path, argv: list[str], **kw) -> subprocess.Popen:
    return subprocess.Popen([sys.executable, "-m", "legval", *argv, "--out", str(tmp_path)], cwd=tmp_path,
                            stderr=subprocess.PIPE, text=True, env={**os.environ, "PYTHONUNBUFFERED": "1"},
                            **kw)


@pytest.mark.parametrize("sig, code, line", [(signal.SIGINT, 130, "legval: interrupted (SIGINT)"),
                                             (signal.SIGTERM, 143, "legval: terminated (SIGTERM)")])
def test_signal_ends_in_one_line_and_its_exit_code(tmp_path, sig, code, line):
    proc = _start(tmp_path, LONG, stdout=subprocess.DEVNULL)
    time.sleep(4.0)  # past the imports (about 1-2 s): the benchmark is running
    assert proc.poll() is None, proc.stderr.read()
    proc.send_signal(sig)
    _, err = proc.communicate(timeout=60)
    assert proc.returncode == code, err
    assert err.strip() == line, err


def test_closed_stdout_exits_quietly(tmp_path):
    # ``legval ... --json | head``: the reader is gone before the command prints (closed at
    # once, while the interpreter is still starting), so its JSON meets a closed pipe
    argv = ["figures", "static", "--points", "3", "--figures", "2", "--json", "--quiet",
            "--out", str(tmp_path)]
    proc = subprocess.Popen([sys.executable, "-m", "legval", *argv], cwd=tmp_path,
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE)
    proc.stdout.close()
    err = proc.stderr.read().decode()
    proc.wait(timeout=120)
    assert proc.returncode == 141 and err == "", (proc.returncode, err)


@pytest.mark.parametrize("argv", [["report", "\n"], ["\n"], ["friction", "--points", "1\t2"]])
def test_a_usage_error_naming_a_control_character_stays_one_line(argv, capsys):
    # argparse quotes arguments into its message as they are: a line break made it two lines
    with pytest.raises(SystemExit) as stop:
        cli.build_parser(argv).parse_args(argv)
    err = capsys.readouterr().err.strip()
    assert stop.value.code == 2 and err.startswith("legval: error:") and "\n" not in err, err


def _entry_kinds(words: tuple[str, ...]) -> dict[str, object]:
    """The declared kinds of the command's Python entry points (run, run_experiment, ...), by
    parameter name."""
    import importlib
    import inspect

    from legval.theory import validate

    module = importlib.import_module(cli.COMMANDS[words][0])
    kinds: dict[str, object] = {}
    for name in ("run", "run_experiment", "design_leg", "leg_video"):
        fn = getattr(module, name, None)
        if inspect.isfunction(fn) and getattr(fn, "__legval_kinds__", None):
            for p, k in fn.__legval_kinds__.items():
                k = k.kind if isinstance(k, validate.Optional) else k
                if isinstance(k, validate.Count):
                    kinds[p] = k
    return kinds


@pytest.mark.parametrize("words", COMMANDS, ids=[" ".join(w) for w in COMMANDS])
def test_a_count_the_parser_accepts_the_entry_point_accepts(words):
    """Where an option and its entry point's parameter share a name, the entry point's declared
    range holds the option's (``--max-chunks 0`` passed the parser and was refused by the sweep's
    entry point under its Python name)."""
    parser = cli.build_parser([*words, *EXTRA.get(words, [])])
    sub = next(a for a in parser._actions if isinstance(a, argparse._SubParsersAction))
    for w in words:
        parser = sub.choices[w]
        subs = [a for a in parser._actions if isinstance(a, argparse._SubParsersAction)]
        sub = subs[0] if subs else sub
    kinds = _entry_kinds(words)
    wrong = []
    for action in parser._actions:
        least = getattr(action.type, "least", None)
        kind = kinds.get(action.dest)
        if least is None or kind is None:
            continue
        most = action.type.most
        if kind.lo > least or (kind.hi is not None and (most is None or kind.hi < most)):
            wrong.append(f"{action.option_strings[0]} [{least}, {most}] vs {action.dest} "
                         f"[{kind.lo}, {kind.hi}]")
    assert not wrong, wrong
