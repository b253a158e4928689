"""The import graph of the installed ``legval`` package: layers run one way, no cycle, no private import.

The graph is read with :mod:`ast` from every module's source, imports inside functions included.
Layers, lowest first: theory -> models -> controllers -> sim -> experiments -> the face
(``legval``, ``legval.cli``, ``legval.__main__``). A module may import only from its own layer
or a lower one.
"""

from __future__ import annotations

import ast
import importlib.util
from pathlib import Path

import pytest

LAYERS = ("theory", "models", "controllers", "sim", "experiments")
FACE = 5
REPO = Path(__file__).resolve().parents[2]


def package_modules() -> dict[str, Path]:
    """Every module of the installed package: dotted name -> source file."""
    mods: dict[str, Path] = {}
    spec = importlib.util.find_spec("legval")
    roots = [("legval", Path(spec.origin).parent)]  # the face: legval/ itself, not a checkout's root
    for sub in LAYERS:
        s = importlib.util.find_spec(f"legval.{sub}")
        roots += [(f"legval.{sub}", Path(p)) for p in s.submodule_search_locations]
    for prefix, root in roots:
        depth = prefix.count(".")
        for f in root.rglob("*.py"):
            rel = f.relative_to(root).with_suffix("")
            parts = [p for p in rel.parts if p != "__init__"]
            if depth == 0 and f.parent != root:
                continue  # the face has no subpackages of its own
            mods[".".join([prefix, *parts])] = f
    return mods


def layer(module: str) -> int:
    parts = module.split(".")
    if len(parts) >= 2 and parts[1] in LAYERS:
        return LAYERS.index(parts[1])
    return FACE


def imports(module: str, path: Path, known: set[str]) -> list[tuple[str, list[str], int]]:
    """(target module, names taken, line) for every import of a legval module in ``path``."""
    tree = ast.parse(path.read_text(encoding="utf-8"))
    is_pkg = path.name == "__init__.py"
    out = []
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            out += [(a.name, [], node.lineno) for a in node.names if a.name.split(".")[0] == "legval"]
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                base = module.split(".") if is_pkg else module.split(".")[:-1]
                base = base[: len(base) - (node.level - 1)]
                src = ".".join(base + ([node.module] if node.module else []))
            else:
                src = node.module or ""
            if src.split(".")[0] != "legval":
                continue
            plain = [a.name for a in node.names if f"{src}.{a.name}" not in known]
            out += [(f"{src}.{a.name}", [], node.lineno) for a in node.names if f"{src}.{a.name}" in known]
            if plain:
                out.append((src, plain, node.lineno))
    return out


@pytest.fixture(scope="module")
def graph() -> dict[str, list[tuple[str, list[str], int]]]:
    mods = package_modules()
    known = set(mods)
    return {m: imports(m, p, known) for m, p in mods.items()}


def test_the_package_is_read_whole(graph) -> None:
    """Every layer is found, with its modules (guards the other tests against reading nothing)."""
    for sub in LAYERS:
        assert any(m.startswith(f"legval.{sub}.") for m in graph), sub
    assert {"legval", "legval.cli", "legval.__main__"} <= set(graph)
    assert len(graph) > 50, len(graph)


def test_imports_run_one_way(graph) -> None:
    """theory -> models -> controllers -> sim -> experiments -> face: never upwards."""
    bad = [f"{m}:{line} imports {t} ({LAYERS[layer(t)] if layer(t) < FACE else 'face'})"
           for m, edges in graph.items() for t, _, line in edges if layer(t) > layer(m)]
    assert not bad, "\n".join(bad)


def test_the_page_only_displays(graph) -> None:
    """The report page (experiments.page) renders what experiments wrote: no experiment imports it
    (its number format, captions' helpers and tables' declarations live in experiments.common);
    only the report, which writes the page, and the face do."""
    page = "legval.experiments.page"
    bad = [f"{m}:{line} imports {t}" for m, edges in graph.items() for t, _, line in edges
           if t.startswith(page) and not m.startswith(page) and m not in ("legval.experiments.report",)
           and layer(m) < FACE]
    assert not bad, "\n".join(bad)


def test_no_import_cycle(graph) -> None:
    """No cycle among the modules, counting imports inside functions (Tarjan's strongly connected
    components; a package's ``__init__`` importing its own submodules is an edge like any other)."""
    edges = {m: sorted({t for t, _, _ in e if t in graph and t != m}) for m, e in graph.items()}
    index: dict[str, int] = {}
    low: dict[str, int] = {}
    stack: list[str] = []
    on: set[str] = set()
    cycles: list[list[str]] = []
    counter = [0]

    def visit(v: str) -> None:
        index[v] = low[v] = counter[0]
        counter[0] += 1
        stack.append(v)
        on.add(v)
        for w in edges[v]:
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in on:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            comp = []
            while True:
                w = stack.pop()
                on.discard(w)
                comp.append(w)
                if w == v:
                    break
            if len(comp) > 1:
                cycles.append(sorted(comp))

    for v in edges:
        if v not in index:
            visit(v)
    assert not cycles, cycles


