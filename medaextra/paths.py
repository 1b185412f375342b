"""Where things are and how files are written: the repository's data folders and atomic writes.

:func:`atomic_target` gives a temporary path beside the destination and moves it into place only
when the block completes, so a failed or interrupted write leaves the old file (or nothing) behind;
:func:`check_output` refuses an existing file unless overwriting is allowed.
"""

from __future__ import annotations

import os
import stat
import tempfile
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path


class OutputError(ValueError):
    """An output path that cannot or must not be written; the message names the path."""


def check_output(path: Path | str, overwrite: bool = True, probe: bool = True) -> Path:
    """Check that ``path`` can be written (atomically) without destroying anything; return it.

    ``probe`` also creates and removes a file in the folder, to find a folder that takes no new files.

    Raises
    ------
    OutputError
        The path is a directory, a symbolic link or another non-regular file (device, FIFO,
        socket); it exists and ``overwrite`` is False; its folder is missing or does not accept
        new files.
    """
    path = Path(path)
    try:
        st = os.lstat(path)
    except FileNotFoundError:
        st = None
    except OSError as exc:
        raise OutputError(f"{path}: cannot be inspected ({exc.strerror or exc})") from None
    if st is not None:
        if stat.S_ISLNK(st.st_mode):
            raise OutputError(f"{path}: is a symbolic link; refusing to replace it (write to its target instead)")
        if stat.S_ISDIR(st.st_mode):
            raise OutputError(f"{path}: is a directory, not a file")
        if not stat.S_ISREG(st.st_mode):
            raise OutputError(f"{path}: is not a regular file (a device, FIFO or socket); refusing to replace it")
        if not overwrite:
            raise OutputError(f"{path}: already exists (overwrite it with --force)")
    parent = path.parent
    if not parent.is_dir():
        raise OutputError(f"{parent}: no such directory")
    if not probe:
        return path
    try:
        fd, probe = tempfile.mkstemp(dir=parent, prefix=f".{path.name}.", suffix=".probe")
    except OSError as exc:
        raise OutputError(f"{parent}: cannot write into this folder ({exc.strerror or exc})") from None
    os.close(fd)
    os.unlink(probe)
    return path


def check_named(path: str | None, option: str) -> str | None:
    """``path`` unless it is empty (or blank): an output named by ``option`` must name a file (None passes)."""
    if path is not None and not str(path).strip():
        raise OutputError(f"{option} = {path!r} is invalid: an empty path (name a file)")
    return path


def check_distinct(paths: dict[str, str | None]) -> None:
    """Refuse two outputs (option -> path; None passes) that name one file, compared after resolving
    links and ``..``: one would replace the other."""
    seen: dict[Path, str] = {}
    for option, path in paths.items():
        if path is None:
            continue
        key = Path(path).expanduser().resolve()
        if key in seen:
            raise OutputError(f"{seen[key]} and {option} name the same file ({path!r}): one would replace the other")
        seen[key] = option


@contextmanager
def atomic_target(path: Path | str, overwrite: bool = True) -> Iterator[Path]:
    """Yield a temporary path beside ``path``; on success it is renamed onto ``path`` (mode 0644).

    The target is checked first (:func:`check_output`): a directory, symbolic link, device or FIFO is
    never replaced, and an existing file only with ``overwrite``. If the body raises, the temporary
    file is removed and ``path`` is untouched.
    """
    path = check_output(path, overwrite, probe=False)
    try:
        fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=".tmp")
    except OSError as exc:
        raise OutputError(f"{path.parent}: cannot write into this folder ({exc.strerror or exc})") from None
    os.close(fd)
    try:
        yield Path(tmp)
        os.chmod(tmp, 0o644)
        os.replace(tmp, path)
    except BaseException:
        if os.path.exists(tmp):
            os.unlink(tmp)
        raise


DATA_DIR: Path = Path(__file__).resolve().parent.parent / "data"


SYNTHETIC_DIR: Path = Path(__file__).resolve().parent.parent / "data" / "kiel" / "synthetic"
"""Where the shipped stand-in lives (relative to the source tree)."""


def repository_root() -> Path:
    """The folder that holds this package's source tree (the repository root in a checkout)."""
    return Path(__file__).resolve().parent.parent
