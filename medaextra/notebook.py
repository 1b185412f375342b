"""Glue between the package and the book's notebooks: fast mode, glued numbers, environment.

Notebooks call these helpers so that they stay short and behave the same in JupyterLab, under
nbval and in the book build.
"""

from __future__ import annotations

import base64
import os
import platform
import subprocess
import sys
from collections.abc import Mapping
from importlib.metadata import PackageNotFoundError, version
from pathlib import Path

import numpy as np
import pandas as pd

from medaextra.paths import repository_root
from medaextra.progress import log_cells
from medaextra.settings import FAST_ENV, fast_mode, progress_mode

REPORTED_PACKAGES: tuple[str, ...] = (
    "medaextra", "numpy", "pandas", "matplotlib", "pybullet", "jupyter-book", "sphinx",
    "myst-nb", "nbval", "pytest", "jupyterlab", "ipykernel",
)


if progress_mode():  # the book build's log shows which cell each chapter is on (medaextra.progress)
    log_cells()


_FAILED_CLAIMS: list[str] = []
"""The claims of this kernel's chapter that failed so far (:func:`claim` records, :func:`check_claims`
reports and clears)."""


def claim(holds, text: str, full_only: bool = False) -> bool:
    """Check a claim the chapter's prose makes about its own results; a failing claim fails the build.

    A failing claim does not stop the chapter: it is written to standard error (a warning, and so an
    error, in the book build) and recorded, and the chapter's last cell, :func:`check_claims`, raises
    naming every claim that failed. So one run shows all of a chapter's failing claims, not only the
    first.

    ``full_only`` marks a claim that only the full-length runs can support: it is checked in the full
    build (``make book``, which CI runs on every landing) and skipped in fast mode, where the runs are
    too short.

    Returns
    -------
    bool
        Whether the claim held (True for a ``full_only`` claim in fast mode).
    """
    if full_only and fast_mode():
        return True
    if bool(holds):
        return True
    message = f"the chapter claims that {text}, but its own numbers do not show it"
    _FAILED_CLAIMS.append(message)
    print(f"claim failed: {message}", file=sys.stderr, flush=True)
    return False


def check_claims() -> None:
    """Raise if any :func:`claim` of this chapter failed, naming all of them (the chapter's last cell).

    Raises
    ------
    AssertionError
        Listing every failed claim, one a line.
    """
    failed, _FAILED_CLAIMS[:] = list(_FAILED_CLAIMS), []
    if failed:
        raise AssertionError(f"{len(failed)} claim(s) of this chapter failed:\n- " + "\n- ".join(failed))


def glue(name: str, value, fmt: str | None = None):
    """Store ``value`` under ``name`` for ``{glue:}`` references in the book's prose.

    With ``fmt`` the value is glued as formatted text (``format(value, fmt)``), so prose shows
    exactly the digits intended. Outside a notebook build (no myst_nb) it only returns the value.
    """
    shown = format(value, fmt) if fmt is not None else value
    try:
        from myst_nb import glue as _glue
    except ImportError:  # pragma: no cover - myst_nb ships with the book extra
        return value
    _glue(name, shown, display=False)
    return value


def glue_all(values: dict) -> None:
    """:func:`glue` each ``name: value`` or ``name: (value, fmt)`` of ``values``."""
    for name, value in values.items():
        glue(name, *value) if isinstance(value, tuple) else glue(name, value)


def glue_fields(values, formats: dict[str, str | None]) -> None:
    """:func:`glue` each name of ``formats`` with its value in ``values`` (a mapping, or an object whose
    attribute it is) in the format given: ``glue_fields(numbers, {"tau_thesis": ".2f"})``. A value that is
    a list, tuple or array (numbers per leg or per segment) is glued as :func:`joined` text in that format.
    A chapter glues a record of named numbers from the package this way, the names and formats visible.
    """
    for name, fmt in formats.items():
        value = values[name] if isinstance(values, Mapping) else getattr(values, name)
        if isinstance(value, (list, tuple, np.ndarray)) and fmt is not None:
            glue(name, joined(value, fmt))
        else:
            glue(name, value, fmt)


