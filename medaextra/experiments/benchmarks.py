"""Benchmarks, each against a baseline run side by side in the same process: the real closed loop
against the physics engine's share of it and against bare stepping of the same model
(:func:`tick_benchmark`), rollout ticks against bare physics stepping (:func:`benchmark`), the delta rule's per-sample loop against its
vectorized form and the closed form (:func:`training_benchmark`), a seed's set-up and a cell's worker
pool with and without what this process keeps between seeds (:func:`seed_benchmark`).
"""

from __future__ import annotations

import time
from dataclasses import replace

import numpy as np

from medaextra.body.trajectories import JointTrajectory
from medaextra.control import cpg, networks, presets
from medaextra.control.premotor import centre_phase, training_targets, window_sweep
from medaextra.control.rbf import (
    THESIS_WINDOW,
    RBFParams,
    closed_form,
    delta_rule,
    delta_rule_loop,
    kernels,
    thesis_windows,
)
from medaextra.experiments.selforg import Cell, run_seeds
from medaextra.experiments.walk import sim_for, walk
from medaextra.sim.physics import SimParams
from medaextra.sim.rollout import Hold, Playback, run
from medaextra.sim.world import Simulator
from medaextra.validation import check_int
from medaextra.workers import shutdown


def benchmark(ticks: int = 1000, repeats: int = 3, params: SimParams | None = None) -> dict:
    """Rollout ticks (:func:`medaextra.sim.rollout.run`: new targets, full sensing and recording every
    tick) against bare physics stepping.

    Both run on the same standing robot in the same process, interleaved ``repeats`` times; the
    best time of each is kept. Targets oscillate by +-0.05 rad about the start pose.

    Returns
    -------
    dict with physics steps per second of both, their ratio (closed / bare) and real-time factors.
    """
    check_int("benchmark", "ticks", ticks, 10, 1_000_000)
    check_int("benchmark", "repeats", repeats, 1, 100)
    p = replace(params or SimParams(), mode="free")
    with Simulator(p) as sim:
        wobble = sim.pose + 0.05 * np.sin(2 * np.pi * np.arange(ticks) / 45.0)[:, None, None]
        run(sim, Hold(), 50, record=())
        best_closed = best_bare = np.inf
        for _ in range(repeats):
            t0 = time.perf_counter()
            run(sim, Playback(wobble), ticks)
            best_closed = min(best_closed, time.perf_counter() - t0)
            t0 = time.perf_counter()
            sim.step_bare(ticks)
            best_bare = min(best_bare, time.perf_counter() - t0)
    steps = ticks * p.substeps
    sim_s = ticks * p.control_dt_s
    return {
        "steps_per_s_closed_loop": steps / best_closed,
        "steps_per_s_bare": steps / best_bare,
        "ratio": best_bare / best_closed,
        "real_time_factor_closed_loop": sim_s / best_closed,
        "real_time_factor_bare": sim_s / best_bare,
    }


class _Clock:
    """A rollout hook: wall time and the simulator's engine time from the first tick to the last."""

    def __init__(self):
        self.start = self.end = self.engine_start = self.engine_end = 0.0
        self.ticks = 0

    def before(self, k, t, sim, policy) -> None:
        if k == 1:
            self.engine_start, self.start = sim.engine_s, time.perf_counter()

    def after(self, k, t, sim, obs) -> None:
        self.end, self.engine_end, self.ticks = time.perf_counter(), sim.engine_s, k


