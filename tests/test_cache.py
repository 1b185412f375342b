"""The result cache cannot lie: keyed by inputs and the fingerprint of the code that computes them, JSON with a
checksum, no pickles."""

import json
import pickle
import re
import shutil
from pathlib import Path

import pytest

from medaextra import cache as C
from medaextra import settings
from medaextra.experiments import selforg as S
from medaextra.experiments.results import SeedResult
from medaextra.imports import closure as closure_of
from tests.conftest import copy_repo

ROOT = Path(__file__).resolve().parent.parent


def _seed_cache(folder):
    """The cache as :func:`medaextra.experiments.selforg.run_seeds` keys it: on the closure of its module."""
    return C.ResultCache(folder, fingerprint=C.closure_fingerprint([S.__name__]))




def test_fingerprint_changes_with_a_package_constant_and_with_shipped_data(tmp_path):
    repo = copy_repo(tmp_path)
    before = C.code_fingerprint(repo)
    assert C.code_fingerprint(repo) == before  # deterministic
    assert before == C.code_fingerprint(ROOT) == C.code_fingerprint()  # the same files, the same fingerprint
    ctl = repo / "medaextra" / "control" / "presets.py"
    text = ctl.read_text()
    assert "SELFORG_ALPHA: float = 0.03" in text
    ctl.write_text(text.replace("SELFORG_ALPHA: float = 0.03", "SELFORG_ALPHA: float = 0.031"))
    changed = C.code_fingerprint(repo)
    assert changed != before
    ctl.write_text(text)
    assert C.code_fingerprint(repo) == before
    (repo / "data" / "derived" / "rbf_corrected.npz").write_bytes(b"other weights")
    assert C.code_fingerprint(repo) != before
    req = repo / "requirements.txt"
    req.write_text(req.read_text().replace("numpy==", "numpy>="))
    assert C.code_fingerprint(repo) not in (before, changed)


def _edit(path: Path, text: str | None = None) -> str:
    """Append a comment to a file (or write ``text`` back); returns what it held before."""
    before = path.read_text()
    path.write_text(before + "\n# an edit\n" if text is None else text)
    return before


def test_a_seed_is_keyed_by_the_code_it_runs_not_by_figures_or_chapters(tmp_path):
    """A self-organization seed's key covers selforg's import closure: the controller, the simulator and the
    gait analysis it runs (medaextra.experiments.selforg imports analysis.footfalls and analysis.gait), not
    the figures, the chapters' helpers, analysis.stats or the notebooks."""
    repo = copy_repo(tmp_path)
    shutil.copytree(ROOT / "notebooks", repo / "notebooks", ignore=shutil.ignore_patterns(".*"))
    inputs = {"params": S.canonical_params(S.Cell(seconds=6.0)), "seed": 1}

    def key(module=S.__name__):
        fp = C.closure_fingerprint([module], root=repo)
        return C.ResultCache(tmp_path / "cache", fingerprint=fp).key(S.CACHE_NAMESPACE, inputs)

    before, rows = key(), key("medaextra.experiments.replicates")
    assert before == _seed_cache(tmp_path / "cache").key(S.CACHE_NAMESPACE, inputs)  # the same files, the same key
    whole = C.ResultCache(tmp_path / "cache", fingerprint=C.code_fingerprint(repo))
    assert before != whole.key(S.CACHE_NAMESPACE, inputs)  # not the whole package's fingerprint
    closure = closure_of([S.__name__])
    assert {"medaextra.analysis.gait", "medaextra.analysis.footfalls", "medaextra.control.controller"} <= set(closure)
    assert not {"medaextra.analysis.stats", "medaextra.plots", "medaextra.notebook"} & set(closure)
    for rel in ("plots/style.py", "plots/selforg.py", "notebook.py", "analysis/stats.py", "cli.py"):
        _edit(repo / "medaextra" / rel)
        assert (key(), key("medaextra.experiments.replicates")) == (before, rows), rel
    _edit(repo / "notebooks" / "09_self_organized_gait.ipynb")
    assert key() == before
    for rel in ("control/controller.py", "analysis/gait.py", "sim/world.py", "experiments/__init__.py"):
        text = _edit(repo / "medaextra" / rel)
        assert key() != before, rel
        _edit(repo / "medaextra" / rel, text)
        assert key() == before, rel
    text = _edit(repo / "medaextra" / "control" / "controller.py")
    assert key("medaextra.experiments.replicates") != rows
    _edit(repo / "medaextra" / "control" / "controller.py", text)
    (repo / "data" / "derived" / "rbf_corrected.npz").write_bytes(b"other weights")  # not source, still an input
    assert key() != before


