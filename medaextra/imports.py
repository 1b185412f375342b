"""The package's import graph, read from its sources: which ``medaextra`` modules a module (or a
notebook's code) imports, and the closure of that, transitively.

Imports are read with :mod:`ast`, not by importing anything: ``import medaextra.a.b``,
``from medaextra.a import b`` (the module ``medaextra.a.b`` when it is a file, else ``medaextra.a``),
``from medaextra.a.b import name`` and relative imports (``from ..a import b``), at module level and
inside functions alike. The closure also holds every package ``__init__`` on the way to a module,
since Python executes those too. It is what :func:`medaextra.cache.closure_fingerprint` hashes and
what ``tests/test_layers.py`` checks the layering on.
"""

from __future__ import annotations

import ast
from pathlib import Path

PACKAGE_NAME = "medaextra"

_PARSED: dict[str, tuple[tuple, list]] = {}  # path -> ((size, mtime_ns, inode, device), imports)


def package_folder() -> Path:
    """The folder of the running package."""
    return Path(__file__).resolve().parent


def module_name(path: Path, package: Path) -> str:
    """``medaextra.x.y`` of a source file under ``package`` (the package folder)."""
    parts = list(Path(path).relative_to(package.parent).with_suffix("").parts)
    if parts[-1] == "__init__":
        parts = parts[:-1]
    return ".".join(parts)


def module_path(module: str, package: Path) -> Path | None:
    """The source file of ``module`` under ``package`` (a module file or a package's ``__init__.py``), or None."""
    parts = module.split(".")
    if parts[0] != package.name:
        return None
    where = package.parent.joinpath(*parts)
    for path in (where.with_suffix(".py"), where / "__init__.py"):
        if path.is_file():
            return path
    return None


def _resolve(mod: str, name: str, package: Path) -> str:
    """``from mod import name``: the module ``mod.name`` when it is one, else ``mod``."""
    sub = f"{mod}.{name}"
    return sub if module_path(sub, package) is not None else mod


def tree_imports(tree: ast.AST, package: Path, module: str | None = None,
                 is_package: bool = False) -> list[tuple[str, int, bool]]:
    """(imported module of ``package``, line, inside a function or class) for every import in ``tree``.

    ``module`` is the name of the module the code belongs to (``is_package`` for an ``__init__``),
    to resolve relative imports; without it (a notebook's code) relative imports are skipped.
    """
    top = {id(n) for n in getattr(tree, "body", ())}
    out = []
    for node in ast.walk(tree):
        nested = id(node) not in top
        if isinstance(node, ast.Import):
            out += [(a.name, node.lineno, nested) for a in node.names if a.name.split(".")[0] == package.name]
        elif isinstance(node, ast.ImportFrom):
            if node.level:  # relative import: resolve against this module's package
                if module is None:
                    continue
                parts = module.split(".")
                base = parts[: len(parts) - node.level + is_package]
                mod = ".".join(base + ([node.module] if node.module else []))
            else:
                mod = node.module or ""
            if mod.split(".")[0] != package.name:
                continue
            out += [(_resolve(mod, a.name, package), node.lineno, nested) for a in node.names]
    return out


def imports(path: Path, package: Path) -> list[tuple[str, int, bool]]:
    """(imported module, line, inside a function) for every import of ``package`` in the file ``path``.

    Parsed once per process while the file's size, modification time and inode are unchanged.

    Raises
    ------
    SyntaxError
        The file is not valid Python (the message names it).
    """
    path = Path(path)
    st = path.stat()
    sig = (st.st_size, st.st_mtime_ns, st.st_ino, st.st_dev, str(package))
    memo = _PARSED.get(str(path))
    if memo is not None and memo[0] == sig:
        return memo[1]
    tree = ast.parse(path.read_bytes(), filename=str(path))
    out = tree_imports(tree, package, module_name(path, package), path.name == "__init__.py")
    _PARSED[str(path)] = (sig, out)
    return out


def graph(package: Path) -> dict[str, list[tuple[str, int, bool]]]:
    """Every module of ``package`` with its imports (:func:`imports`)."""
    return {module_name(p, package): imports(p, package) for p in sorted(package.rglob("*.py"))
            if "__pycache__" not in p.parts}


def closure(modules, package: Path | None = None) -> dict[str, Path]:
    """The modules ``modules`` import, transitively, with themselves and every package ``__init__``
    on their way (by module name, with its source file).

    Parameters
    ----------
    modules : str or iterable of str
        Module names of ``package`` (``"medaextra.experiments.selforg"``).
    package : path, optional
        The package folder; default the running package.

    Raises
    ------
    ValueError
        A name in ``modules`` is not a module of ``package``.
    """
    package = package_folder() if package is None else Path(package)
    todo = []
    for name in [modules] if isinstance(modules, str) else modules:
        if not isinstance(name, str) or module_path(name, package) is None:
            raise ValueError(f"closure: module {name!r} is not a module of {package.name} ({package})")
        todo.append(name)
    found: dict[str, Path] = {}
    while todo:
        name = todo.pop()
        if name in found:
            continue
        path = module_path(name, package)
        if path is None:  # an import that names no module (it would fail when run): nothing to hash
            continue
        found[name] = path
        parts = name.split(".")
        todo += [".".join(parts[:i]) for i in range(1, len(parts))]  # the packages Python executes first
        todo += [dep for dep, _, _ in imports(path, package)]
    return dict(sorted(found.items()))
