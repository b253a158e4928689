"""The built wheel installs one import package, ``legval``, with its models and docs as package data;
installed (not editable) it makes a complete report page outside the clone; ``python -m legval`` is
the CLI."""

from __future__ import annotations

import json
import os
import site
import subprocess
import sys
import zipfile
from pathlib import Path

import pytest

import legval
from legval.experiments.common.equations import equation_counts

REPO = Path(__file__).resolve().parents[2]
#: the docs the report page shows (and reads from the install)
PAGE_DOCS = ("equations.md", "errata.md", "contact-model.md")


@pytest.fixture(scope="module")
def wheel(tmp_path_factory) -> Path:
    """The wheel pip builds from the checkout (pyproject's package-dir mapping), once per module."""
    out = tmp_path_factory.mktemp("wheel")
    subprocess.run([sys.executable, "-m", "pip", "wheel", "--no-deps", "-q", "-w", str(out), str(REPO)],
                   check=True, capture_output=True, text=True, timeout=600)
    (path,) = out.glob("legval-*.whl")
    return path


def test_the_wheel_holds_only_legval(wheel: Path) -> None:
    """The wheel's top-level names are ``legval`` and its dist-info alone, and it ships the MJCF
    models and every doc of ``docs/`` (as ``legval/docs/``)."""
    names = zipfile.ZipFile(wheel).namelist()
    top = {n.split("/")[0] for n in names}
    assert top == {"legval", f"{wheel.name.split('-')[0]}-{wheel.name.split('-')[1]}.dist-info"}, top
    for sub in ("theory", "models", "controllers", "sim", "experiments"):
        assert f"legval/{sub}/__init__.py" in names, sub
    assert {"legval/models/two_link_leg.xml", "legval/models/biped.xml"} <= set(names)
    docs = {f"legval/docs/{p.name}" for p in (REPO / "docs").glob("*.md")}
    assert len(docs) >= 4 and docs <= set(names), sorted(docs - set(names))
    assert "legval/theory/standing/law.py" in names and "legval/experiments/leg/friction.py" in names
    for system in ("leg", "biped"):  # the claims ledgers are subpackages, listed in pyproject one by one
        assert f"legval/experiments/{system}/claims/oracles.py" in names, system


@pytest.mark.slow
def test_the_installed_wheel_makes_a_complete_page_outside_the_clone(wheel: Path, tmp_path: Path) -> None:
    """The wheel installed (not editable) into a fresh venv, ``legval report`` run in an empty
    folder outside the clone: the page shows the packaged docs (no "not found") and its
    results.json holds them as the repository has them, with the ledger's counts.

    The fresh venv takes this interpreter's installed dependencies through a path file (only the
    path: the path files there, an editable install's finder among them, are not processed), and
    the wheel goes in with ``--no-deps``; the test checks that ``legval`` comes from the wheel."""
    venv = tmp_path / "venv"
    subprocess.run([sys.executable, "-m", "venv", "--without-pip", str(venv)], check=True, timeout=120)
    py = venv / "bin" / "python"
    purelib = subprocess.run([str(py), "-c", "import sysconfig; print(sysconfig.get_paths()['purelib'])"],
                             check=True, capture_output=True, text=True).stdout.strip()
    Path(purelib, "_deps.pth").write_text("\n".join(site.getsitepackages()) + "\n")
    # --ignore-installed: where this interpreter has legval installed (not editable, as .ci/run does),
    # pip would see it through the path file and install nothing
    subprocess.run([sys.executable, "-m", "pip", "--python", str(py), "install", "-q", "--no-deps",
                    "--ignore-installed", str(wheel)], check=True, capture_output=True, text=True,
                   timeout=300)
    work = tmp_path / "elsewhere"
    work.mkdir()
    env = {k: v for k, v in os.environ.items() if k not in ("PYTHONPATH", "PYTHONHOME")}
    where = subprocess.run([str(py), "-c", "import legval; print(legval.__file__)"], cwd=work, env=env,
                           check=True, capture_output=True, text=True).stdout.strip()
    assert where.startswith(purelib), f"legval came from {where}, not from the installed wheel"
    run = subprocess.run([str(venv / "bin" / "legval"), "report", "--only", "standing-figures",
                          "--out", "page", "--quiet"], cwd=work, env=env, capture_output=True, text=True,
                         timeout=900)
    assert run.returncode == 0, run.stderr[-2000:]
    page = (work / "page" / "index.html").read_text(encoding="utf-8")
    assert "not found" not in page
    results = json.loads((work / "page" / "results.json").read_text(encoding="utf-8"))
    for name in PAGE_DOCS:
        assert results["docs"][name] == (REPO / "docs" / name).read_text(encoding="utf-8"), name
    assert results["equations"] == equation_counts(REPO / "docs" / "equations.md")
    assert all(f"id='{anchor}'" in page for anchor in ("equations", "errata", "contact-model")), \
        "the page lacks a docs section"


def test_python_m_legval_is_the_cli() -> None:
    """``python -m legval --help`` lists the commands without importing MuJoCo."""
    code = ("import runpy, sys; sys.argv = ['legval', '--help']\n"
            "try:\n    runpy.run_module('legval', run_name='__main__')\n"
            "except SystemExit as e:\n    assert e.code == 0, e.code\n"
            "assert 'mujoco' not in sys.modules, 'legval --help imported MuJoCo'\n")
    out = subprocess.run([sys.executable, "-c", code], check=True, capture_output=True, text=True,
                         timeout=120)
    assert "report" in out.stdout and "friction" in out.stdout, out.stdout


def test_the_facade_names_resolve() -> None:
    """The public names of ``import legval`` exist, the simulation ones loaded on first use."""
    for name in legval.__all__:
        assert getattr(legval, name) is not None, name
    assert legval.simulate_static.__module__ == "legval.sim.static"
    assert legval.envs.__name__ == "legval.sim.envs"
    assert issubclass(legval.SimulationDivergedError, legval.LegvalError)
    assert issubclass(legval.LegvalError, ValueError)
