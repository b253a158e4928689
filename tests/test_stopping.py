"""A stopped run ends cleanly: SIGTERM and SIGINT (Ctrl-C, sent to the whole process group) stop
``legval report``'s pool workers, leave no partial or temporary file, and print one line (exit 143,
130); a second report into a held ``--out`` is refused with one line naming the holder; a closed
stdout (``| head``) exits quietly (141). Real subprocesses, real signals.
"""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import threading
import time
from pathlib import Path

import pytest

from legval.experiments.common.stopping import EXIT_PIPE, EXIT_SIGINT, EXIT_SIGTERM
from legval.sim import atomic
from legval.theory.errors import OutputBusyError

LEGVAL = [sys.executable, "-m", "legval"]
#: two sections that run for several seconds each (measured 6-10 s on 2 cores): the signal arrives
#: while both workers compute
REPORT = ["report", "--jobs", "2", "--only", "static-figures", "standing-figures", "--no-cache", "--quiet"]
#: seconds for the run to start its workers (imports: ~2 s measured) before the signal
STARTED_S = 60.0


def _start_report(out: Path) -> subprocess.Popen:
    proc = subprocess.Popen([*LEGVAL, *REPORT, "--out", str(out)], stdout=subprocess.DEVNULL,
                            stderr=subprocess.PIPE, text=True, start_new_session=True)
    # running: the page is written once before the sections start, then each section's folder
    t0 = time.monotonic()
    while not ((out / "index.html").exists() and (out / "static-figures").exists()
               and (out / "standing-figures").exists()):
        assert proc.poll() is None, proc.stderr.read()
        assert time.monotonic() - t0 < STARTED_S, "the report did not start its sections"
        time.sleep(0.05)
    time.sleep(1.0)  # the workers are inside their sections
    return proc


def _group_alive(pgid: int) -> bool:
    try:
        os.killpg(pgid, 0)
    except ProcessLookupError:
        return False
    return True


@pytest.mark.parametrize("sig, code, line", [(signal.SIGTERM, EXIT_SIGTERM, "legval: terminated (SIGTERM)"),
                                             (signal.SIGINT, EXIT_SIGINT, "legval: interrupted (SIGINT)")])
def test_a_stopped_report_stops_its_workers_and_leaves_whole_files(tmp_path, sig, code, line):
    out = tmp_path / "report"
    proc = _start_report(out)
    # SIGINT as Ctrl-C sends it (to the whole foreground group); SIGTERM as kill sends it (to the process)
    os.killpg(proc.pid, sig) if sig == signal.SIGINT else proc.send_signal(sig)
    _, err = proc.communicate(timeout=60)
    assert proc.returncode == code, err
    assert err.strip().splitlines()[-1] == line and "Traceback" not in err, err
    # no worker left running (before: orphaned workers kept writing, then blocked forever)
    t0 = time.monotonic()
    while _group_alive(proc.pid) and time.monotonic() - t0 < 10:
        time.sleep(0.1)
    assert not _group_alive(proc.pid), "a worker of the stopped report is still running"
    written = [p for p in out.rglob("*") if p.is_file()]
    assert not [p for p in written if p.name.startswith(atomic.TEMP_PREFIX)], written
    for p in written:
        if p.suffix == ".json":
            json.loads(p.read_text())  # whole: a half-written JSON file does not parse


def test_a_stopped_sweep_stops_its_process_pool(tmp_path):
    # the atlas's sweep on a process pool (not the report's): its workers stopped too, at once
    out = tmp_path / "atlas"
    proc = subprocess.Popen([*LEGVAL, "atlas", "static", "--out", str(out), "--jobs", "2",
                             "--pool", "process", "--quiet"],
                            stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True,
                            start_new_session=True)
    t0 = time.monotonic()
    while not list(out.rglob("chunk_*.json")):  # computing: the first chunk is written
        assert proc.poll() is None, proc.stderr.read()
        assert time.monotonic() - t0 < STARTED_S, "the sweep did not start"
        time.sleep(0.05)
    proc.send_signal(signal.SIGTERM)
    _, err = proc.communicate(timeout=30)  # a pool's shutdown would otherwise wait for its tasks
    assert proc.returncode == EXIT_SIGTERM, err
    assert err.strip().splitlines()[-1] == "legval: terminated (SIGTERM)", err
    t0 = time.monotonic()
    while _group_alive(proc.pid) and time.monotonic() - t0 < 10:
        time.sleep(0.1)
    assert not _group_alive(proc.pid), "a worker of the stopped sweep is still running"


