"""Explore it yourself: a short walk of the ``emergent`` preset with a reader's MI, feedback gain, rule,
seed and duration, shown as a video, a gait diagram and the relative phases (the book's last chapter).

:func:`explore` runs one walk and returns what to show; :class:`Explorer` wraps it in ipywidgets
controls for JupyterLab (``make lab``). The built book shows one static run: its pages have no kernel
behind them.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from medaextra.analysis.footfalls import footfalls
from medaextra.analysis.gait import analyse_footfalls
from medaextra.control.feedback import RULES
from medaextra.control.presets import EMERGENT_ALPHA, EMERGENT_MI, neighbour_gain_for
from medaextra.experiments.selforg import Cell
from medaextra.legs import LEGS
from medaextra.notebook import VideoClip, embed_video, video_settings
from medaextra.plots.style import LEG_COLOURS
from medaextra.plots.video import record
from medaextra.plots.walk import plot_gait
from medaextra.validation import check_choice, check_in_range, check_int

LIVE_ENV = "MEDAEXTRA_LIVE"
"""Set (to 1) by ``make lab``: the explorer notebook then shows its controls."""


@dataclass(frozen=True, kw_only=True)
class ExploreParams:
    """What a reader can change (defaults: the emergent preset's operating point): the controls of one
    walk, which is a :class:`~medaextra.experiments.selforg.Cell` of the ``emergent`` preset (:meth:`cell`).

    Attributes
    ----------
    mi : float
        CPG MI (the stance share follows it with the 0.2-s swing).
    alpha : float
        Own-load feedback gain; 0 switches every load coupling off (the control).
    rule : str
        Feedback rule (:data:`medaextra.control.feedback.RULES`); ``neighbour`` and ``tegotae`` use
        ``g = alpha x`` :data:`~medaextra.control.presets.EMERGENT_NEIGHBOUR_RATIO`.
    seed : int
        Random initial phases and force noise.
    seconds : float
        Simulated time, s (feedback starts at 3 s; 6 to 120).
    """

    mi: float = EMERGENT_MI
    alpha: float = EMERGENT_ALPHA
    rule: str = "tegotae"
    seed: int = 1
    seconds: float = 20.0

    def __post_init__(self) -> None:
        owner = "ExploreParams"
        check_in_range(owner, "mi", self.mi, 0.03, 0.2)
        check_in_range(owner, "alpha", self.alpha, 0.0, 0.2)
        check_choice(owner, "rule", self.rule, tuple(RULES))
        check_int(owner, "seed", self.seed, 0)
        check_in_range(owner, "seconds", self.seconds, 6.0, 120.0)

    def cell(self) -> Cell:
        """This walk as a cell: the ``emergent`` preset at this MI and alpha, with this rule (its neighbour
        gain ``g = alpha x`` the preset's ratio; 0 for ``local`` and for the control)."""
        gain = 0.0 if self.alpha == 0 or self.rule == "local" else neighbour_gain_for(self.alpha)
        return Cell(preset="emergent", alpha=self.alpha, mi=self.mi, seconds=self.seconds,
                    overrides=(("feedback.rule", self.rule), ("feedback.neighbour_gain", gain)))

    def controller_params(self):
        return self.cell().controller_params()


@dataclass(frozen=True)
class Exploration:
    """One explored walk: its trace, video, measured gait analysis and speed."""

    params: ExploreParams
    trace: object
    clip: VideoClip
    gait: object
    speed_bl_s: float

    def summary(self) -> str:
        g = self.gait
        phases = "-" if g.mean_phases is None else " ".join(f"{leg} {v:.2f}" for leg, v in zip(LEGS, g.mean_phases))
        return (f"MI {self.params.mi:g}, alpha {self.params.alpha:g}, rule {self.params.rule}, seed {self.params.seed}: "
                f"{self.speed_bl_s:.2f} BL/s; measured footfalls {'locked' if g.locked else 'not locked'}, "
                f"class {g.gait_class}; mean phases against LH: {phases}")


def explore(params: ExploreParams) -> Exploration:
    """Walk once with ``params`` and analyse the measured footfalls; the video shows the last 4 s."""
    cell = params.cell()
    cp, sim = cell.controller_params(), cell.sim_params()
    start = max(cp.learning_start_s, params.seconds - 4.0)
    clip = embed_video(lambda path: record(cp, path, seconds=params.seconds, seed=params.seed, sim=sim,
                                           windows=((start, params.seconds),), title=f"seed {params.seed}",
                                           **video_settings()))
    trace = clip.result[0]
    steps = footfalls(trace.foot_force, trace.dt, trace.weight_n)
    gait = analyse_footfalls(steps, trace.t, onset_s=cp.learning_start_s)
    return Exploration(params=params, trace=trace, clip=clip, gait=gait, speed_bl_s=float(trace.speed_bl_s))


def figures(result: Exploration):
    """The gait diagram (first and last seconds) and the relative phases per reference cycle."""
    import matplotlib.pyplot as plt

    t_end = result.params.seconds
    gait_fig = plot_gait({f"seed {result.params.seed}": result.trace}, [(3.0, min(6.0, t_end)), (t_end - 3.0, t_end)])
    fig, ax = plt.subplots(figsize=(6.0, 2.8), constrained_layout=True)
    phases = np.asarray(result.gait.phases, float)
    for i, leg in enumerate(LEGS[:5]):
        if phases.size:
            ax.plot(np.arange(len(phases)), phases[:, i], ".-", color=LEG_COLOURS[leg], label=leg)
    ax.set_xlabel("reference cycle (LH) after the feedback onset")
    ax.set_ylabel("phase against LH [cycles]")
    ax.set_ylim(0, 1)
    ax.legend(fontsize=7, ncol=5)
    return gait_fig, fig


class Explorer:
    """ipywidgets controls (MI, alpha, rule, seed, seconds) and a Run button; :meth:`run` is the
    button's callback (also callable directly, as the tests do)."""

    def __init__(self, params: ExploreParams | None = None):
        import ipywidgets as w

        p = params or ExploreParams()
        self.mi = w.FloatSlider(value=p.mi, min=0.03, max=0.2, step=0.01, description="MI")
        self.alpha = w.FloatSlider(value=p.alpha, min=0.0, max=0.1, step=0.005, description="alpha", readout_format=".3f")
        self.rule = w.Dropdown(options=list(RULES), value=p.rule, description="rule")
        self.seed = w.BoundedIntText(value=p.seed, min=0, max=10_000, description="seed")
        self.seconds = w.FloatSlider(value=p.seconds, min=6.0, max=60.0, step=1.0, description="seconds")
        self.button = w.Button(description="Run", button_style="primary")
        self.output = w.Output()
        self.button.on_click(self.run)
        self.widget = w.VBox([w.HBox([self.mi, self.alpha, self.rule]), w.HBox([self.seed, self.seconds, self.button]),
                              self.output])
        self.last: Exploration | None = None

    def params(self) -> ExploreParams:
        return ExploreParams(mi=float(self.mi.value), alpha=float(self.alpha.value), rule=str(self.rule.value),
                             seed=int(self.seed.value), seconds=float(self.seconds.value))

    def run(self, _button=None) -> Exploration | None:
        import matplotlib.pyplot as plt
        from IPython.display import HTML, display

        self.output.clear_output()
        with self.output:
            try:
                params = self.params()
            except ValueError as exc:
                print(f"cannot run: {exc}")
                return None
            print("walking ...")
            self.last = explore(params)
            self.output.clear_output()
            print(self.last.summary())
            display(HTML(self.last.clip.html))
            for fig in figures(self.last):
                display(fig)
                plt.close(fig)
        return self.last
