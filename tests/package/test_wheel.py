"""The built wheel installs one import package, ``legval``; ``python -m legval`` is the CLI."""

from __future__ import annotations

import subprocess
import sys
import zipfile
from pathlib import Path

import legval

REPO = Path(__file__).resolve().parents[2]


def test_the_wheel_holds_only_legval(tmp_path) -> None:
    """pip builds the wheel from the checkout (pyproject's package-dir mapping); its top-level names
    are ``legval`` and its dist-info alone, and it ships the MJCF models."""
    subprocess.run([sys.executable, "-m", "pip", "wheel", "--no-deps", "-q", "-w", str(tmp_path), str(REPO)],
                   check=True, capture_output=True, text=True, timeout=600)
    (wheel,) = tmp_path.glob("legval-*.whl")
    names = zipfile.ZipFile(wheel).namelist()
    top = {n.split("/")[0] for n in names}
    assert top == {"legval", f"{wheel.name.split('-')[0]}-{wheel.name.split('-')[1]}.dist-info"}, top
    for sub in ("theory", "models", "controllers", "sim", "experiments"):
        assert f"legval/{sub}/__init__.py" in names, sub
    assert {"legval/models/two_link_leg.xml", "legval/models/biped.xml"} <= set(names)
    assert "legval/theory/standing/law.py" in names and "legval/experiments/leg/friction.py" in names
    for system in ("leg", "biped"):  # the claims ledgers are subpackages, listed in pyproject one by one
        assert f"legval/experiments/{system}/claims/oracles.py" in names, system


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
