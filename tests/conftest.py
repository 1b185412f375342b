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
