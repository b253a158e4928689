"""The examples a reader copies run: the README's and the docs' Python blocks (each document's
blocks in order, in one namespace, in an empty folder) and every ``>>>`` example in the
package's docstrings (doctest), so an example cannot drift from the code."""

from __future__ import annotations

import doctest
import importlib
import re
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
#: the folders installed as legval's subpackages (pyproject's package-dir)
LAYERS = {"theory": "legval.theory", "models": "legval.models", "controllers": "legval.controllers",
          "sim": "legval.sim", "experiments": "legval.experiments", "legval": "legval"}
BLOCK = re.compile(r"^```python\n(.*?)^```", re.S | re.M)


def _documents() -> list[Path]:
    return [ROOT / "README.md", *sorted((ROOT / "docs").glob("*.md"))]


def _blocks(path: Path) -> list[str]:
    return BLOCK.findall(path.read_text(encoding="utf-8"))


def _with_blocks() -> list[Path]:
    return [p for p in _documents() if _blocks(p)]


def test_the_block_pattern_finds_the_examples():
    # the README has three blocks and the design page four; a pattern that stopped matching
    # would make the test below run nothing
    assert len(_blocks(ROOT / "README.md")) >= 3 and len(_blocks(ROOT / "docs" / "design.md")) >= 4


@pytest.mark.parametrize("doc", _with_blocks(), ids=lambda p: p.name)
def test_document_examples_run(doc, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)  # files an example writes land in an empty folder
    namespace: dict = {"__name__": "__example__"}
    for i, code in enumerate(_blocks(doc), 1):
        try:
            exec(compile(code, f"{doc.name}, python block {i}", "exec"), namespace)
        except Exception as exc:  # noqa: BLE001  (report which block of which document)
            pytest.fail(f"{doc.name}, python block {i} raised {type(exc).__name__}: {exc}")


def _modules_with_examples() -> list[str]:
    found = []
    for folder, package in LAYERS.items():
        for path in sorted((ROOT / folder).rglob("*.py")):
            if ">>> " in path.read_text(encoding="utf-8"):
                rel = path.relative_to(ROOT / folder).with_suffix("")
                parts = [p for p in rel.parts if p != "__init__"]
                found.append(".".join([package, *parts]))
    return found


def test_docstring_examples_exist():
    # the facade's designer functions and the environments' loop carry examples
    mods = _modules_with_examples()
    assert {"legval.experiments.leg.plot", "legval.sim.envs", "legval.theory.static_force"} <= set(mods), mods


@pytest.mark.parametrize("module", _modules_with_examples())
def test_docstring_examples_run(module, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    mod = importlib.import_module(module)
    failed, attempted = doctest.testmod(mod, optionflags=doctest.ELLIPSIS | doctest.NORMALIZE_WHITESPACE,
                                        report=True)
    assert attempted > 0 and failed == 0, f"{module}: {failed} of {attempted} examples failed"
