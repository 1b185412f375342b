"""One execution of every notebook per ``make test``: nbval's run, shared with the test build of the book.

As a pytest plugin (``-p tests.nbshare --nb-share DIR``, beside ``--nbval-lax``) it writes, for each
notebook whose every code cell passed, the notebook with the outputs nbval's kernel produced into
``DIR/<name>.ipynb``, and ``DIR/manifest.json``: what the outputs depend on besides the notebook's own
code (the package's result fingerprint and the ``MEDAEXTRA_*`` environment) and the sha256 of every
notebook file written (under ``notebooks``; the manifest is completed when the session ends, with the
xdist workers' notebooks).

As a script (``python tests/nbshare.py seed DIR CACHE``) it adds those notebooks to the Jupyter cache
``CACHE`` that the book build reads (``execute_notebooks: cache``), so the build takes their outputs
instead of executing them again. Nothing is added when the manifest does not match this checkout and
environment, or cannot be read (not JSON, say: a message, nothing seeded); a notebook file that the
manifest does not list with its sha256 (one copied in, edited, or left from another run) is not added.
A notebook whose code changed since nbval ran does not match its cache entry (the cache keys a
notebook by its code cells) and is executed by the build as usual. Either way the build shows
outputs of the code as it is.

The outputs are those nbval's kernel sent, with each cell's streams merged per name, as the build
merges them too (MyST-NB's ``merge_streams``).
"""

from __future__ import annotations

import copy
import hashlib
import json
import re
import os
import sys
import tempfile
from pathlib import Path

import pytest

MANIFEST = "manifest.json"
ENV_KEYS = ("MEDAEXTRA_FAST", "MEDAEXTRA_KIEL_DIR", "MEDAEXTRA_CACHE_DIR", "MEDAEXTRA_LIVE")


def conditions() -> dict:
    """What a notebook's outputs depend on besides its code: the result fingerprint of the package,
    its data and the lock file, and the ``MEDAEXTRA_*`` environment."""
    from medaextra.cache import code_fingerprint

    root = Path(__file__).resolve().parent.parent
    return {"fingerprint": code_fingerprint(root), "env": {k: os.environ.get(k) for k in ENV_KEYS}}


def _write_atomic(path: Path, text: str) -> None:
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=".tmp")
    try:
        with os.fdopen(fd, "w", encoding="utf-8", newline="") as fh:
            fh.write(text)
        os.chmod(tmp, 0o644)
        os.replace(tmp, path)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise


class Harvest:
    """Collects each cell's outputs from nbval's items; writes the notebooks that passed at the end."""

    def __init__(self, out: Path):
        self.out = out
        self.notebooks: dict[str, object] = {}  # path -> nbval's parsed notebook
        self.outputs: dict[str, dict[int, list]] = {}
        self.seconds: dict[str, float] = {}
        self.failed: set[str] = set()
        self.written: dict[str, str] = {}  # notebook file name -> sha256 of the bytes written
        self.conditions: dict | None = None

    def pytest_sessionstart(self, session) -> None:
        if not hasattr(session.config, "workerinput"):  # the controller (or a run without xdist)
            self.out.mkdir(parents=True, exist_ok=True)
            self.conditions = conditions()
            self._write_manifest()  # no notebooks yet: a run that stops half-way shares nothing

    def _write_manifest(self) -> None:
        manifest = {**self.conditions, "notebooks": dict(sorted(self.written.items()))}
        _write_atomic(self.out / MANIFEST, json.dumps(manifest, indent=1, sort_keys=True))

    @pytest.hookimpl(optionalhook=True)  # an xdist hook: absent without xdist
    def pytest_testnodedown(self, node, error) -> None:  # xdist controller: a worker's notebooks
        self.written.update(getattr(node, "workeroutput", {}).get("nbshare", {}))

    def pytest_runtest_makereport(self, item, call) -> None:
        if not (hasattr(item, "cell_num") and hasattr(item.parent, "nb")):
            return
        path = str(item.parent.path)
        self.notebooks.setdefault(path, item.parent.nb)
        if call.excinfo is not None:
            self.failed.add(path)
        elif call.when == "call":
            self.outputs.setdefault(path, {})[item.cell_num] = copy.deepcopy(item.test_outputs or [])
            self.seconds[path] = self.seconds.get(path, 0.0) + call.duration

    def pytest_sessionfinish(self, session, exitstatus) -> None:
        import nbformat

        self.out.mkdir(parents=True, exist_ok=True)
        for path, nb in self.notebooks.items():
            outs = self.outputs.get(path, {})
            code = [c for c in nb.cells if c.cell_type == "code"]
            if path in self.failed or len(outs) != len(code):
                continue  # a cell failed or did not run: the build executes this notebook itself
            done = copy.deepcopy(nb)
            count = 0
            for cell in done.cells:
                if cell.cell_type != "code":
                    continue
                cell.outputs = [nbformat.from_dict(dict(o)) for o in outs[count]]
                count += 1
                cell.execution_count = count
                for o in cell.outputs:
                    if o.get("output_type") == "execute_result":
                        o["execution_count"] = count
            done.metadata["nbshare"] = {"source": path, "execution_seconds": round(self.seconds.get(path, 0.0), 3)}
            text = nbformat.writes(done)
            _write_atomic(self.out / Path(path).name, text)
            self.written[Path(path).name] = hashlib.sha256(text.encode("utf-8")).hexdigest()
        if hasattr(session.config, "workerinput"):  # an xdist worker: the controller writes the manifest
            session.config.workeroutput["nbshare"] = dict(self.written)
        elif self.conditions is not None:
            self._write_manifest()