def test_a_second_report_into_a_held_out_is_refused_naming_the_holder(tmp_path):
    out = tmp_path / "report"
    with atomic.hold(out):
        r = subprocess.run([*LEGVAL, *REPORT, "--out", str(out)], capture_output=True, text=True, timeout=120)
    assert r.returncode == 2
    lines = r.stderr.strip().splitlines()
    assert len(lines) == 1, r.stderr
    assert f"is in use by pid {os.getpid()}" in lines[0] and "--wait" in lines[0], r.stderr
    assert not (out / "index.html").exists()  # refused before any work


def _holder(out: Path, seconds: float) -> subprocess.Popen:
    """A process holding ``out``'s lock for ``seconds``, started holding it."""
    code = ("import sys, time\nfrom legval.sim import atomic\nwith atomic.hold(sys.argv[1]):\n"
            "    print('held', flush=True)\n    time.sleep(float(sys.argv[2]))")
    proc = subprocess.Popen([sys.executable, "-c", code, str(out), str(seconds)], stdout=subprocess.PIPE,
                            text=True)
    assert proc.stdout.readline().strip() == "held"
    return proc


def test_hold_waits_for_the_holder_when_asked(tmp_path):
    out = tmp_path / "report"
    holder = _holder(out, 2.0)
    with pytest.raises(OutputBusyError, match=r"is in use by pid \d+"):
        with atomic.hold(out):
            pass
    t0 = time.monotonic()
    with atomic.hold(out, wait=True):
        waited = time.monotonic() - t0
    holder.wait()
    assert waited > 0.5, waited  # it waited for the holder (which held it ~2 s from its start)


def test_a_killed_holder_leaves_no_stale_lock(tmp_path):
    out = tmp_path / "report"
    holder = _holder(out, 60.0)
    holder.kill()
    holder.wait()
    with atomic.hold(out):  # the kernel released it with the process
        pass


#: a command that prints its JSON summary within seconds (a 3 x 3 design grid, no simulation)
PRINTS = ["design", "leg", "--json", "--quiet", "--n-l2", "3", "--n-M2", "3", "--sim-points", "0"]


