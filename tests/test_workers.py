"""Worker processes die with their parent; Ctrl-C/SIGTERM stop them; jobs are capped at the cores."""

import math
import os
import re
import signal
import subprocess
import sys
import textwrap
import time

import pytest

from medaextra import workers as W


def test_results_come_back_in_item_order():
    assert W.run_parallel(math.sqrt, [9.0, 4.0, 1.0, 16.0], jobs=2) == [3.0, 2.0, 1.0, 4.0]
    assert W.run_parallel(math.sqrt, [4.0], jobs=8) == [2.0]


def test_jobs_are_capped_at_the_available_cores():
    cores = W.available_cores()
    assert W.capped_jobs(cores) == (cores, None)
    jobs, note = W.capped_jobs(cores + 6)
    assert jobs == cores and f"lowered to {cores}" in note


def test_default_jobs_are_medaextra_jobs_else_the_cores(monkeypatch):
    monkeypatch.setattr(W, "available_cores", lambda: 4)
    monkeypatch.delenv("MEDAEXTRA_JOBS", raising=False)
    assert W.default_jobs() == 4 and W.capped_jobs() == (4, None)
    monkeypatch.setenv("MEDAEXTRA_JOBS", "")
    assert W.default_jobs() == 4
    monkeypatch.setenv("MEDAEXTRA_JOBS", "3")
    assert W.default_jobs() == 3 and W.capped_jobs() == (3, None) and W.capped_jobs(2) == (2, None)
    monkeypatch.setenv("MEDAEXTRA_JOBS", "16")  # above the cores: lowered, and the note says where 16 came from
    jobs, note = W.capped_jobs()
    assert jobs == 4 and note.startswith("MEDAEXTRA_JOBS=16 lowered to 4")
    for raw in ("0", "-1", "abc", "2.5", "1025"):
        monkeypatch.setenv("MEDAEXTRA_JOBS", raw)
        with pytest.raises(ValueError, match=re.escape(f"MEDAEXTRA_JOBS={raw!r} is invalid")):
            W.default_jobs()
        with pytest.raises(ValueError, match="MEDAEXTRA_JOBS"):
            W.run_parallel(math.sqrt, [4.0, 9.0])


def test_run_parallel_without_jobs_uses_the_default(monkeypatch, pool_sizes):
    sizes, PoolStarted = pool_sizes
    with pytest.raises(PoolStarted):
        W.run_parallel(math.sqrt, [4.0, 9.0])
    monkeypatch.setenv("MEDAEXTRA_JOBS", "3")
    with pytest.raises(PoolStarted):
        W.run_parallel(math.sqrt, [4.0, 9.0])
    monkeypatch.setenv("MEDAEXTRA_JOBS", "1")
    assert W.run_parallel(math.sqrt, [4.0, 9.0]) == [2.0, 3.0]  # one job: in this process
    assert sizes == [4, 3]


def _children(pid):
    out = subprocess.run(["ps", "-o", "pid=", "--ppid", str(pid)], capture_output=True, text=True).stdout
    return [int(p) for p in out.split()]


def _alive(pid):
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    with open(f"/proc/{pid}/stat") as f:  # a zombie is dead
        return f.read().split(")")[-1].split()[0] != "Z"


def _wait_for(predicate, seconds):
    end = time.monotonic() + seconds
    while time.monotonic() < end:
        if predicate():
            return True
        time.sleep(0.1)
    return predicate()


@pytest.mark.skipif(not sys.platform.startswith("linux"), reason="PR_SET_PDEATHSIG is Linux-only")
def test_a_killed_parent_leaves_no_orphan_workers():
    script = textwrap.dedent("""
        import time
        from medaextra.workers import run_parallel
        run_parallel(time.sleep, [120.0, 120.0], jobs=2)
    """)
    parent = subprocess.Popen([sys.executable, "-c", script])
    try:
        assert _wait_for(lambda: len([c for c in _children(parent.pid)]) >= 2, 60), "workers did not start"
        time.sleep(1.0)  # let the pool hand out both tasks
        kids = _children(parent.pid)
        parent.send_signal(signal.SIGKILL)
        parent.wait(10)
        assert _wait_for(lambda: not any(_alive(k) for k in kids), 10), "workers outlived their parent"
    finally:
        if parent.poll() is None:
            parent.kill()


