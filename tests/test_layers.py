"""The package's folders are its data flow: lower layers never import upper ones, and nothing imports in a circle.

Layers, from the bottom: base helpers (``legs``, ``validation``, ``paths``, ``settings``, ``imports``,
``fingerprint``, ``cache``, ``workers``) < ``data`` < ``body`` < ``control`` | ``sim`` (peers: neither
imports the other) < ``analysis`` < ``experiments`` < ``plots`` < ``cli``, ``commands``, ``notebook``,
``progress`` and ``bookcache``. Imports inside functions count. The import graph is the package's own
(:mod:`medaextra.imports`, which the result fingerprints use too).
"""

from __future__ import annotations

from pathlib import Path

import pytest

from medaextra.imports import graph, module_name

PACKAGE = Path(__file__).resolve().parent.parent / "medaextra"

LAYERS: dict[str, int] = {
    "": 0, "legs": 0, "validation": 0, "paths": 0, "settings": 0, "imports": 0, "fingerprint": 0, "cache": 0,
    "workers": 0, "data": 1, "body": 2, "control": 3, "sim": 3, "analysis": 4, "experiments": 5, "plots": 6,
    "cli": 7, "commands": 7, "notebook": 7, "progress": 7, "bookcache": 7, "explore": 8, "__main__": 9,
}
"""Layer of each top-level module or subpackage ("" is the package's own ``__init__``)."""
PEERS: set[frozenset[str]] = {frozenset({"control", "sim"})}
"""Units on one layer that must not import each other."""
MAX_LINES: int = 400
LAZY_IMPORTS_ALLOWED: set[str] = {"medaextra.cli", "medaextra.commands"}
"""Modules that may import the package inside functions (the command line, for a fast ``--help``)."""


def unit(module: str) -> str:
    """The layering unit of ``medaextra.x.y``: ``x`` (or "" for the package itself)."""
    parts = module.split(".")
    return parts[1] if len(parts) > 1 else ""


def layering_violations(package: Path, layers: dict[str, int] = LAYERS, peers=PEERS) -> list[str]:
    """Every import that goes up a layer or across peers, as "importer:line imports module" lines."""
    bad = []
    for mod, deps in graph(package).items():
        here = unit(mod)
        if here not in layers:
            bad.append(f"{mod}: not in any layer (add it to LAYERS)")
            continue
        for dep, line, _ in deps:
            there = unit(dep)
            if there not in layers:
                bad.append(f"{mod}:{line} imports {dep}, which is in no layer")
            elif layers[there] > layers[here]:
                bad.append(f"{mod}:{line} imports {dep}: layer {here or package.name} "
                           f"({layers[here]}) must not import layer {there} ({layers[there]})")
            elif frozenset({here, there}) in peers:
                bad.append(f"{mod}:{line} imports {dep}: {here} and {there} are peers and stay independent")
    return bad


def cycles(package: Path) -> list[list[str]]:
    """Import cycles between modules (each as a list of module names), function-level imports included."""
    g = {m: sorted({d for d, _, _ in deps if d != m}) for m, deps in graph(package).items()}
    index, low, stack, on, out, counter = {}, {}, [], set(), [], [0]

    def strong(v):  # Tarjan
        index[v] = low[v] = counter[0]
        counter[0] += 1
        stack.append(v)
        on.add(v)
        for w in g.get(v, ()):
            if w not in g:
                continue
            if w not in index:
                strong(w)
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
                out.append(sorted(comp))

    for v in sorted(g):
        if v not in index:
            strong(v)
    return out


def test_no_lower_layer_imports_an_upper_one():
    assert layering_violations(PACKAGE) == []


def test_no_import_cycles():
    assert cycles(PACKAGE) == []


def test_imports_are_at_module_level():
    """So that a module's first lines show everything it depends on."""
    hidden = [f"{mod}:{line} imports {dep} inside a function" for mod, deps in graph(PACKAGE).items()
              if mod not in LAZY_IMPORTS_ALLOWED for dep, line, nested in deps if nested]
    assert hidden == []


def test_modules_are_small():
    big = {module_name(p, PACKAGE): n for p in PACKAGE.rglob("*.py")
           if (n := len(p.read_text().splitlines())) > MAX_LINES}
    assert big == {}


def _fake_package(tmp_path: Path, files: dict[str, str]) -> Path:
    pkg = tmp_path / "medaextra"
    for rel, text in {"__init__.py": "", "data/__init__.py": "", "body/__init__.py": "",
                      "control/__init__.py": "", "sim/__init__.py": "", **files}.items():
        (pkg / rel).parent.mkdir(parents=True, exist_ok=True)
        (pkg / rel).write_text(text)
    return pkg


@pytest.mark.parametrize("text", ["from medaextra.body.robot import X\n",
                                  "from medaextra.body import robot\n",
                                  "import medaextra.body.robot\n",
                                  "def f():\n    from ..body.robot import X\n"])
def test_the_check_fails_on_an_upward_import(tmp_path, text):
    pkg = _fake_package(tmp_path, {"body/robot.py": "X = 1\n", "data/kiel.py": text})
    bad = layering_violations(pkg)
    assert len(bad) == 1 and bad[0].startswith("medaextra.data.kiel:") and "must not import layer body" in bad[0]


def test_the_check_fails_on_a_peer_import_and_a_cycle(tmp_path):
    pkg = _fake_package(tmp_path, {"control/cpg.py": "from medaextra.sim.world.world.world.world import W\n",
                                   "sim/world.py": "W = 1\n",
                                   "body/a.py": "from medaextra.body import b\n",
                                   "body/b.py": "def f():\n    from medaextra.body.a import g\n"})
    assert any("control and sim are peers" in b or "sim and control are peers" in b for b in layering_violations(pkg))
    assert cycles(pkg) == [["medaextra.body.a", "medaextra.body.b"]]
