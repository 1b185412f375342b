"""Shared test set-up: headless matplotlib, repository paths, a local Dask cluster."""

import os
from pathlib import Path

import pytest

os.environ.setdefault("MPLBACKEND", "Agg")

ROOT = Path(__file__).resolve().parent.parent


def pytest_configure(config):
    # registered here, not in pyproject.toml: the result cache's fingerprint covers pyproject.toml
    config.addinivalue_line("markers", "slow: takes seconds (simulations, servers); `make check` skips it")


@pytest.fixture(scope="session")
def root() -> Path:
    """The repository root."""
    return ROOT


@pytest.fixture(autouse=True)
def _close_figures():
    yield
    import matplotlib.pyplot as plt

    plt.close("all")


@pytest.fixture(scope="session")
def dask_cluster():
    """A local Dask cluster of two worker processes of one thread each (for the tests that send seeds to
    a scheduler)."""
    import distributed
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                                  dashboard_address="127.0.0.1:0") as cluster:  # any free port, not 8787
        yield cluster


class PoolStarted(Exception):
    """Raised by :func:`pool_sizes`' stand-in pool instead of starting workers."""


@pytest.fixture
def pool_sizes(monkeypatch) -> tuple[list[int], type]:
    """``(sizes, PoolStarted)``: the sizes of the worker pools asked for (filled in call order), and the
    exception the stand-in pool raises instead of starting one. The machine has 4 cores; MEDAEXTRA_JOBS
    and MEDAEXTRA_DASK are unset."""
    from medaextra import workers

    sizes: list[int] = []

    def pool(jobs):
        sizes.append(jobs)
        raise PoolStarted

    monkeypatch.setattr(workers, "_pool", pool)
    monkeypatch.setattr(workers, "available_cores", lambda: 4)
    monkeypatch.delenv("MEDAEXTRA_DASK", raising=False)
    monkeypatch.delenv("MEDAEXTRA_JOBS", raising=False)
    return sizes, PoolStarted


def copy_repo(tmp_path: Path) -> Path:
    """A copy of the package, its data and lock file under ``tmp_path / "repo"`` (for fingerprint tests)."""
    import shutil

    dst = tmp_path / "repo"
    shutil.copytree(ROOT / "medaextra", dst / "medaextra", ignore=shutil.ignore_patterns("__pycache__"))
    shutil.copytree(ROOT / "data", dst / "data")
    for name in ("requirements.txt", "pyproject.toml"):
        shutil.copy(ROOT / name, dst / name)
    return dst