@pytest.mark.slow
def test_sigterm_stops_selforg_and_its_workers(tmp_path):
    env = dict(os.environ, MEDAEXTRA_CACHE_DIR=str(tmp_path))
    cmd = [sys.executable, "-m", "medaextra", "selforg", "--seeds", "2", "--jobs", "2", "--seconds", "3000",
           "--no-cache"]
    proc = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, env=env)
    try:
        assert _wait_for(lambda: len(_children(proc.pid)) >= 2, 60), "workers did not start"
        time.sleep(2.0)
        kids = _children(proc.pid)
        proc.send_signal(signal.SIGTERM)
        out, err = proc.communicate(timeout=30)
        assert proc.returncode == 143 and "stopped by SIGTERM" in err and "Traceback" not in err
        assert _wait_for(lambda: not any(_alive(k) for k in kids), 10)
    finally:
        if proc.poll() is None:
            proc.kill()


def test_the_pool_is_kept_between_calls_and_replaced_after_a_failure():
    W.shutdown()
    first = set(W.run_parallel(_pid_after, [0.2, 0.2], jobs=2))
    assert len(first) == 2 and os.getpid() not in first  # two workers, not this process
    assert set(W.run_parallel(_pid_after, [0.0, 0.0, 0.0], jobs=2)) <= first  # the same workers again
    with pytest.raises(ZeroDivisionError):
        W.run_parallel(_fail_on_zero, [1.0, 0.0], jobs=2)
    assert not (set(W.run_parallel(_pid_after, [0.2, 0.2], jobs=2)) & first)  # a new pool after the failure
    W.shutdown()
    assert not any(_alive(k) for k in first)
    assert W.run_parallel(math.sqrt, [9.0, 4.0], jobs=2) == [3.0, 2.0]  # and one after shutdown
    W.shutdown()


def _pid_after(seconds):
    time.sleep(seconds)
    return os.getpid()


def _fail_on_zero(x):
    return 1.0 / x


@pytest.mark.parametrize("body", [
    "print(run_parallel(abs, [-1, -2, -3], 2))",  # seen in the script's source before any worker starts
    # source that cannot tell (the check fooled): the worker refuses and the parent stops at its death
    "import medaextra.workers as w\nw.unguarded_main_call = lambda: None\nprint(w.run_parallel(abs, [-1, -2], 2))",
])
def test_an_unguarded_script_is_refused_instead_of_respawning_for_ever(tmp_path, body):
    script = tmp_path / "noguard.py"
    script.write_text("from medaextra.workers import run_parallel\n" + body + "\n")
    run = subprocess.run([sys.executable, str(script)], cwd=tmp_path, capture_output=True, text=True, timeout=60,
                         env={**os.environ, "PYTHONPATH": os.pathsep.join(sys.path)})
    assert run.returncode != 0
    assert 'if __name__ == "__main__":' in run.stderr, run.stderr[-2000:]


def test_a_guarded_script_runs(tmp_path):
    script = tmp_path / "guarded.py"
    script.write_text("from medaextra.workers import run_parallel\n\nif __name__ == '__main__':\n"
                      "    print(run_parallel(abs, [-1, -2, -3], 2))\n")
    run = subprocess.run([sys.executable, str(script)], cwd=tmp_path, capture_output=True, text=True, timeout=60,
                         env={**os.environ, "PYTHONPATH": os.pathsep.join(sys.path)})
    assert run.returncode == 0 and run.stdout.strip() == "[1, 2, 3]", run.stderr[-2000:]