def joined(values, fmt: str = ".0f", sep: str = " / ") -> str:
    """Each of ``values`` formatted with ``fmt``, joined by ``sep``: ``joined([1.23, 4.5], ".1f")`` is
    ``"1.2 / 4.5"`` (per-leg or per-segment numbers in one glued phrase)."""
    return sep.join(format(v, fmt) for v in values)


def span(values, fmt: str = ".3f", sep: str = "-") -> str:
    """The smallest and largest of ``values``, formatted with ``fmt`` and joined by ``sep``:
    ``span([0.2, 0.15, 0.31], ".2f")`` is ``"0.15-0.31"``."""
    values = np.asarray(values, float)
    return f"{format(values.min(), fmt)}{sep}{format(values.max(), fmt)}"


UNIT_SUFFIXES: tuple[tuple[str, str], ...] = (
    ("_m_s", "m/s"), ("_bl_s", "BL/s"), ("_deg_s", "deg/s"), ("_mm", "mm"), ("_ms", "ms"), ("_nm", "N m"),
    ("_deg", "deg"), ("_kg", "kg"), ("_px", "px"), ("_m", "m"), ("_s", "s"), ("_n", "N"),
)
"""Column-name endings of the package's records and the unit each stands for (longest first)."""


def readable_name(name) -> str:
    """A record's field name as a table header: ``forward_speed_m_s`` -> ``forward speed [m/s]``
    (:data:`UNIT_SUFFIXES`), other underscores spaces."""
    name = str(name)
    for suffix, unit in UNIT_SUFFIXES:
        if name.endswith(suffix) and len(name) > len(suffix):
            return f"{name[: -len(suffix)].replace('_', ' ')} [{unit}]"
    return name.replace("_", " ")


def readable(frame: pd.DataFrame) -> pd.DataFrame:
    """``frame`` with its column names written for readers (:func:`readable_name`).

    The package's records name their fields in snake case with a unit suffix; as table headers such
    names cannot wrap, so a table of several of them is wider than the page column. With spaces the
    headers wrap and the table fits.
    """
    return frame.rename(columns=readable_name)


def git_commit(root: Path | None = None) -> str:
    """The checked-out commit (with ``-dirty`` if the tree has changes), or ``"unknown"``."""
    root = root or repository_root()
    try:
        head = subprocess.run(["git", "rev-parse", "HEAD"], cwd=root, capture_output=True,
                              text=True, check=True, timeout=10).stdout.strip()
        dirty = subprocess.run(["git", "status", "--porcelain", "--untracked-files=no"], cwd=root,
                               capture_output=True, text=True, check=True, timeout=10).stdout.strip()
    except (OSError, subprocess.SubprocessError):
        return "unknown"
    return head + ("-dirty" if dirty else "")


def environment_report(packages: tuple[str, ...] = REPORTED_PACKAGES) -> pd.DataFrame:
    """Python, platform, package versions and git commit, one row each (for the appendix)."""
    rows = [("python", platform.python_version()), ("platform", platform.platform()),
            ("executable", sys.executable), ("git commit", git_commit())]
    for pkg in packages:
        try:
            rows.append((pkg, version(pkg)))
        except PackageNotFoundError:
            rows.append((pkg, "not installed"))
    return pd.DataFrame(rows, columns=["item", "value"]).set_index("item")


CHECK_MARKER = "# NBVAL_CHECK_OUTPUT"
"""First-line marker of a cell whose output is a committed reference that nbval compares."""


def keeps_output(cell: dict) -> bool:
    """Whether a notebook cell is one whose output is kept as an nbval reference."""
    source = cell.get("source", "")
    if isinstance(source, list):
        source = "".join(source)
    return cell.get("cell_type") == "code" and CHECK_MARKER in source


