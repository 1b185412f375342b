"""The import graph read from the sources: what a module imports, and the closure of that."""

import ast
from pathlib import Path

import pytest

from medaextra.imports import closure, imports, module_name, package_folder, tree_imports


def _package(tmp_path: Path, files: dict[str, str]) -> Path:
    pkg = tmp_path / "medaextra"
    for rel, text in files.items():
        (pkg / rel).parent.mkdir(parents=True, exist_ok=True)
        (pkg / rel).write_text(text)
    return pkg


@pytest.fixture
def pkg(tmp_path):
    return _package(tmp_path, {
        "__init__.py": "",
        "legs.py": "LEGS = ()\n",
        "a/__init__.py": "from medaextra.a import helper\n",  # Python runs it before any module of a/
        "a/helper.py": "X = 1\n",
        "a/mod.py": "from . import sibling\n\n\ndef f():\n    from ..b.deep import g\n",
        "a/sibling.py": "import medaextra.c.thing\n",
        "b/__init__.py": "",
        "b/deep.py": "from medaextra.legs import LEGS\n",
        "c/__init__.py": "",
        "c/thing.py": "",
        "d/__init__.py": "",
        "d/top.py": "from medaextra.a import mod\n",
    })


def test_the_closure_follows_every_kind_of_import_and_the_packages_on_the_way(pkg):
    assert set(closure(["medaextra.a.mod"], pkg)) == {
        "medaextra", "medaextra.a", "medaextra.a.helper", "medaextra.a.mod", "medaextra.a.sibling",
        "medaextra.b", "medaextra.b.deep", "medaextra.c", "medaextra.c.thing", "medaextra.legs"}
    assert "medaextra.d.top" not in closure(["medaextra.a.mod"], pkg)  # an importer is not a dependency
    assert closure(["medaextra.d.top"], pkg)["medaextra.d.top"] == pkg / "d" / "top.py"
    assert closure([], pkg) == {}


def test_imports_resolve_relative_names_and_say_where(pkg):
    assert imports(pkg / "a" / "mod.py", pkg) == [("medaextra.a.sibling", 1, False), ("medaextra.b.deep", 5, True)]
    assert module_name(pkg / "a" / "__init__.py", pkg) == "medaextra.a"


def test_a_notebook_s_code_resolves_like_a_module(pkg):
    tree = ast.parse("import numpy\nfrom medaextra.a import helper, X\nfrom . import y\nimport medaextra.legs as L\n")
    assert tree_imports(tree, pkg) == [("medaextra.a.helper", 2, False), ("medaextra.a", 2, False),
                                       ("medaextra.legs", 4, False)]


def test_an_unknown_module_is_an_error(pkg):
    with pytest.raises(ValueError, match="'medaextra.nowhere' is not a module of medaextra"):
        closure(["medaextra.nowhere"], pkg)


def test_the_package_s_own_closures():
    seed = closure(["medaextra.experiments.selforg"])
    assert {"medaextra.control.controller", "medaextra.analysis.gait", "medaextra.fingerprint"} <= set(seed)
    assert not [m for m in seed if m.startswith(("medaextra.plots", "medaextra.notebook", "medaextra.cli"))]
    assert set(closure(["medaextra.legs"])) == {"medaextra", "medaextra.legs"}
    assert closure(["medaextra"])["medaextra"] == package_folder() / "__init__.py"