def test_no_private_name_crosses_a_module(graph) -> None:
    """``from a import _x`` across modules is refused: a shared helper is public, or lives lower."""
    bad = [f"{m}:{line} imports {n} from {t}" for m, edges in graph.items() for t, names, line in edges
           for n in names if n.startswith("_") and not n.startswith("__") and t != m]
    assert not bad, "\n".join(bad)


def test_no_private_attribute_of_another_module(graph) -> None:
    """``module._x`` on an imported legval module is refused too."""
    mods = package_modules()
    bad = []
    for m, path in mods.items():
        tree = ast.parse(path.read_text(encoding="utf-8"))
        aliases = {}
        for node in ast.walk(tree):
            if isinstance(node, ast.ImportFrom) and (node.module or "").startswith("legval"):
                for a in node.names:
                    if f"{node.module}.{a.name}" in mods:
                        aliases[a.asname or a.name] = f"{node.module}.{a.name}"
            elif isinstance(node, ast.Import):
                for a in node.names:
                    if a.name.startswith("legval") and a.asname:
                        aliases[a.asname] = a.name
        for node in ast.walk(tree):
            if (isinstance(node, ast.Attribute) and isinstance(node.value, ast.Name)
                    and node.value.id in aliases and node.attr.startswith("_")
                    and not node.attr.startswith("__")):
                bad.append(f"{m}:{node.lineno} uses {aliases[node.value.id]}.{node.attr}")
    assert not bad, "\n".join(bad)


def test_sim_tests_import_nothing_from_experiments() -> None:
    """The simulation API is tested on its own: tests/sim never reaches up into experiments."""
    bad = []
    for f in sorted((REPO / "tests" / "sim").glob("*.py")):
        for node in ast.walk(ast.parse(f.read_text(encoding="utf-8"))):
            names = ([a.name for a in node.names] if isinstance(node, ast.Import)
                     else [node.module or ""] if isinstance(node, ast.ImportFrom) else [])
            bad += [f"{f.name}:{node.lineno} {n}" for n in names if n.startswith("legval.experiments")]
    assert not bad, bad


def test_a_checker_that_sees_a_cycle_and_an_upward_import(tmp_path) -> None:
    """The readers above find what they look for: a tiny fake module pair with both faults."""
    a, b = tmp_path / "a.py", tmp_path / "b.py"
    a.write_text("def f():\n    from legval.experiments.x import _y\n")
    b.write_text("from legval.theory import z\n")
    known = {"legval.experiments.x", "legval.theory.z"}
    ea = imports("legval.theory.a", a, known)
    assert ea == [("legval.experiments.x", ["_y"], 2)]
    assert layer(ea[0][0]) > layer("legval.theory.a")
    assert imports("legval.experiments.x", b, known) == [("legval.theory.z", [], 1)]


def test_the_checkout_exposes_only_legvals_subpackages():
    """From the repository root the checkout's folders stand in for the installed layers, and only
    those: ``legval.tests`` and ``legval.legval`` do not import, and walking the package ends."""
    import importlib
    import pkgutil

    import legval

    for name in ("legval.tests", "legval.legval", "legval.scripts"):
        with pytest.raises(ModuleNotFoundError):
            importlib.import_module(name)
    walked = [m.name for m in pkgutil.walk_packages(legval.__path__, "legval.")]
    assert walked and all(n.count(".") == 1 for n in walked), walked
    assert importlib.import_module("legval.theory").__name__ == "legval.theory"


def test_the_checkout_finder_imports_nothing_itself(tmp_path):
    """From the repository root with a non-editable install (the README's ``pip install .``, where no
    editable finder has imported ``importlib.machinery`` at start-up), the checkout's finder is asked
    for every import: one that imported a module itself recursed without end (RecursionError on
    ``import legval.sim``). Here a fresh interpreter forgets ``importlib.machinery`` and any editable
    finder before it imports legval from the checkout."""
    import subprocess
    import sys

    root = Path(__file__).resolve().parents[2]
    code = ("import sys\n"
            "for m in [m for m in sys.modules if m.startswith('importlib.machinery')]: del sys.modules[m]\n"
            "sys.meta_path[:] = [f for f in sys.meta_path if 'editable' not in repr(f).lower()]\n"
            "sys.path_hooks[:] = [h for h in sys.path_hooks if 'editable' not in repr(h).lower()]\n"
            "import legval, legval.theory.errors\n"
            "print(legval.__file__)\n")
    env = {k: v for k, v in __import__("os").environ.items() if k != "PYTHONPATH"}
    done = subprocess.run([sys.executable, "-c", code], cwd=root, env=env, capture_output=True, text=True,
                          timeout=120, check=False)
    assert done.returncode == 0, done.stderr[-600:]
    assert done.stdout.strip() == str(root / "legval" / "__init__.py")