def pytest_addoption(parser) -> None:
    parser.addoption("--nb-share", metavar="DIR", default=None,
                     help="write each notebook that passed, with nbval's outputs, into DIR (tests/nbshare.py)")


def pytest_configure(config) -> None:
    out = config.getoption("--nb-share")
    if out:
        config.pluginmanager.register(Harvest(Path(out).resolve()), "nbshare-harvest")


def seed(share: Path, cache_path: Path, sources: Path) -> list[str]:
    """Add the shared notebooks to the Jupyter cache at ``cache_path``; return their names.

    Only when ``share``'s manifest matches :func:`conditions` now, and only notebooks whose source
    (under ``sources``) still exists.
    """
    import nbformat
    from jupyter_cache import get_cache
    from jupyter_cache.base import CacheBundleIn

    manifest = share / MANIFEST
    if not manifest.is_file():
        return []
    try:
        recorded = json.loads(manifest.read_text(encoding="utf-8"))
    except (OSError, UnicodeDecodeError, ValueError, RecursionError) as exc:
        print(f"nbshare: {manifest} cannot be read ({type(exc).__name__}: {str(exc)[:120]}): "
              "the build executes every notebook", file=sys.stderr)
        return []
    digests = recorded.get("notebooks") if isinstance(recorded, dict) else None
    if (not isinstance(digests, dict)
            or not all(isinstance(k, str) and isinstance(v, str) and re.fullmatch(r"[0-9a-f]{64}", v)
                       for k, v in digests.items())):
        print(f"nbshare: {manifest} does not list the notebooks nbval wrote (their sha256): "
              "the build executes every notebook", file=sys.stderr)
        return []
    if {k: v for k, v in recorded.items() if k != "notebooks"} != conditions():
        print(f"nbshare: {share} was executed under other code or settings: the build executes every notebook",
              file=sys.stderr)
        return []
    cache = get_cache(str(cache_path))
    added = []
    for path in sorted(share.glob("*.ipynb")):
        source = sources / path.name
        if not source.is_file():
            continue
        try:
            data = path.read_bytes()
        except OSError as exc:
            print(f"nbshare: {path} cannot be read ({exc.strerror or exc}): the build executes it", file=sys.stderr)
            continue
        if digests.get(path.name) != hashlib.sha256(data).hexdigest():
            why = "is not listed in" if path.name not in digests else "differs from what nbval wrote, says"
            print(f"nbshare: {path} {why} {MANIFEST}: the build executes it", file=sys.stderr)
            continue
        try:
            nb = nbformat.reads(data.decode("utf-8"), as_version=4)
        except Exception as exc:  # noqa: BLE001 - listed and intact, yet not a notebook nbformat reads
            print(f"nbshare: {path} is not a notebook ({type(exc).__name__}): the build executes it", file=sys.stderr)
            continue
        meta = nb.metadata.pop("nbshare", {})
        cache.cache_notebook_bundle(
            CacheBundleIn(nb, str(source.resolve()), data={"execution_seconds": meta.get("execution_seconds")}),
            check_validity=False, overwrite=True)
        added.append(path.name)
    return added


def main(argv: list[str]) -> int:
    if len(argv) != 4 or argv[0] != "seed":
        print("usage: python tests/nbshare.py seed SHARE_DIR CACHE_DIR NOTEBOOK_DIR", file=sys.stderr)
        return 2
    share, cache_path, sources = (Path(a) for a in argv[1:])
    added = seed(share, cache_path, sources)
    print(f"nbshare: {len(added)} notebook(s) from nbval's run go into the build without executing again"
          + (f" ({', '.join(added)})" if added else ""))
    return 0


if __name__ == "__main__":
    sys.path.insert(0, str(Path(__file__).resolve().parent.parent))
    raise SystemExit(main(sys.argv[1:]))
