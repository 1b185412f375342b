"""The forward model of foot contact (thesis §3.2.3; §4.3 steps 6-7 of the original, bug 3).

Each leg's premotor network has a fourth output, FP, trained on the stance label (1 in stance). The
forward model turns it into a predicted contact ``G`` in two stages:

P1, a low-pass filter, every tick: ``lp <- lambda * FP + (1 - lambda) * lp`` with ``lambda = 0.3``.
P2, a threshold: the original predicts contact when ``lp <= epsilon = 0.005`` (``polarity="thesis"``),
    a rule inherited from a predecessor whose FP was the foot's height (low = on the ground). With
    FP trained on the stance label that predicts contact in *swing* (bug 3). ``polarity="intended"``
    predicts contact when ``lp > threshold`` (0.5).

The prediction error compared with the measured contact ``c`` is ``e = |G - c|`` (:func:`contact_error`).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from medaextra.validation import check_choice, check_finite, check_in_range


@dataclass(frozen=True, kw_only=True)
class ForwardModelParams:
    """P1/P2 constants.

    Attributes
    ----------
    lam : float
        P1 low-pass weight of the new sample (§4.3: 0.3).
    polarity : ``"thesis"`` or ``"intended"``
        ``thesis``: G = 1 when lp <= ``epsilon`` (bug 3); ``intended``: G = 1 when lp > ``threshold``.
    epsilon : float
        The thesis's P2 threshold (§4.3: 0.005).
    threshold : float
        The intended P2 threshold on the low-passed stance label.
    """

    lam: float = 0.3  # §4.3 step 6: lp = 0.3 out_3 + 0.7 lp
    polarity: str = "thesis"
    epsilon: float = 0.005  # §4.3 step 6
    threshold: float = 0.5

    def __post_init__(self) -> None:
        owner = "ForwardModelParams"
        check_in_range(owner, "lam", self.lam, 1e-9, 1.0)
        check_choice(owner, "polarity", self.polarity, ("thesis", "intended"))
        # thresholds on the low-passed 0/1 stance label, which stays in [0, 1]
        check_in_range(owner, "epsilon", self.epsilon, 0.0, 1.0)
        check_in_range(owner, "threshold", self.threshold, 0.0, 1.0)


def forward_model_step(lp: np.ndarray, fp: np.ndarray, params: ForwardModelParams) -> tuple[np.ndarray, np.ndarray]:
    """One tick of P1 and P2 for any number of legs.

    Parameters
    ----------
    lp : array, shape (6,)
        Low-passed FP of the previous tick.
    fp : array, shape (6,)
        The network's FP output this tick.

    Returns
    -------
    lp_next : array, shape (6,)
    predicted : array, shape (6,), float (0 or 1)
    """
    lp_next = params.lam * np.asarray(fp, float) + (1.0 - params.lam) * np.asarray(lp, float)
    if params.polarity == "thesis":
        g = lp_next <= params.epsilon
    else:
        g = lp_next > params.threshold
    return lp_next, g.astype(float)


def contact_error(predicted: np.ndarray, contact: np.ndarray) -> np.ndarray:
    """``e = |G - c|``, shape like the inputs."""
    return np.abs(np.asarray(predicted, float) - np.asarray(contact, float))
