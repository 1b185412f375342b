"""A chapter's cells in the build's log: which cell a notebook is on, and how long each took.

``make book`` runs every chapter in a Jupyter kernel that MyST-NB starts; MyST-NB itself logs only
"Executing notebook" for each chapter, then nothing until it is done (chapter 12 takes about half an
hour). With ``MEDAEXTRA_PROGRESS=1`` (:data:`medaextra.settings.PROGRESS_ENV`; the Makefile sets it for
its book builds) the kernel writes two lines per code cell to the build's log::

    medaextra: cell 7 starts: pulsed = {name: C.phase_response(...
    medaextra: cell 7 took 76.3 s

They go to the kernel's own standard error, the terminal or log the build writes to, never into the
cell's outputs: the book's pages stay as they were, and a build that fails on warnings (``-W``) does not
see them. :mod:`medaextra.notebook` turns this on when a chapter imports it.
"""

from __future__ import annotations

import io
import os
import sys
import time

PREFIX: str = "medaextra: cell"
"""How every line this module writes begins."""

SHOWN_CHARS: int = 70
"""How much of a cell's first line the start line shows."""


def build_log_fd() -> int | None:
    """The file descriptor of the build's own standard error, or None if there is none to write to.

    In a Jupyter kernel, ``sys.stderr`` sends what it is given into the running cell's output and has
    the process's standard error redirected there as well; its ``fileno()`` is the copy of the original
    standard error that the kernel kept, which reaches the terminal or log only. Outside a kernel it is
    the process's standard error itself.
    """
    try:
        return sys.stderr.fileno()
    except (AttributeError, OSError, ValueError, io.UnsupportedOperation):
        return None


def first_line(source: str, width: int = SHOWN_CHARS) -> str:
    """A cell's first non-empty line, cut to ``width`` characters (``...`` where cut)."""
    line = next((s.strip() for s in source.splitlines() if s.strip()), "")
    return line if len(line) <= width else line[: width - 3] + "..."


class CellLog:
    """Pre- and post-run hooks for an IPython shell that write a start and an end line per cell, numbered
    in the order the cells run from the one that registered the hooks, counted as cell 1 (a chapter's
    set-up cell, its first code cell: the numbers are the chapter's code cells, top to bottom).

    Parameters
    ----------
    write : callable taking a str, optional
        Where each line goes (default: :func:`build_log_fd`, as bytes; nowhere if that is None).
    clock : callable returning seconds, optional
        Default :func:`time.perf_counter`.
    """

    def __init__(self, write=None, clock=time.perf_counter):
        self.write = write or _write_to_build_log
        self.clock = clock
        self.cell = 0
        self.start: float | None = None

    def pre_run_cell(self, info) -> None:
        """IPython's ``pre_run_cell`` event (``info.raw_cell``: the cell's source)."""
        self.cell += 1
        self.start = self.clock()
        self.write(f"{PREFIX} {self.cell} starts: {first_line(getattr(info, 'raw_cell', '') or '')}\n")

    def post_run_cell(self, result) -> None:
        """IPython's ``post_run_cell`` event: the cell's time, and whether it raised."""
        if self.start is None:
            return
        failed = not getattr(result, "success", True)
        self.write(f"{PREFIX} {self.cell} took {self.clock() - self.start:.1f} s{' (it raised)' if failed else ''}\n")
        self.start = None

    def register(self, shell) -> CellLog:
        """Add both hooks to ``shell`` (``shell.events.register``); returns self."""
        shell.events.register("pre_run_cell", self.pre_run_cell)
        shell.events.register("post_run_cell", self.post_run_cell)
        return self


def _write_to_build_log(line: str) -> None:
    fd = build_log_fd()
    if fd is not None:
        try:
            os.write(fd, line.encode("utf-8", "replace"))
        except OSError:  # a closed log loses its progress lines, never the chapter
            pass


_REGISTERED: dict[int, CellLog] = {}


def log_cells(shell=None) -> CellLog | None:
    """Register a :class:`CellLog` on ``shell`` (default: the running IPython shell) once; None outside
    IPython. Call it from a running cell (a chapter's set-up cell, importing :mod:`medaextra.notebook`):
    that cell is cell 1, its time counted from the call."""
    if shell is None:
        try:
            from IPython import get_ipython
        except ImportError:  # pragma: no cover - IPython comes with Jupyter
            return None
        shell = get_ipython()
        if shell is None:
            return None
    if id(shell) not in _REGISTERED:
        log = CellLog().register(shell)
        log.cell, log.start = 1, log.clock()  # the cell running now is cell 1, and ends with a line too
        _REGISTERED[id(shell)] = log
    return _REGISTERED[id(shell)]