def test_a_changed_fingerprint_is_a_miss(tmp_path):
    a = C.ResultCache(tmp_path, fingerprint="a" * 64)
    a.put("ns", {"x": 1}, {"value": 1.5})
    assert a.get("ns", {"x": 1}) == {"value": 1.5}
    b = C.ResultCache(tmp_path, fingerprint="b" * 64)
    assert b.get("ns", {"x": 1}) is None  # a different package never sees the old result
    assert a.get("ns", {"x": 2}) is None and a.get("other", {"x": 1}) is None


def test_a_copied_or_moved_entry_is_rejected(tmp_path):
    c = C.ResultCache(tmp_path, fingerprint="f" * 64)
    src = c.put("ns", {"seed": 3}, {"seed": 3, "speed": 0.4})
    dst = c.path("ns", {"seed": 1})
    dst.parent.mkdir(parents=True, exist_ok=True)
    shutil.copy(src, dst)
    with pytest.warns(C.CacheWarning, match="key does not match"):
        assert c.get("ns", {"seed": 1}) is None


def test_an_edited_entry_is_rejected(tmp_path):
    c = C.ResultCache(tmp_path, fingerprint="f" * 64)
    path = c.put("ns", {"seed": 3}, {"seed": 3, "mean_speed_bl_s": 0.4})
    entry = json.loads(path.read_text())
    entry["result"]["mean_speed_bl_s"] = 250
    path.write_text(json.dumps(entry))
    with pytest.warns(C.CacheWarning, match="checksum"):
        assert c.get("ns", {"seed": 3}) is None
    path.write_text(path.read_text()[:40])  # truncated
    with pytest.warns(C.CacheWarning, match="not JSON"):
        assert c.get("ns", {"seed": 3}) is None


class _Boom:
    def __reduce__(self):
        return (Path.touch, (Path(_Boom.marker),))


def test_no_pickle_is_ever_loaded(tmp_path):
    _Boom.marker = str(tmp_path / "pickle_ran")
    c = C.ResultCache(tmp_path / "cache", fingerprint="f" * 64)
    slot = c.path("ns", {"seed": 1})
    slot.parent.mkdir(parents=True)
    slot.write_bytes(pickle.dumps(_Boom()))
    with pytest.warns(C.CacheWarning):
        assert c.get("ns", {"seed": 1}) is None
    assert not Path(_Boom.marker).exists()
    for module in ("cache", "experiments/selforg"):  # entries are only ever parsed as JSON
        source = (ROOT / "medaextra" / f"{module}.py").read_text()
        assert not re.search(r"import pickle|pickle\.load|joblib", source)


def test_the_cache_folder_must_be_a_folder(tmp_path):
    f = tmp_path / "file"
    f.write_text("x")
    with pytest.raises(C.CacheError, match="not a directory"):
        C.ResultCache(f)


def test_json_ready_has_no_nan_or_numpy():
    import numpy as np

    out = C.json_ready({"a": np.float64("nan"), "b": (np.int64(2), np.inf), "c": np.array([[1.0, np.nan]]),
                        "d": np.bool_(True)})
    assert out == {"a": None, "b": [2, None], "c": [[1.0, None]], "d": True}
    json.dumps(out, allow_nan=False)