def tick_benchmark(preset: str = "emergent", seconds: float = 10.0, seed: int = 1, repeats: int = 3) -> dict:
    """The real closed loop of a walk against the bare physics of the same model and settings.

    Closed loop: :func:`medaextra.experiments.walk.walk` of the controller ``preset`` on the simulator
    it is meant for (:func:`~medaextra.experiments.walk.sim_for`): each tick the controller (CPGs,
    feedback, gate, networks, forward models, learner), the joint springs and the contact sums of every
    physics substep, the observation and the recording. Timed from its first tick to its last (the
    set-up before, the network and the world, is not part of a tick).

    Two baselines, in the same process, interleaved with the closed loop ``repeats`` times (best of
    each kept):

    * ``engine``: the wall time spent inside pybullet's ``stepSimulation`` during that same walk
      (:attr:`Simulator.engine_s <medaextra.sim.world.Simulator.engine_s>`): the same steps, contacts
      and bodies, so ``ratio = engine / closed`` is the share of a tick that is physics and
      ``1 - ratio`` what Python adds per tick;
    * ``bare``: as many ``stepSimulation`` calls on a fresh world of the same settings with nothing
      in between (:meth:`~medaextra.sim.world.Simulator.step_bare`). Its robot stands on the stiff
      servo; with compliant joints it has no spring (the springs are applied from Python), so it sags
      onto the floor and its contacts differ from a walk's: a second view, not the criterion.

    Returns
    -------
    dict
        ``ticks``, ``physics_steps``, ``closed_s``, ``engine_s``, ``bare_s`` (best of ``repeats``),
        ``tick_ms`` (closed loop per control tick), ``ratio`` (engine / closed), ``ratio_bare``
        (bare / closed), ``python_share`` (1 - ratio), ``real_time_factor``, ``preset``, ``seconds``,
        ``seed``.
    """
    check_int("tick_benchmark", "repeats", repeats, 1, 100)
    params = presets.preset(preset)
    sim = sim_for(preset, mi=params.mi)
    walk(params, seconds=min(seconds, 0.5), seed=seed, sim=sim)  # the network and caches, outside the timing
    best = {"closed": np.inf, "engine": np.inf, "bare": np.inf}
    ticks = 0
    for _ in range(repeats):
        clock = _Clock()
        walk(params, seconds=seconds, seed=seed, sim=sim, hooks=(clock,))
        ticks = clock.ticks
        best["closed"] = min(best["closed"], clock.end - clock.start)
        best["engine"] = min(best["engine"], clock.engine_end - clock.engine_start)
        with Simulator(replace(sim, mode="free", on_failure="flag")) as world:
            world.step()
            before = world.engine_s
            world.step_bare(ticks)
            best["bare"] = min(best["bare"], world.engine_s - before)
    steps = ticks * sim.substeps
    return {"preset": preset, "seconds": float(seconds), "seed": int(seed), "ticks": ticks, "physics_steps": steps,
            "closed_s": best["closed"], "engine_s": best["engine"], "bare_s": best["bare"],
            "tick_ms": 1e3 * best["closed"] / ticks, "ratio": best["engine"] / best["closed"],
            "ratio_bare": best["bare"] / best["closed"], "python_share": 1.0 - best["engine"] / best["closed"],
            "real_time_factor": ticks * sim.control_dt_s / best["closed"]}


TICK_RATIO_TARGET: float = 0.85
"""The book's target for :func:`tick_benchmark`'s ``ratio`` (design choice): physics at least 85 % of a
closed-loop tick, Python at most 15 %."""


def tick_verdict(result: dict, target: float = TICK_RATIO_TARGET) -> str:
    """Whether a :func:`tick_benchmark` result meets the ``ratio`` target, as a phrase for the book that
    names the target and the distance to it: "falls short of the book's target, a ratio of at least 0.85
    (Python at most 15 % of a tick), by 0.31", or "reaches ..., with 0.02 to spare"."""
    gap = target - result["ratio"]
    python = (1 - target) * 100
    goal = f"the book's target, a ratio of at least {target:.2f} (Python at most {python:.0f} % of a tick)"
    return f"falls short of {goal}, by {gap:.2f}" if gap > 0 else f"reaches {goal}, with {-gap:.2f} to spare"


def describe_tick(result: dict, repeats: int) -> str:
    """Two lines for ``medaextra robot tick``: the tick's time and the physics' share of it."""
    r = result
    return (f"{r['preset']}, {r['seconds']:g} s, best of {repeats}: {r['tick_ms']:.3f} ms per control tick "
            f"({r['real_time_factor']:.1f}x real time)\n"
            f"physics inside the loop {r['engine_s']:.3f} s of {r['closed_s']:.3f} s: ratio {r['ratio']:.2f} "
            f"(Python {r['python_share']:.0%} of a tick); bare stepping {r['bare_s']:.3f} s (ratio {r['ratio_bare']:.2f})")