def strip_outputs(nb: dict) -> dict:
    """Remove outputs and execution counts from every code cell except reference cells (in place)."""
    for cell in nb.get("cells", []):
        if cell.get("cell_type") != "code":
            continue
        cell.get("metadata", {}).pop("execution", None)  # nbclient's timing stamps: churn, not content
        if not keeps_output(cell):
            cell["execution_count"] = None
            cell["outputs"] = []
        # reference cells keep their execution count: nbval treats a cell without one as unrun
    nb.get("metadata", {}).pop("widgets", None)
    return nb


def refresh_reference_outputs(path: Path, timeout: int = 1200) -> int:
    """Execute a notebook in fast mode and keep only the outputs of ``# NBVAL_CHECK_OUTPUT`` cells.

    The notebook file is replaced atomically only after a successful run, so a failing cell leaves
    it untouched. Returns the number of reference cells written.

    Raises
    ------
    ValueError
        The file is not a valid notebook (not JSON, or JSON that is no notebook); the message names it.
    """
    import nbformat
    from nbclient import NotebookClient

    path = Path(path)
    try:
        nb = nbformat.read(path, as_version=4)
        nbformat.validate(nb)
    except (ValueError, KeyError, TypeError, AttributeError, nbformat.ValidationError) as exc:
        # nbformat reports a file that is JSON but no notebook (``{}``) as a schema error, not as bad JSON
        reason = getattr(exc, "message", None) or str(exc)
        raise ValueError(f"{path}: not a Jupyter notebook ({reason.splitlines()[0] if reason else type(exc).__name__})"
                         ) from None
    env_before = os.environ.get(FAST_ENV)
    os.environ[FAST_ENV] = "1"
    try:
        NotebookClient(nb, timeout=timeout, kernel_name="python3",
                       resources={"metadata": {"path": str(path.parent)}}).execute()
    finally:
        if env_before is None:
            os.environ.pop(FAST_ENV, None)
        else:
            os.environ[FAST_ENV] = env_before
    strip_outputs(nb)
    tmp = path.with_suffix(".ipynb.tmp")
    nbformat.write(nb, tmp)
    tmp.replace(path)
    return sum(keeps_output(c) for c in nb.cells)


class VideoClip:
    """A video embedded in a notebook output (``<video>`` with the file inline); ``size_bytes`` is the
    encoded file's size."""

    def __init__(self, html: str, size_bytes: int, result=None):
        self.html, self.size_bytes, self.result = html, size_bytes, result

    def _repr_html_(self) -> str:
        return self.html


def video_settings() -> dict:
    """Frame rate and picture size of the book's videos: smaller and fewer frames in fast mode."""
    return {"fps": 10.0, "width": 256, "height": 144} if fast_mode() else {"fps": 20.0, "width": 384, "height": 224}


def video_html(path: Path | str, width: int | None = None) -> str:
    """An HTML ``<video>`` element with the file embedded (base64), looping, muted, with controls."""
    path = Path(path)
    kind = "mp4" if path.suffix.lower() == ".mp4" else "webm"
    data = base64.b64encode(path.read_bytes()).decode("ascii")
    size = f' width="{width}"' if width else ""
    return (f'<video controls loop muted autoplay playsinline{size}>'
            f'<source src="data:video/{kind};base64,{data}" type="video/{kind}"></video>')


def embed_video(make, *args, **kwargs) -> VideoClip:
    """Run ``make(*args, path=path, **kwargs)`` (it writes a video to ``path``, e.g.
    :func:`medaextra.plots.video.record`) in a temporary folder and return the clip to show; nothing is
    left on disk. So a chapter passes the recorder and its arguments, without a wrapper of its own:
    ``embed_video(record, params, seconds=15.0, **video_settings())``."""
    import tempfile

    with tempfile.TemporaryDirectory() as tmp:
        path = Path(tmp) / "clip.mp4"
        result = make(*args, path=path, **kwargs)
        return VideoClip(video_html(path), path.stat().st_size, result)