def record(seed_, **changes):
    """A complete flat seed record, as run_seed writes one."""
    view = {"locked": True, "gait_class": "tripod", "template": "tripod", "class_distance": 0.05,
            "convergence_cycles": 3, "convergence_s": 5.0, "mean_phases": [0.5, 0.0, 0.5, 0.0, 0.5, 0.0],
            "max_window_std_rad": 0.1, "period_cv": 0.02, "duty": [0.6] * 6, "direction": "back-to-front",
            "steps_per_cycle": [1.0] * 6, "cycles": 20, "phases": [[0.5, 0.0, 0.5, 0.0, 0.5, 0.0]] * 3}
    out = {"seed": seed_, **view, **{f"contact_{k}": v for k, v in view.items()}, "contact_locked": False,
           "speed_bl_s": 0.4, "fell": False, "heading_change_deg": 2.0, "alpha_final": [0.03] * 6,
           "cost_of_transport": 2.0, "distance_m": 1.2, "cycle_starts": [3.5, 4.1, 4.7], "error_rate": 0.1,
           "error_per_cycle_ticks": 6.0, "error_lag_ticks": -1, "error_rate_shifted": 0.09, "clean_share": [1.0] * 6,
           "contact_duty_factor": [0.6] * 6, "commanded_duty_factor": [0.6] * 6,
           "contact_locked_variants": {"v": False}, "undefined": []}
    return {**out, **changes}


@pytest.fixture
def fake_runs(monkeypatch):
    calls = []

    def fake(params, seed):
        calls.append(seed)
        return SeedResult.from_json(record(seed))

    monkeypatch.setattr(S, "run_seed", fake)
    monkeypatch.setenv("MEDAEXTRA_JOBS", "1")  # the fake exists in this process only: no workers, no Dask
    monkeypatch.delenv("MEDAEXTRA_DASK", raising=False)
    return calls


def test_run_cells_is_run_seeds_cell_by_cell_with_one_pool_and_one_run_per_experiment(fake_runs, tmp_path):
    a, b = S.Cell(seconds=6.0), S.Cell(seconds=6.0, alpha=0.02)
    named = S.Cell(seconds=6.0, alpha=a.resolved_alpha)  # a's experiment under another name
    S.run_seeds(b, [2], cache_dir=tmp_path)
    assert fake_runs == [2]
    ra, rb, rn = S.run_cells([a, b, named], [1, 2], cache_dir=tmp_path)
    assert fake_runs == [2, 1, 2, 1]  # b's seed 2 from the cache, a and its twin run once
    assert (ra.params, rb.params, rn.params) == (a, b, named) and ra.seeds == rn.seeds
    assert [s.seed for s in rb.seeds] == [1, 2]
    again = [S.run_seeds(c, [1, 2], cache_dir=tmp_path) for c in (a, b, named)]
    assert fake_runs == [2, 1, 2, 1] and [r.seeds for r in again] == [ra.seeds, rb.seeds, rn.seeds]
    assert S.run_cells([], [1]) == []
    with pytest.raises(ValueError, match=r"run_cells\.cells\[1\] = .selforg. is invalid"):
        S.run_cells([a, "selforg"], [1])


def test_run_cells_runs_the_longest_walks_first_and_returns_each_cell_its_own(monkeypatch, tmp_path):
    order = []

    def fake(params, seed):  # a record that says which cell and seed it is
        order.append((params.seconds, seed))
        return SeedResult.from_json(record(seed, distance_m=params.seconds))

    monkeypatch.setattr(S, "run_seed", fake)
    monkeypatch.setenv("MEDAEXTRA_JOBS", "1")
    monkeypatch.delenv("MEDAEXTRA_DASK", raising=False)
    cells = [S.Cell(seconds=6.0), S.Cell(seconds=9.0), S.Cell(seconds=6.0, alpha=0.02), S.Cell(seconds=12.0)]
    S.run_seeds(cells[3], [2], cache_dir=tmp_path)
    order.clear()
    out = S.run_cells(cells, [1, 2], cache_dir=tmp_path)
    assert order == [(12.0, 1), (9.0, 1), (9.0, 2), (6.0, 1), (6.0, 2), (6.0, 1), (6.0, 2)]  # ties keep their order
    for cell, result in zip(cells, out):
        assert result.params == cell and [s.seed for s in result.seeds] == [1, 2]
        assert [s.distance_m for s in result.seeds] == [cell.seconds] * 2


