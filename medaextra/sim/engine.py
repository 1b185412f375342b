"""pybullet itself: imported without the banner it writes to the terminal."""

from __future__ import annotations

import os
from contextlib import contextmanager


@contextmanager
def _quiet_fd2():
    """Silence pybullet's banner, which it writes straight to file descriptor 2."""
    try:
        saved = os.dup(2)
    except OSError:  # no fd 2 (some embedded interpreters)
        yield
        return
    devnull = os.open(os.devnull, os.O_WRONLY)
    try:
        os.dup2(devnull, 2)
        yield
    finally:
        os.dup2(saved, 2)
        os.close(saved)
        os.close(devnull)


def import_pybullet():
    """``import pybullet`` without its banner on stderr."""
    with _quiet_fd2():
        import pybullet
    return pybullet