@pytest.mark.parametrize("words, code", [(PRINTS, EXIT_PIPE), (["--help"], 0)])
def test_a_closed_stdout_exits_quietly(tmp_path, words, code):
    # before: a BrokenPipeError traceback. argparse's help ignores a failed write itself (exit 0)
    proc = subprocess.Popen([*LEGVAL, *words, *(["--out", str(tmp_path)] if words is PRINTS else [])],
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    proc.stdout.close()  # the reader is gone before the first line (as `legval ... | head -0`)
    err = proc.stderr.read()
    proc.wait(timeout=120)
    assert proc.returncode == code and err == "", err


def test_threads_other_than_main_leave_the_handlers_alone():
    from legval.experiments.common.stopping import signals_raise

    before = signal.getsignal(signal.SIGTERM)
    seen = []

    def body():
        with signals_raise():
            seen.append(signal.getsignal(signal.SIGTERM))

    t = threading.Thread(target=body)
    t.start()
    t.join()
    assert seen == [before] and signal.getsignal(signal.SIGTERM) is before


#: a script whose block is stopped (KeyboardInterrupt, as SIGINT raises it) while its pool's one
#: worker runs a 60 s task; it prints the seconds the stop took and the pools it abandoned, then ends
#: as the console script does after a stop
_STOP_IN_POOL = """
import sys, time
from legval.experiments.common import stopping
t0 = None
try:
    with stopping.local_pool(1, sys.argv[1]) as pool:
        pool.submit(time.sleep, 60.0)
        time.sleep(1.0)  # the worker has started the task
        t0 = time.monotonic()
        raise KeyboardInterrupt
except KeyboardInterrupt:
    print(round(time.monotonic() - t0, 3), stopping.abandoned_pools(), flush=True)
stopping.exit_now_if_abandoned(stopping.EXIT_SIGINT)
"""


@pytest.mark.parametrize("kind", ["process", "thread"])
def test_a_stop_does_not_wait_for_a_local_pool(kind):
    # a pool's own shutdown waits for the running task (60 s here), and a process pool whose worker
    # was stopped mid-write waits for ever (its manager thread in recv); a stop waits for neither.
    # 10 s bounds the stop (measured ~0.01 s; a worker's SIGTERM-to-exit is ms) and the whole run,
    # imports included, stays far below the task's 60 s
    r = subprocess.run([sys.executable, "-c", _STOP_IN_POOL, kind], capture_output=True, text=True,
                       timeout=30)
    assert r.returncode == EXIT_SIGINT, r.stderr
    took, abandoned = r.stdout.split()
    assert float(took) < 10.0 and abandoned == "1", r.stdout


def test_an_error_in_a_local_pool_waits_for_its_running_tasks():
    # an ordinary error is not a stop: the pool finishes what runs (cancelling the queue), abandons nothing
    from legval.experiments.common import stopping

    with pytest.raises(ZeroDivisionError):
        with stopping.local_pool(1, "thread") as pool:
            running = pool.submit(time.sleep, 0.3)
            queued = pool.submit(time.sleep, 0.3)
            time.sleep(0.05)
            raise ZeroDivisionError("an ordinary error in the block")
    assert running.done() and not running.cancelled() and queued.cancelled()
    assert stopping.abandoned_pools() == 0


# --------------------------------------------------------------------------------------------
# a stop outside the command's work: during the imports, inside an import that turns the
# KeyboardInterrupt into an ImportError, and while the process exits after its work
# --------------------------------------------------------------------------------------------

ROOT = Path(__file__).resolve().parents[1]
#: a quick command that imports numpy, scipy and MuJoCo and writes its files (a few seconds)
QUICK = ["robot-leg", "--points", "5", "--sim-points", "0", "--no-threshold", "--quiet"]
MARK = "legval-test: paused"

#: runs legval as ``python -m legval`` or as the console script (pyproject's entry point, called as
#: the generated script calls it), pausing at a named point until a signal comes:
#:   import:NAME       the first import of module NAME
#:   import-fails:NAME the same, and that import turns whatever interrupts it into an ImportError
#:                     (as MuJoCo's initialization does with a KeyboardInterrupt)
#:   import-refuses:NAME the same, into a LegvalError (an error legval itself prints as one line)
#:   exit              an exit callback (registered at the first numpy import, during the run):
#:                     the command's work and output are done
#:   teardown          the finalizer of an object that only the interpreter's teardown, after the
#:                     exit callbacks, finalizes (where Python's own signal handling is off)
_PAUSED_RUN = """
import atexit, importlib, runpy, sys, time, types
entry, point, *args = sys.argv[1:]
sys.argv = ["legval", *args]

def pause():
    print("@MARK@ at " + point, file=sys.stderr, flush=True)
    time.sleep(60.0)

class PauseAt:
    def __init__(self, name, fails):
        self.name, self.fails = name, fails
    def find_spec(self, fullname, path=None, target=None):
        if fullname == self.name:
            sys.meta_path.remove(self)
            if self.fails == "exit":
                atexit.register(pause)
                return None
            try:
                pause()
            except BaseException as exc:
                if self.fails == "import-fails":
                    raise ImportError("initialization failed") from exc
                if self.fails == "import-refuses":
                    from legval.theory.errors import ModelError
                    raise ModelError("the model could not be loaded") from exc
                raise
        return None

class AtTeardown:  # what it needs bound to it: the teardown clears the module's names
    def __init__(self):
        self.say, self.err, self.sleep = print, sys.stderr, time.sleep
    def __del__(self):
        self.say("@MARK@ at teardown", file=self.err, flush=True)
        self.sleep(60.0)

kind, _, name = point.partition(":")
if kind == "exit":
    sys.meta_path.insert(0, PauseAt("numpy", kind))
elif kind == "teardown":  # held by a module of its own: the teardown clears every module
    held = types.ModuleType("held_until_teardown")
    held.obj = AtTeardown()
    sys.modules[held.__name__] = held
    del held
else:
    sys.meta_path.insert(0, PauseAt(name, kind))
if entry == "-m":
    runpy.run_module("legval", run_name="__main__", alter_sys=True)
else:
    module, func = entry.split(":")
    sys.exit(getattr(importlib.import_module(module), func)())
""".replace("@MARK@", MARK)


def _console_entry() -> str:
    import tomllib

    return tomllib.loads((ROOT / "pyproject.toml").read_text())["project"]["scripts"]["legval"]


def _paused(entry: str, point: str, out: Path, may_end: bool = False) -> tuple[subprocess.Popen, list[str]]:
    """legval started and paused at ``point``; the stderr lines before the pause (``may_end``: or
    ended without reaching it, its stderr lines)."""
    proc = subprocess.Popen([sys.executable, "-c", _PAUSED_RUN, entry, point, *QUICK, "--out", str(out)],
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, cwd=ROOT)
    before = []
    for line in proc.stderr:  # until the pause is reached (EOF: it ended without reaching it)
        if line.startswith(MARK):
            return proc, before
        before.append(line)
    proc.wait()
    if may_end:
        return proc, before
    pytest.fail(f"never paused at {point} (rc {proc.returncode}): {''.join(before)[-2000:]}")


ENTRIES = [pytest.param("-m", id="python-m-legval"), pytest.param(_console_entry(), id="console-script")]
STOPS = [pytest.param(signal.SIGINT, EXIT_SIGINT, "legval: interrupted (SIGINT)", id="SIGINT"),
         pytest.param(signal.SIGTERM, EXIT_SIGTERM, "legval: terminated (SIGTERM)", id="SIGTERM")]


@pytest.mark.parametrize("entry", ENTRIES)
@pytest.mark.parametrize("sig, code, line", STOPS)
@pytest.mark.parametrize("point", ["import:numpy", "import-fails:mujoco", "import-refuses:mujoco", "exit"])
def test_a_stop_outside_the_work_ends_in_its_line_and_code(tmp_path, entry, point, sig, code, line):
    # before: during the facade's imports (numpy, scipy: before the handlers) SIGINT printed a
    # traceback and killed the process by the signal; inside MuJoCo's import the KeyboardInterrupt
    # became an ImportError traceback (exit 1); after the work the handlers were gone (killed by the
    # signal, no line); an error made of the stop, legval's own included, was printed as that error
    out = tmp_path / "out"
    proc, before = _paused(entry, point, out)
    proc.send_signal(sig)
    stdout, err = proc.communicate(timeout=60)
    assert proc.returncode == code, (before, err)
    assert err.strip() == line and not before, (before, err)
    if point == "exit":  # the work was done: its files are whole, its output printed
        assert "wrote robot_leg.json" in stdout, stdout
        assert json.loads((out / "robot_leg.json").read_text())
    else:  # stopped before the work wrote anything
        assert not out.exists() or not any(out.iterdir()), list(out.iterdir())
    assert not [p for p in tmp_path.rglob("*") if p.name.startswith(atomic.TEMP_PREFIX)]


@pytest.mark.parametrize("entry", ENTRIES)
def test_no_stop_can_come_in_the_teardown_after_the_exit_callbacks(tmp_path, entry):
    # before: the interpreter tore its modules down (numpy, scipy, MuJoCo, matplotlib: ~0.3 s
    # measured) with its signal handling off, and a stop then killed the process by the signal, no line. Now
    # the process ends after its exit callbacks: the teardown's finalizers never run; if one did,
    # the stop that came in it would have to end in the line and the code
    out = tmp_path / "out"
    proc, before = _paused(entry, "teardown", out, may_end=True)
    if proc.returncode is None:  # paused in the teardown
        proc.send_signal(signal.SIGINT)
        _, err = proc.communicate(timeout=60)
        assert proc.returncode == EXIT_SIGINT and err.strip() == "legval: interrupted (SIGINT)", err
        return
    assert proc.returncode == 0 and not before, (proc.returncode, before)
    assert "wrote robot_leg.json" in proc.stdout.read()
    assert json.loads((out / "robot_leg.json").read_text())


def test_a_program_that_fails_after_the_command_keeps_its_own_status():
    # main() without argv ends the process with the command's status after the exit callbacks,
    # but not a caller's program that went on to an error of its own after main() returned
    code = ("import runpy, sys\nsys.argv = ['legval', '--version']\n"
            "try:\n    runpy.run_module('legval', run_name='__main__')\n"
            "except SystemExit as e:\n    assert e.code == 0, e.code\n"
            "raise RuntimeError('the caller failed after the command')\n")
    r = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120, cwd=ROOT)
    assert r.returncode == 1 and "RuntimeError: the caller failed" in r.stderr, (r.returncode, r.stderr)