def test_run_seeds_reuses_checks_and_recomputes(fake_runs, tmp_path, monkeypatch):
    p = S.Cell(seconds=6.0)
    first = S.run_seeds(p, [1, 2, 3], cache_dir=tmp_path)
    assert fake_runs == [1, 2, 3]
    again = S.run_seeds(p, [1, 2, 3], cache_dir=tmp_path)
    assert fake_runs == [1, 2, 3] and again.seeds == first.seeds  # all hits
    # forge seed 2 and copy seed 3's entry into seed 1's slot: both are recomputed, seeds stay right
    cache = _seed_cache(tmp_path)
    cell = S.canonical_params(p)
    e2 = cache.path(S.CACHE_NAMESPACE, {"params": cell, "seed": 2})
    entry = json.loads(e2.read_text())
    entry["result"]["speed_bl_s"] = 250.0
    e2.write_text(json.dumps(entry))
    shutil.copy(cache.path(S.CACHE_NAMESPACE, {"params": cell, "seed": 3}),
                cache.path(S.CACHE_NAMESPACE, {"params": cell, "seed": 1}))
    with pytest.warns(C.CacheWarning):
        res = S.run_seeds(p, [1, 2, 3], cache_dir=tmp_path)
    assert fake_runs == [1, 2, 3, 1, 2]
    assert [s.seed for s in res.seeds] == [1, 2, 3] and res.aggregate["mean_speed_bl_s"] == pytest.approx(0.4)
    # another parameter cell and another package are misses
    S.run_seeds(S.Cell(seconds=6.0, alpha=0.02), [1], cache_dir=tmp_path)
    assert fake_runs[-1] == 1 and len(fake_runs) == 6
    # other code of the seed's modules: the cache and the workers both report it
    monkeypatch.setattr(S, "closure_fingerprint", lambda modules: "0" * 64)
    S.run_seeds(p, [3], cache_dir=tmp_path)
    assert fake_runs[-1] == 3 and len(fake_runs) == 7


def test_results_computed_on_other_code_are_not_stored(fake_runs, tmp_path, monkeypatch):
    """A worker whose code differs from the caller's (the package changed during the run) is not cached."""
    fingerprints = iter(["0" * 64] + ["1" * 64] * 10)  # the caller's first, then the worker's
    monkeypatch.setattr(S, "closure_fingerprint", lambda modules: next(fingerprints))
    p = S.Cell(seconds=6.0)
    with pytest.warns(C.CacheWarning, match="not cached"):
        S.run_seeds(p, [1], cache_dir=tmp_path)
    assert not list(tmp_path.rglob("*.json"))


def test_sources_changed_after_import_are_refused(monkeypatch):
    import medaextra

    original = dict(medaextra.SOURCES_AT_IMPORT)
    stale = dict(original)
    stale["control/controller.py"] = "0" * 64
    monkeypatch.setattr(medaextra, "SOURCES_AT_IMPORT", stale)
    with pytest.raises(C.StaleCodeError, match="controller.py.*restart"):
        C.code_fingerprint()
    with pytest.raises(C.StaleCodeError):
        C.ResultCache("/tmp/unused-cache")
    with pytest.raises(C.StaleCodeError, match="controller.py.*restart"):  # inside the seed's closure
        C.closure_fingerprint([S.__name__])
    with pytest.raises(C.StaleCodeError):
        S.run_seeds(S.Cell(seconds=6.0), [1], cache_dir="/tmp/unused-cache")
    C.closure_fingerprint(["medaextra.plots.style", "medaextra.analysis.stats"])  # outside it: no concern
    stale = dict(original)
    del stale["plots/style.py"]  # a source that appeared after the import (here: one that "was not there")
    monkeypatch.setattr(medaextra, "SOURCES_AT_IMPORT", stale)
    C.closure_fingerprint([S.__name__])
    with pytest.raises(C.StaleCodeError, match="style.py"):
        C.closure_fingerprint(["medaextra.plots.style"])


