"""What the environment sets: fast mode, the Kiel folder, the result cache, the workers and the scheduler."""

import re
from pathlib import Path

from medaextra import settings


def test_cache_dir_follows_the_environment_and_the_mode(monkeypatch, tmp_path):
    monkeypatch.setenv(settings.CACHE_ENV, str(tmp_path / "c"))
    assert settings.default_cache_dir() == tmp_path / "c"
    monkeypatch.setenv(settings.CACHE_ENV, "")
    monkeypatch.setenv(settings.FAST_ENV, "1")
    assert settings.default_cache_dir().parts[-2:] == (".cache", "test")
    monkeypatch.setenv(settings.FAST_ENV, "0")
    assert settings.default_cache_dir().parts[-2:] == (".cache", "book")
    assert isinstance(settings.default_cache_dir(), Path)


def test_perturbation_is_read_and_checked(monkeypatch):
    import pytest

    monkeypatch.delenv(settings.PERTURB_ENV, raising=False)
    assert settings.perturbation() == 0.0
    for raw, value in (("", 0.0), (" 1e-9 ", 1e-9), ("0", 0.0), ("1e-3", 1e-3)):
        assert settings.perturbation({settings.PERTURB_ENV: raw}) == value
    for raw in ("-1e-9", "0.01", "nan", "inf", "tiny", "1e-9,2"):
        with pytest.raises(ValueError, match=f"MEDAEXTRA_PERTURB={raw!r} is invalid"):
            settings.perturbation({settings.PERTURB_ENV: raw})


def test_perturbed_is_seeded_relative_and_off_by_default(monkeypatch):
    import numpy as np

    a = np.array([[1.0, -2.0], [0.0, 40.0]])
    monkeypatch.delenv(settings.PERTURB_ENV, raising=False)
    assert settings.perturbed(a, "x") is a
    monkeypatch.setenv(settings.PERTURB_ENV, "1e-9")
    b, again, other = settings.perturbed(a, "x"), settings.perturbed(a, "x"), settings.perturbed(a, "y")
    assert np.array_equal(b, again) and not np.array_equal(b, other)  # seeded per stream
    rel = np.abs(b - a)[a != 0] / np.abs(a[a != 0])
    assert 0 < rel.max() < 1e-8 and b[1, 0] == 0.0  # relative: a zero stays zero
    c = settings.perturbed(a, "x", scale=1.0)
    assert c[1, 0] != 0.0 and np.abs(c - a).max() < 1e-8


def test_a_perturbation_changes_a_walk_and_keys_the_cache(monkeypatch):
    import numpy as np

    from medaextra.cache import code_fingerprint
    from medaextra.control.presets import preset
    from medaextra.experiments.walk import walk

    monkeypatch.delenv(settings.PERTURB_ENV, raising=False)
    base_fp = code_fingerprint()
    plain = walk(preset("selforg", alpha=0.03), seconds=3.0, seed=1)
    monkeypatch.setenv(settings.PERTURB_ENV, "1e-9")
    assert code_fingerprint() != base_fp
    moved = walk(preset("selforg", alpha=0.03), seconds=3.0, seed=1)
    monkeypatch.setenv(settings.PERTURB_ENV, "2e-9")
    assert code_fingerprint() not in (base_fp,)
    diff = np.abs(moved["cpg"] - plain["cpg"]).max()
    assert 0 < diff < 0.5  # another trajectory, of the same walk
    assert moved.t.shape == plain.t.shape


def test_jobs_is_read_and_checked(monkeypatch):
    import pytest

    monkeypatch.delenv(settings.JOBS_ENV, raising=False)
    assert settings.jobs() is None  # unset: the cores (medaextra.workers.default_jobs)
    for raw, value in (("", None), ("  ", None), ("1", 1), (" 3 ", 3), ("1024", 1024)):
        assert settings.jobs({settings.JOBS_ENV: raw}) == value
    for raw in ("0", "-1", "abc", "2.5", "1025", "1e3", "+2", "²"):
        with pytest.raises(ValueError, match=re.escape(f"MEDAEXTRA_JOBS={raw!r} is invalid: use a whole number")):
            settings.jobs({settings.JOBS_ENV: raw})


def test_dask_scheduler_is_read_and_checked(monkeypatch):
    import pytest

    monkeypatch.delenv(settings.DASK_ENV, raising=False)
    assert settings.dask_scheduler() is None  # unset: worker processes
    for raw, value in (("", None), (" ", None), ("local", "local"), (" Local ", "local"),
                       ("tcp://127.0.0.1:8786", "tcp://127.0.0.1:8786"), ("scheduler:8786", "scheduler:8786"),
                       ("tls://dask.example.org:8786", "tls://dask.example.org:8786"),
                       ("tcp://[::1]:8786", "tcp://[::1]:8786")):
        assert settings.dask_scheduler({settings.DASK_ENV: raw}) == value
    for raw in ("tcp://host", "http://host:8786", "tcp://host:0", "tcp://host:99999", "two words:1", "yes",
                "inproc://10.0.0.1/1/1"):
        with pytest.raises(ValueError, match=re.escape(f"MEDAEXTRA_DASK={raw!r} is invalid: use 'local' or a Dask")):
            settings.dask_scheduler({settings.DASK_ENV: raw})
