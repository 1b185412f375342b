"""Shared test set-up: headless matplotlib, repository paths."""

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