def training_benchmark(traj: JointTrajectory, params: RBFParams | None = None, repeats: int = 3) -> dict:
    """Side-by-side timings of the trainers on the same work: the thesis window 8 centres and the
    12 output columns of the right legs (3 legs x 4 outputs; the left legs reuse them).

    * ``loop_s``: the per-sample Python loop (:func:`medaextra.control.rbf.delta_rule_loop`), column by
      column, each to its own stop (run once);
    * ``vectorized_s``: the vectorized delta rule on the same 12 columns at once;
    * ``closed_form_s``: the closed form on the same columns;
    * ``window_sweep_s``: the thesis's whole sweep (60 windows x 3 legs x 4 outputs).

    Vectorized and closed form: best of ``repeats``. Ratios: loop / vectorized, vectorized / closed form.
    """
    p = params or RBFParams()
    c = thesis_windows(0.1, n=p.n_kernels)[THESIS_WINDOW]
    K = kernels(c, c, p)
    T = np.moveaxis(training_targets(traj), 0, 1)[:3]  # (3, 40, 4)

    def best(fn, n):
        out = np.inf
        for _ in range(n):
            t0 = time.perf_counter()
            fn()
            out = min(out, time.perf_counter() - t0)
        return out

    t0 = time.perf_counter()
    loop_w = np.stack([np.stack([delta_rule_loop(K, T[i, :, j], p)[0] for j in range(T.shape[2])], axis=-1)
                       for i in range(3)])
    t_loop = time.perf_counter() - t0
    Kb = np.broadcast_to(K, (3,) + K.shape)
    vec = delta_rule(Kb, T, p)
    t_vec = best(lambda: delta_rule(Kb, T, p), repeats)
    t_cf = best(lambda: closed_form(Kb, T, p), repeats)
    sweep = window_sweep(training_targets(traj), 0.1, p)
    return {"loop_s": t_loop, "vectorized_s": t_vec, "closed_form_s": t_cf, "window_sweep_s": sweep.wall_s,
            "ratio_loop_over_vectorized": t_loop / t_vec, "ratio_vectorized_over_closed_form": t_vec / t_cf,
            "max_weight_difference_loop_vs_vectorized": float(np.abs(loop_w - vec.weights).max())}


def seed_benchmark(seconds: float = 10.0, seeds: int = 4, repeats: int = 2, preset: str = "selforg") -> dict:
    """What the per-process preparation caches and the kept worker pool save on a cell of seeds.

    Side by side in this process, interleaved, best of ``repeats`` each (baseline first):

    * ``prepare``: a seed's controller set-up for ``preset`` (the CPG limit cycle and period, the network
      trained for the hold point) with those caches emptied first, as every seed did before they
      existed, against with them warm;
    * ``phase``: a network's phase of one tick's six CPG states, 1000 times (as a controller asks for
      it), from its prepared centre table against :func:`~medaextra.control.premotor.centre_phase`,
      which prepares the table on every call;
    * ``cell``: ``seeds`` random-phase seeds of ``seconds`` s on two workers
      (:func:`~medaextra.experiments.selforg.run_seeds`, no result cache), starting a new pool for the
      call against reusing the kept one.

    Returns
    -------
    dict with the seconds of both ways (``<name>_baseline_s``, ``<name>_s``), their ratio baseline / new
    (``<name>_ratio``), and ``same_results``: both ways gave identical phases and seed results.
    """
    check_int("seed_benchmark", "seeds", seeds, 1, 100)
    check_int("seed_benchmark", "repeats", repeats, 1, 100)
    params = Cell(preset=preset, seconds=seconds)
    cp = params.controller_params()
    net = networks.network_for(cp)
    angle = np.linspace(0.0, 20.0, 1000)[:, None] + np.linspace(0.0, 3.0, 6)
    states = 0.3 * np.stack([np.cos(angle), np.sin(angle)], axis=-1)  # (1000, 6, 2)

    def prepare(baseline: bool):
        if baseline:
            for cached in (cpg._period, cpg._limit_cycle, networks._straight_network):
                cached.cache_clear()
        networks.network_for(cp)
        return cpg.limit_cycle(cp.mi)[1]

    def phase(baseline: bool):
        if baseline:
            return np.stack([centre_phase(o, net.centers) for o in states])
        return np.stack([net.phase(o) for o in states])

    def cell(baseline: bool):
        if baseline:
            shutdown()
        return [s.to_json() for s in run_seeds(params, range(1, seeds + 1), jobs=2).seeds]

    cell(False)  # start the kept pool
    out: dict = {}
    same = True
    for name, fn in (("prepare", prepare), ("phase", phase), ("cell", cell)):
        best, last = {True: np.inf, False: np.inf}, {}
        for _ in range(repeats):
            for baseline in (True, False):
                t0 = time.perf_counter()
                last[baseline] = fn(baseline)
                best[baseline] = min(best[baseline], time.perf_counter() - t0)
        same &= bool(np.array_equal(last[True], last[False])) if name == "phase" else last[True] == last[False]
        out.update({f"{name}_baseline_s": best[True], f"{name}_s": best[False],
                    f"{name}_ratio": best[True] / best[False]})
    shutdown()
    out["same_results"] = same
    return out