def test_import_legval_imports_nothing_heavy():
    # the console script's modules up to its stop handling import no numpy, scipy or MuJoCo, so the
    # handlers are in place before those imports (the window a stop cannot be handled in is the
    # interpreter's own start-up); every facade name still resolves on first use
    code = ("import sys, legval, legval.cli, legval.experiments.common.stopping\n"
            "heavy = sorted(m for m in sys.modules if m.split('.')[0] in ('numpy', 'scipy', 'mujoco'))\n"
            "assert not heavy, heavy[:5]\n"
            "from legval import LegParams, max_friction, LegvalError, __version__\n"
            "assert max_friction.__module__ == 'legval.theory.static_force'\n"
            "assert sorted(set(legval.__all__) - set(dir(legval))) == []\n")
    r = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120, cwd=ROOT)
    assert r.returncode == 0, r.stderr


#: a command body that swallows the first stop (as a library may), says so, then returns 0 or runs
#: on for a minute; run as the console script runs its command (the handlers kept until exit)
_SWALLOWS = """
import sys, time
from legval.experiments.common import stopping

def body():
    try:
        print("ready", flush=True)
        time.sleep(60.0)
    except BaseException:
        print("swallowed", flush=True)
    if sys.argv[1] == "runs-on":
        time.sleep(60.0)
    return 0

sys.exit(stopping.run_stoppable(body, until_exit=True))
"""


@pytest.mark.parametrize("then", ["returns", "runs-on"])
def test_a_swallowed_stop_still_ends_the_command(then):
    # a stop that something on the way swallowed still ends the run as that stop: at its return, or
    # (the run going on) at the next stop, at once and with one line
    proc = subprocess.Popen([sys.executable, "-c", _SWALLOWS, then], stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE, text=True, cwd=ROOT)
    assert proc.stdout.readline().strip() == "ready"
    proc.send_signal(signal.SIGINT)
    assert proc.stdout.readline().strip() == "swallowed"
    if then == "runs-on":
        proc.send_signal(signal.SIGTERM)  # the second stop: the line of the first, its code
    _, err = proc.communicate(timeout=30)  # well inside the body's 60 s sleep
    assert proc.returncode == EXIT_SIGINT and err.strip() == "legval: interrupted (SIGINT)", err
