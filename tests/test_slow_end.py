"""Chapter 12's slow end (experiments.slow_end), on synthetic seeds and predictions with known patterns: each
number and sentence follows its inputs."""

from dataclasses import replace

import numpy as np
import pandas as pd
import pytest

from medaextra.analysis.gait import TEMPLATES, classify
from medaextra.analysis.phase_model import Prediction
from medaextra.control.cpg import period
from medaextra.control.presets import PARTNERS_HALF_A_CYCLE
from medaextra.experiments import slow_end as E
from medaextra.experiments.results import GaitView, SeedResult, SelforgResult
from medaextra.legs import LEGS

WAVE = np.array(TEMPLATES["wave"])
RIPPLE = np.array([1 / 6, 5 / 6, 0.5, 2 / 3, 1 / 3, 0.0])  # lags a third, partners half a cycle apart
TETRAPOD = np.array(TEMPLATES["tetrapod"])


def _view(phases, locked=True):
    phases = np.mod(np.asarray(phases, float), 1.0)
    cls, distance, template = classify(phases)
    return GaitView(locked=locked, gait_class=cls, template=template, class_distance=distance, convergence_cycles=3,
                    convergence_s=2.0, mean_phases=list(phases), max_window_std_rad=0.01, period_cv=0.01,
                    duty=[0.8] * 6, direction="back-to-front", steps_per_cycle=[1.0] * 6, cycles=20, phases=[])


def _seed(seed, commanded, measured, locked=True, contact=0.8):
    return SeedResult(seed=seed, commanded=_view(commanded, locked), measured=_view(measured, locked), speed_bl_s=0.4,
                      fell=False, heading_change_deg=5.0, alpha_final=[0.0] * 6, cost_of_transport=3.0, distance_m=1.0,
                      cycle_starts=[], locked_variants={}, contact_duty_factor=[contact] * 6,
                      commanded_duty_factor=[0.8] * 6, tcs=0.0)


def _early(pattern, leg, by):
    p = np.array(pattern, float)
    p[LEGS.index(leg)] -= by
    return p


def _prediction(pattern, basin):
    return Prediction(n_starts=100, locked_share=basin, classes={}, pattern=None if pattern is None else np.asarray(pattern),
                      basin=basin, convergence_cycles=3.0, duty=np.full(6, 0.8))


@pytest.fixture(scope="module")
def cells():
    return E.slow_cells(20.0)


def test_the_four_cells_share_the_slow_mi_and_differ_in_one_thing_each(cells):
    assert list(cells) == [E.WINNER, E.HALF, E.SHORT, E.SOFT]
    winner, half, short, soft = (c.controller_params() for c in cells.values())
    assert {winner.mi, half.mi, short.mi, soft.mi} == {E.SLOW_MI} and all(c.seconds == 20.0 for c in cells.values())
    assert winner.coordination.antiphase_weight == 0.0 and half.coordination.antiphase_weight > 0
    assert half.coordination == short.coordination and short.swing_s == E.SHORT_SWING_S != half.swing_s
    assert dict(PARTNERS_HALF_A_CYCLE)["coordination.rule2_contra"] == 0.0
    assert soft == winner  # the softer cell changes the body only: its joint springs, nothing else
    stiff, softer = cells[E.WINNER].sim_params(), cells[E.SOFT].sim_params()
    assert softer.actuation.spring_nm_per_rad == E.SOFT_SPRING_NM_PER_RAD < stiff.actuation.spring_nm_per_rad
    assert replace(softer, actuation=stiff.actuation) == stiff and softer.actuation.mode == "spring"


def test_the_softer_body_at_the_operating_mi_is_the_soft_cell_there():
    fast = E.softer_cell(0.1, 15.0)
    assert fast.controller_params().mi == 0.1 and fast.seconds == 15.0
    assert fast.sim_params() == E.slow_cells(15.0)[E.SOFT].sim_params()


def test_the_swing_share_is_the_swing_over_the_cpg_period(cells):
    result = SelforgResult(cells[E.SHORT], [])
    assert E.swing_share(result) == pytest.approx(E.SHORT_SWING_S / (period(E.SLOW_MI) * 0.01))


def test_a_fore_leg_unloading_early_is_its_lead_over_the_commanded_event(cells):
    seeds = [_seed(1, WAVE, _early(WAVE, "LF", 0.35)), _seed(2, WAVE, _early(WAVE, "RF", 0.3)),
             _seed(3, WAVE, _early(WAVE, "LM", 0.4))]  # a middle leg's lead is not counted
    assert E.fore_lead(SelforgResult(cells[E.SHORT], seeds)) == pytest.approx(0.3)
    assert E.fore_lead(SelforgResult(cells[E.SHORT], [])) is None


