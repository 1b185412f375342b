"""The presets' networks: how well they fit their samples and how smoothly they follow a running CPG."""

import numpy as np
import pytest

from medaextra.control import networks
from medaextra.control.rbf import OUTPUTS


@pytest.fixture(scope="module")
def thesis():
    return networks.preset_training("thesis")


def test_fit_table_has_a_row_per_preset_right_leg_and_output(thesis):
    table = networks.fit_table({"thesis": thesis, "again": thesis})
    assert table.index.names == ["preset", "leg", "output"] and len(table) == 2 * 3 * len(OUTPUTS)
    row = table.loc[("thesis", "RM", OUTPUTS[2])]
    assert row["RMSE delta rule"] == thesis.rmse_delta[1, 2] and row["RMSE closed form"] == thesis.rmse_closed[1, 2]
    assert row["epochs"] == thesis.delta_result.epochs[1, 2]


def test_output_jump_is_the_largest_step_of_one_output_in_degrees():
    out = np.zeros((200, 6, 4))
    out[150:, 0, 2] = np.radians(3.0)  # one jump of 3 deg on RF FTi after step 100
    out[50, 0, 2] = np.radians(90.0)  # before step 100: not on the limit cycle, not counted
    assert networks.output_jump_deg(out) == pytest.approx(3.0)
    assert networks.output_jump_deg(out, after=0) == pytest.approx(90.0)
    assert networks.output_jump_deg(out, leg=1) == 0.0


def test_same_weights_allows_rounding_of_the_scale_not_a_real_change():
    from dataclasses import replace

    net = networks.shipped_network("corrected")
    scale = np.abs(net.weights).max()
    small = np.unravel_index(np.argmin(np.abs(net.weights) + (net.weights == 0)), net.weights.shape)

    def moved(index, by):
        w = net.weights.copy()
        w[index] += by
        return replace(net, weights=w)

    assert networks.same_weights(net, net)
    # a weight near zero moved by far more than 1e-9 of itself, but by 1e-10 of the scale: rounding
    assert abs(1e-10 * scale) > 1e-9 * abs(net.weights[small])
    assert networks.same_weights(net, moved(small, 1e-10 * scale))
    assert not networks.same_weights(net, moved((2, 7, 1), 1e-6 * scale))  # a retrained network
    fewer = replace(net, centers=net.centers[:, :-1], weights=net.weights[:, :-1])
    assert not networks.same_weights(net, fewer)
