"""The explorer: its parameters, one walk, and the widget's callback driven once (fast settings)."""

import pytest

from medaextra import explore as X
from medaextra.control.presets import EMERGENT_NEIGHBOUR_RATIO


def test_params_map_to_the_emergent_preset_and_reject_bad_values():
    p = X.ExploreParams(mi=0.15, alpha=0.03, rule="tegotae")
    cp = p.controller_params()
    assert cp.mi == 0.15 and cp.alpha == 0.03 and cp.feedback.rule == "tegotae"
    assert cp.feedback.neighbour_gain == pytest.approx(0.03 * EMERGENT_NEIGHBOUR_RATIO)
    assert X.ExploreParams(rule="local").controller_params().feedback.neighbour_gain == 0
    control = X.ExploreParams(alpha=0.0).controller_params()
    assert control.gate.mode == "none" and control.feedback.neighbour_gain == 0
    for field, value in (("mi", 0.5), ("alpha", -1.0), ("rule", "magic"), ("seed", -1), ("seconds", 1.0)):
        with pytest.raises(ValueError, match=f"ExploreParams.{field}"):
            X.ExploreParams(**{field: value})


@pytest.mark.slow
def test_the_widget_callback_runs_a_walk(monkeypatch):
    monkeypatch.setenv("MEDAEXTRA_FAST", "1")
    ui = X.Explorer(X.ExploreParams(seconds=6.0, seed=2))
    ui.mi.value, ui.alpha.value = 0.12, 0.02
    result = ui.run()
    assert result is ui.last and result.params.mi == pytest.approx(0.12) and result.params.alpha == pytest.approx(0.02)
    assert result.trace.t[-1] == pytest.approx(6.0, abs=0.011)
    assert result.clip.html.startswith("<video") and result.clip.size_bytes > 0
    assert "BL/s" in result.summary()
    gait_fig, phase_fig = X.figures(result)
    assert len(gait_fig.axes) >= 2 and phase_fig.axes[0].get_ylim() == (0, 1)
    ui.seconds.value = 6.0
    ui.mi.value = 0.2
    ui.alpha.value = 0.1
    assert ui.params().seconds == 6.0
