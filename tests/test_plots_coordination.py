import matplotlib

matplotlib.use("Agg")
import numpy as np

from medaextra.experiments.coordination import PhaseResponse
from medaextra.plots.coordination import plot_phase_response, plot_transitions


def test_phase_response_draws_each_receiver_and_shades_the_swing():
    shift = np.zeros((4, 6))
    shift[:, 4] = [0.0, 0.1, -0.1, 0.2]
    r = PhaseResponse(leg="LM", pulse_phases=np.array([0.0, 0.25, 0.5, 0.75]), receiver_phases=np.zeros((4, 6)),
                      shift=shift, drive_s=0.05, duty=0.6)
    fig = plot_phase_response({"a": r, "b": r})
    ax = fig.axes[0]
    assert len(ax.lines) == 4 + 1  # four receivers and the zero line
    assert np.allclose(ax.lines[0].get_ydata(), [0.0, 0.1, -0.1, 0.2])  # LM first
    assert len(ax.patches) == 1 and len(fig.axes) == 2


def test_transitions_stack_the_class_shares():
    fig = plot_transitions([0.05, 0.1], {"tripod": np.array([0.0, 0.9]), "unclassified": np.array([0.8, 0.1])},
                           [0.7, 0.55])
    left, right = fig.axes
    heights = [p.get_height() for p in left.patches]
    assert np.allclose(heights, [0.0, 0.9, 0.8, 0.1])
    assert np.allclose(right.lines[0].get_ydata(), [0.7, 0.55])
