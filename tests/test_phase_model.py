"""The reduced phase model: load sharing, the mechanism applied to many starts, basins."""

import numpy as np
import pytest

from medaextra.analysis import phase_model as M
from medaextra.analysis.gait import TEMPLATES
from medaextra.control.coordination import CoordinationParams

DUTY = (0.575,) * 6
PERIOD = 0.447


def test_loads_spread_the_weight_over_the_legs_in_stance():
    duty = np.array(DUTY)
    all_down = M.model_loads(np.zeros(6), duty, np.ones(6))
    np.testing.assert_allclose(all_down, 1.0)  # every leg reads its standing load
    tripod = M.model_loads(np.array([0.0, 0.9, 0.0, 0.9, 0.0, 0.9]), duty, np.ones(6))
    np.testing.assert_allclose(tripod, [2, 0, 2, 0, 2, 0])
    none = M.model_loads(np.full(6, 0.9), duty, np.ones(6))
    assert np.all(none == 0)
    many = M.model_loads(np.zeros((4, 6)), duty, np.full(6, 0.5))
    assert many.shape == (4, 6) and np.all(many == 0.5)


@pytest.mark.parametrize("field, value", [("period_s", 0.0), ("duty", (0.5,) * 5), ("duty", (1.0,) * 6),
                                          ("load_share", (np.inf,) * 6), ("noise", -0.1), ("coordination", "cruse")])
def test_bad_model_parameters_name_the_field(field, value):
    with pytest.raises(ValueError, match=f"PhaseModel.{field}"):
        M.PhaseModel(**{"period_s": PERIOD, "duty": DUTY, field: value})


def test_uncoupled_oscillators_keep_their_phase_differences():
    model = M.PhaseModel(period_s=PERIOD, duty=DUTY)
    starts = np.random.default_rng(1).uniform(0, 1, (3, 6))
    t, stance = M.simulate(model, starts, seconds=20.0)
    assert stance.shape == (2000, 3, 6) and t[-1] == pytest.approx(20.0)
    np.testing.assert_allclose(stance.mean(axis=0), 0.575, atol=0.015)  # the free step's stance share
    prediction = M.predict(model, n_starts=30, seconds=12)
    assert prediction.locked_share == 1.0  # every start keeps its own pattern ...
    assert prediction.basin < 0.2  # ... so there is no common one


def test_cruse_rules_predict_a_tripod_from_random_starts_at_mi_0_1():
    model = M.PhaseModel(period_s=PERIOD, duty=DUTY, coordination=CoordinationParams(rule="cruse"))
    prediction = M.predict(model, n_starts=40, seconds=15)
    assert prediction.basin >= 0.8 and prediction.classes.get("tripod", 0) >= 0.8
    assert M.main_basin(np.array([prediction.pattern]))[0] == 1
    assert prediction.convergence_cycles <= 5


def test_noise_is_seeded_and_changes_the_run():
    model = M.PhaseModel(period_s=PERIOD, duty=DUTY, noise=0.05)
    starts = np.full((2, 6), 0.3)
    _, a = M.simulate(model, starts, 3.0, np.random.default_rng(4))
    _, b = M.simulate(model, starts, 3.0, np.random.default_rng(4))
    _, c = M.simulate(M.PhaseModel(period_s=PERIOD, duty=DUTY), starts, 3.0)
    assert np.array_equal(a, b) and not np.array_equal(a, c)


def test_main_basin_counts_a_mirror_as_the_same_pattern():
    tripod = np.array(TEMPLATES["tripod"])
    tetra, mirror = np.array(TEMPLATES["tetrapod"]), np.array(TEMPLATES["tetrapod-mirror"])
    size, centre = M.main_basin(np.array([tetra, mirror, tetra + 0.02 * (np.arange(6) < 5), tripod]))
    assert size == 3
    assert np.max(np.abs(np.mod(centre - tetra + 0.5, 1) - 0.5)) < 0.02
    assert M.main_basin(np.empty((0, 6))) == (0, None)