def _results(cells, n=4):
    winner = [_seed(s, RIPPLE, RIPPLE, locked=s == 1) for s in range(1, n + 1)]
    half = [_seed(s, RIPPLE, RIPPLE) for s in range(1, n + 1)]
    short = [_seed(s, WAVE, _early(WAVE, "LF", 0.35)) for s in range(1, n + 1)]
    soft = [_seed(s, TETRAPOD, TETRAPOD + 0.01, contact=0.76 if s <= n - n // 4 else 0.72) for s in range(1, n + 1)]
    return {k: SelforgResult(cells[k], seeds) for k, seeds in zip(cells, (winner, half, short, soft))}


def test_the_table_reads_each_cell_three_ways_and_the_checks_follow_it(cells):
    results = _results(cells)
    predicted = {E.WINNER: _prediction(RIPPLE, 0.5), E.HALF: _prediction(RIPPLE + [0.02, 0, 0, 0, 0, 0], 0.9),
                 E.SHORT: _prediction(WAVE + 0.01, 0.95), E.SOFT: _prediction(TETRAPOD, 0.8)}
    table = E.slow_table(predicted, results)
    assert list(table.index) == list(cells)
    assert table.loc[E.SHORT, "model: class"] == "wave" and table.loc[E.SHORT, "commanded: class"] == "wave"
    assert table.loc[E.SHORT, "commanded: in class"] == 1.0 and table.loc[E.SHORT, "in class"] == 0.0
    assert table.loc[E.SHORT, "fore leg early [cycles]"] == pytest.approx(0.35)
    assert table.loc[E.WINNER, "locked"] == 0.25 and table.loc[E.HALF, "locked"] == 1.0
    assert table.loc[E.HALF, "model to body [cycles]"] == pytest.approx(0.02)
    assert E.model_wave(predicted[E.SHORT]) and not E.model_wave(predicted[E.HALF])
    assert not E.model_wave(_prediction(WAVE, 0.4)) and not E.model_wave(_prediction(WAVE + 0.08, 0.9))
    assert E.commanded_only(table.loc[E.SHORT]) and not E.commanded_only(table.loc[E.HALF])
    near = table.loc[E.HALF].copy()
    near["to nearest template [cycles]"] = 0.1
    assert E.unclassified(table.loc[E.HALF]) and not E.unclassified(near)
    assert not E.unclassified(pd.Series({"to nearest template [cycles]": float("nan")}))
    assert E.model_within(table, (E.WINNER, E.HALF)) and not E.model_within(table, (E.WINNER, E.HALF), 0.01)
    rip = E.ripple(results[E.HALF])
    assert rip["contralateral"] == pytest.approx(0.0, abs=1e-9) and np.allclose(rip["lags"], 1 / 3, atol=0.01)
    beyond = 1 / 3 - rip["swing"]  # the synthetic lags are a third
    assert E.is_ripple(rip, above=beyond + 0.01) and not E.is_ripple(rip, above=beyond - 0.01)
    assert not E.is_ripple({**rip, "contralateral": 0.06}, above=1.0) and not E.is_ripple({**rip, "contralateral": None})
    g = E.slow_glue(table, predicted, rip, n_seeds=4, seconds=20.0)
    assert g["slow_lock_verdict"] == ("a difference 4 seeds do not tell from chance", None)  # 1 of 4 against 4 of 4
    assert g["wave_commanded_class"] == ("wave", None) and g["wave_fore_lead"][0] == pytest.approx(0.35)
    assert g["wave_model_d"][0] == pytest.approx(0.01) and g["slow_seconds"] == (20.0, ".0f")


def test_the_verdict_says_more_than_chance_when_the_intervals_part(cells):
    results = _results(cells, n=12)
    predicted = {k: _prediction(None, 0.0) for k in cells}
    g = E.slow_glue(E.slow_table(predicted, results), predicted, E.ripple(results[E.HALF]), 12, 20.0)
    assert g["slow_lock_verdict"] == ("by more than chance", None)  # 1 of 12 against 12 of 12
    assert g["wave_model_d"] == ("-", None) and g["wave_basin"] == (0.0, ".2f")


def test_the_softer_trade_reads_the_class_shares_at_both_ends_and_the_unloading(cells):
    results = _results(cells, n=12)
    table = E.slow_table({k: _prediction(TETRAPOD if k == E.SOFT else None, 0.8) for k in cells}, results)
    assert table.loc[E.SOFT, "class"] == "tetrapod" and table.loc[E.SOFT, "in class"] == 1.0
    assert table.loc[E.WINNER, "class"] != "tetrapod"  # the ripple: no share in the tetrapod class
    tripod, few = {"class": "tripod", "in class": 1.0}, {"class": "tripod", "in class": 0.25}
    off = {E.WINNER: np.full(6, 0.3), E.SOFT: np.array([0.1, 0.05, 0.1, 0.1, 0.05, 0.1])}
    trade = E.softer_trade(table, off, few, tripod, 12)
    assert trade["tetrapod"] and trade["slow_gain"] and trade["fast_loss"]
    assert (trade["slow_soft"], trade["slow_stiff"], trade["fast_soft"], trade["fast_stiff"]) == (1.0, 0.0, 0.25, 1.0)
    assert trade["unloaded_stiff"] == pytest.approx(0.3) and trade["unloaded_soft"] == pytest.approx(0.5 / 6)
    assert not E.softer_trade(table, off, {"class": "wave", "in class": 1.0}, few, 12)["fast_loss"]  # no tripod: 0
    assert not E.softer_trade(table, off, few, {"class": "tripod", "in class": 0.5}, 12)["fast_loss"]  # 3 vs 6 of 12
    g = E.soft_glue(table, trade, target=0.8)
    assert g["soft_target"] == ("The target, 0.8 of the seeds, is met", None)
    assert g["soft_slow_verdict"] == g["soft_fast_verdict"] == ("by more than chance", None)
    assert g["soft_spring"] == (E.SOFT_SPRING_NM_PER_RAD, "g") and g["stiff_spring"][0] > E.SOFT_SPRING_NM_PER_RAD
    assert g["soft_model_class"] == ("tetrapod", None) and g["soft_model_d"][0] == pytest.approx(0.01)
    assert g["soft_model_verdict"][0].startswith("within") and g["soft_unloaded_stiff"] == (0.3, ".2f")
    short = E.soft_glue(table, {**trade, "slow_soft": 0.7, "slow_gain": False}, target=0.8)
    assert short["soft_target"] == ("The target, 0.8 of the seeds, is missed by 0.10", None)
    assert short["soft_slow_verdict"] == ("a difference the seeds do not tell from chance", None)
    far = table.copy()
    far.loc[E.SOFT, "model to body [cycles]"] = 0.13
    assert E.soft_glue(far, trade, target=0.8)["soft_model_verdict"][0].endswith("a miss")


class _Trace:
    """What unloaded_in_stance reads of a walk: the time, the raw contact and the CPG signals."""

    def __init__(self, t, contact):
        self.t, self.contact, self.signals = t, contact, {"cpg": np.zeros((len(t), 6, 2))}


def test_unloaded_in_stance_counts_off_ticks_in_the_commanded_stance_after_the_onset(cells, monkeypatch):
    t = np.arange(100) * 0.1  # 0 .. 9.9 s
    phase = np.tile(np.mod(np.arange(100) / 10.0, 1.0)[:, None], (1, 6))  # one step a second, every leg alike
    contact = np.ones((100, 6), bool)
    contact[:, 0] = False  # RF never in contact: off in all of its stance
    contact[::2, 1] = False  # RM off every second tick
    contact[:, 2] = phase[:, 2] >= 0.5  # RH in contact only in the second half of each step
    contact[t <= 3.0, 3] = False  # LF off before the onset only: not counted
    monkeypatch.setattr(E, "walk", lambda params, seconds, seed, sim: _Trace(t, contact))
    duty = E.network_for(cells[E.SOFT].controller_params()).duty_factor
    stub = type("Net", (), {"in_stance": lambda self, cpg: phase < duty})()  # the network's stance on these phases
    monkeypatch.setattr(E, "network_for", lambda params: stub)
    off = E.unloaded_in_stance(cells[E.SOFT], seed=1)
    assert off.shape == (6,) and off[0] == 1.0 and off[3] == off[4] == off[5] == 0.0
    assert off[1] == pytest.approx(0.5, abs=0.1)
    counted = phase[(t > 3.0) & (phase[:, 2] < duty[2]), 2]  # RH's stance ticks after the onset
    assert off[2] == pytest.approx(np.mean(counted < 0.5)) and 0.5 < off[2] < 0.7  # off in the first half of a step