def test_default_cache_dirs_separate_tests_from_the_book(monkeypatch, tmp_path):
    monkeypatch.delenv(settings.CACHE_ENV, raising=False)
    monkeypatch.setenv("MEDAEXTRA_FAST", "1")
    fast = settings.default_cache_dir()
    monkeypatch.setenv("MEDAEXTRA_FAST", "0")
    full = settings.default_cache_dir()
    assert fast != full and fast.name == "test" and full.name == "book"
    monkeypatch.setenv(settings.CACHE_ENV, str(tmp_path))
    assert settings.default_cache_dir() == tmp_path


# ---- the cache folder and its entries are input (hostile-input probe) ----

def _entry(tmp_path):
    c = C.ResultCache(tmp_path / "cache", fingerprint="f" * 64)
    slot = c.path("ns", {"seed": 1})
    slot.parent.mkdir(parents=True)
    return c, slot


def test_a_fifo_a_device_link_or_a_directory_at_an_entry_is_ignored_and_replaced(tmp_path):
    import os

    c, slot = _entry(tmp_path)
    for make in (os.mkfifo, lambda p: os.symlink("/dev/zero", p), lambda p: os.symlink(tmp_path / "elsewhere", p)):
        make(slot)
        with pytest.warns(C.CacheWarning, match="not a regular file"):
            assert c.get("ns", {"seed": 1}) is None  # a FIFO would block, /dev/zero never end
        assert c.put("ns", {"seed": 1}, {"v": 1}) == slot  # the link or FIFO is replaced, its target untouched
        assert c.get("ns", {"seed": 1}) == {"v": 1}
        slot.unlink()
    assert not (tmp_path / "elsewhere").exists()
    slot.mkdir()
    with pytest.warns(C.CacheWarning, match="a directory"):
        assert c.get("ns", {"seed": 1}) is None
    with pytest.warns(C.CacheWarning, match="not written"):
        assert c.put("ns", {"seed": 1}, {"v": 1}) is None  # left alone, no crash


def test_a_deeply_nested_or_huge_entry_is_not_json_or_too_large(tmp_path, monkeypatch):
    c, slot = _entry(tmp_path)
    slot.write_text("[" * 200_000)
    with pytest.warns(C.CacheWarning, match="not JSON"):
        assert c.get("ns", {"seed": 1}) is None
    monkeypatch.setattr(C, "MAX_ENTRY_BYTES", 1000)
    with open(slot, "wb") as fh:  # sparse: big on paper, cheap on disk
        fh.truncate(10_000)
    with pytest.warns(C.CacheWarning, match="more than an entry can weigh"):
        assert c.get("ns", {"seed": 1}) is None


def test_real_entries_weigh_far_less_than_the_bound():
    assert len(json.dumps(record(1, cycle_starts=[1.0] * 6000, phases=[[0.5] * 6] * 6000), indent=1)) < C.MAX_ENTRY_BYTES / 4


@pytest.mark.parametrize("changes", [{"speed_bl_s": 99.0}, {"seed": 7}, {"locked": "yes"}, {"duty": [0.5] * 5},
                                     {"alpha_final": None}, {"cycles": -3}, {"phases": [[0.1] * 6, "x"]}])
def test_an_entry_edited_with_its_checksum_recomputed_is_refused_by_the_schema(fake_runs, tmp_path, changes):
    p = S.Cell(seconds=6.0)
    S.run_seeds(p, [1], cache_dir=tmp_path)
    cache = _seed_cache(tmp_path)
    inputs = {"params": S.canonical_params(p), "seed": 1}
    cache.put(S.CACHE_NAMESPACE, inputs, {**record(1), **changes})  # a deliberate edit, checksum and all
    with pytest.warns(C.CacheWarning, match="does not fit the schema"):
        res = S.run_seeds(p, [1], cache_dir=tmp_path)
    assert fake_runs == [1, 1] and res.seeds[0].seed == 1 and res.seeds[0].speed_bl_s == 0.4


def test_an_all_null_entry_is_refused(fake_runs, tmp_path):
    p = S.Cell(seconds=6.0)
    cache = _seed_cache(tmp_path)
    cache.put(S.CACHE_NAMESPACE, {"params": S.canonical_params(p), "seed": 1}, {k: None for k in record(1)})
    with pytest.warns(C.CacheWarning, match="does not fit the schema"):
        S.run_seeds(p, [1], cache_dir=tmp_path)
    assert fake_runs == [1]


def test_a_cache_that_cannot_be_written_is_an_error_before_any_seed_runs(fake_runs, tmp_path):
    blocker = tmp_path / "file"
    blocker.write_text("x")  # root ignores chmod: a path below a regular file cannot be created by anyone
    with pytest.raises(C.CacheError, match=re.escape(str(blocker / "cache"))):
        S.run_seeds(S.Cell(seconds=6.0), [1, 2], cache_dir=blocker / "cache")
    assert fake_runs == []


def test_a_full_disk_keeps_the_results_and_warns(fake_runs, tmp_path, monkeypatch):
    import errno

    def full(self, *a, **k):
        raise OSError(errno.ENOSPC, "No space left on device")

    C.ResultCache(tmp_path).check_writable()
    monkeypatch.setattr(Path, "write_text", full)
    with pytest.warns(C.CacheWarning, match="disk is full"):
        res = S.run_seeds(S.Cell(seconds=6.0), [1, 2], cache_dir=tmp_path)
    assert [s.seed for s in res.seeds] == [1, 2] and fake_runs == [1, 2]
    assert not list(tmp_path.rglob("*.json")) and not list(tmp_path.rglob("*.tmp"))


def test_the_fingerprint_hashes_only_the_tracker_files_and_each_file_once(tmp_path, monkeypatch):
    from medaextra.data.kiel import KIEL_MAPPING
    from medaextra.paths import SYNTHETIC_DIR

    kiel = tmp_path / "kiel"
    shutil.copytree(SYNTHETIC_DIR, kiel)
    monkeypatch.setenv("MEDAEXTRA_KIEL_DIR", str(kiel))
    before = C.code_fingerprint()
    (kiel / "video.mp4").write_bytes(b"\0" * 1000)  # beside the trackers: not an input
    assert C.code_fingerprint() == before
    assert not [p for p in C.fingerprint_inputs() if p.name == "video.mp4"]
    assert {p.name for p in C.fingerprint_inputs() if p.parent == kiel} == set(KIEL_MAPPING) == set(C.KIEL_TRACKER_FILES)
    reads = []
    real_open = open
    monkeypatch.setattr("builtins.open", lambda f, *a, **k: reads.append(str(f)) or real_open(f, *a, **k))
    assert C.code_fingerprint() == before and not [r for r in reads if r.startswith(str(kiel))]  # memoised
    tracker = kiel / "Tracker1.txt"
    tracker.write_text(tracker.read_text().replace("\n", "\r\n", 1))
    assert C.code_fingerprint() != before  # a changed tracker is a changed input


def test_no_fingerprint_is_computed_without_a_cache(fake_runs, monkeypatch):
    calls = []
    monkeypatch.setattr(S, "closure_fingerprint", lambda modules: calls.append(1) or "0" * 64)
    S.run_seeds(S.Cell(seconds=6.0), [1, 2])
    assert calls == []


def test_the_fingerprint_command_prints_a_module_s_closure_and_its_files(capsys):
    from medaextra import cli

    assert cli.main(["fingerprint", "--module", S.__name__, "--files"]) == 0
    lines = capsys.readouterr().out.split()
    assert lines[-1] == C.closure_fingerprint([S.__name__]) != C.code_fingerprint()
    assert any(line.endswith("/medaextra/control/controller.py") for line in lines)
    assert not any("/medaextra/plots/" in line or line.endswith("/medaextra/notebook.py") for line in lines)
    assert cli.main(["fingerprint"]) == 0 and capsys.readouterr().out.strip() == C.code_fingerprint()
    assert cli.main(["fingerprint", "--module", "medaextra.nowhere"]) == 2
    assert "not a module of medaextra" in capsys.readouterr().err
