"""Trained premotor networks of all six legs: training and persistence.

A :class:`PremotorNetwork` holds, per leg, 40 centres in the CPG plane and the weights of the four
outputs (:data:`medaextra.control.rbf.OUTPUTS`). :func:`train` builds one from joint trajectories:

``thesis`` centres
    40 consecutive CPG states of a 100-step run from (0, 0.2), starting at a window ``s`` (0..59);
    the original hard-coded ``s = 8`` (bug 7). ``window="best"`` picks the window with the lowest
    total final delta-rule error over the three legs and four outputs.
``uniform`` centres
    40 states spread uniformly in time over one full period of the limit cycle at the operating MI,
    shifted by ``phase_offset`` cycles (bug 6: at MI 0.1 the thesis's 40 consecutive steps cover
    only 0.895 of a cycle).

Networks are saved as ``.npz`` (written with fixed zip timestamps, so regenerating a file gives the
same bytes) with their metadata (:func:`save`, :func:`load`). Which network a controller uses is
:mod:`medaextra.control.networks`.
"""

from __future__ import annotations

import io
import json
import time
import zipfile
from dataclasses import asdict, dataclass, field
from functools import cached_property
from pathlib import Path

import numpy as np

from medaextra.body.trajectories import (
    JointTrajectory,
)
from medaextra.control.rbf import (
    OUTPUTS,
    DeltaResult,
    RBFParams,
    closed_form,
    delta_rule,
    kernels,
    rmse,
    thesis_windows,
    uniform_centers,
)
from medaextra.control.phase import PhaseTable, centre_phase  # noqa: F401 (the network's phase)
from medaextra.legs import LEGS
from medaextra.paths import atomic_target
from medaextra.validation import invalid

FORMAT_VERSION: int = 1


@dataclass(frozen=True)
class PremotorNetwork:
    """RBF premotor networks of the six legs.

    Attributes
    ----------
    centers : array, shape (6, N, 2)
        Kernel centres in the (o1, o2) plane, per leg (LEGS order).
    weights : array, shape (6, N, 4)
        Output weights per leg, kernel and output (TC, CTr, FTi rad; contact label).
    params : RBFParams
    metadata : dict
        ``mi``, ``centers`` (method), ``window``, ``phase_offset``, ``method`` (delta/closed),
        ``preset``, ``source``.
    """
    centers: np.ndarray
    weights: np.ndarray
    params: RBFParams = field(default_factory=RBFParams)
    metadata: dict = field(default_factory=dict)

    def __post_init__(self) -> None:
        c, w = np.asarray(self.centers), np.asarray(self.weights)
        if c.ndim != 3 or c.shape[0] != 6 or c.shape[2] != 2:
            raise invalid("PremotorNetwork", "centers", c.shape, "shape (6, N, 2)")
        if w.shape != (6, c.shape[1], len(OUTPUTS)):
            raise invalid("PremotorNetwork", "weights", w.shape, f"shape (6, {c.shape[1]}, {len(OUTPUTS)})")
        if not (np.all(np.isfinite(c)) and np.all(np.isfinite(w))):
            raise invalid("PremotorNetwork", "weights", "non-finite values", "finite centres and weights")
        if not isinstance(self.params, RBFParams):
            raise invalid("PremotorNetwork", "params", self.params, "an RBFParams")
        if not isinstance(self.metadata, dict) or not all(isinstance(k, str) for k in self.metadata):
            raise invalid("PremotorNetwork", "metadata", self.metadata, "a dict with string keys")
        try:  # save() writes it as JSON: fail here, naming it, not there with a TypeError
            json.dumps(self.metadata, allow_nan=False)
        except (TypeError, ValueError, RecursionError) as exc:
            raise invalid("PremotorNetwork", "metadata", self.metadata,
                          f"JSON-serialisable values (strings, finite numbers, lists, dicts, None): {exc}") from None

    @cached_property
    def duty_factor(self) -> np.ndarray:
        """Stance fraction per leg, shape (6,): the share of centres whose contact label exceeds 0.5
        (computed on the first call; read-only)."""
        labels = self.predict(np.swapaxes(self.centers, 0, 1))[..., 3]  # (N, 6) at the centres
        duty = (labels > 0.5).mean(axis=0)
        duty.flags.writeable = False
        return duty

    def in_stance(self, o: np.ndarray) -> np.ndarray:
        """Commanded stance of CPG states ``o`` (..., 6, 2): the target phase (:meth:`phase`) below the leg's
        :attr:`duty_factor` (phase 0 is touch-down). Shape (..., 6), bool."""
        return self.phase(o) < self.duty_factor

    def phase(self, o: np.ndarray) -> np.ndarray:
        """Target phase (cycles, [0, 1)) the network associates with CPG states ``o`` (..., 6, 2);
        see :func:`centre_phase` (its centre angles are prepared on the first call)."""
        return self._phase_table(o)

    @cached_property
    def _phase_table(self) -> PhaseTable:
        return PhaseTable.of(self.centers)

    def predict(self, o: np.ndarray, denominators: np.ndarray | None = None) -> np.ndarray:
        """Outputs for CPG states ``o`` of shape (..., 6, 2): shape (..., 6, 4).

        ``denominators`` (shape (6,)) replaces the kernel denominator per leg, to evaluate the network
        as the original's online code did (``exp(-d^2 / sigma_leg)``, bug 2).
        """
        o = np.asarray(o, float)
        if denominators is None:
            phi = kernels(o[..., None, :], self.centers, self.params)[..., 0, :]
        else:
            d2 = ((o[..., None, :] - self.centers) ** 2).sum(axis=-1)  # (..., 6, N)
            phi = np.exp(-d2 / np.asarray(denominators, float)[:, None])
        return np.einsum("...ln,lnk->...lk", phi, self.weights)


def training_targets(traj: JointTrajectory) -> np.ndarray:
    """Targets of one cycle: the three joint angles and the stance label, shape (n, 6, 4)."""
    return np.concatenate([traj.angles, traj.stance[..., None].astype(float)], axis=-1)


@dataclass(frozen=True)
class Training:
    """A trained network with both methods' results.

    Attributes
    ----------
    delta, closed : PremotorNetwork
        Delta-rule and closed-form weights on the same centres.
    delta_result : DeltaResult (errors shape (epochs, 6, 4))
    rmse_delta, rmse_closed : array, shape (6, 4)
    targets : array, shape (N, 6, 4)
    inputs : array, shape (6, N, 2) (the CPG states paired with the targets)
    window : int or None
    window_scores : array, shape (60,) or None (:meth:`WindowScan.score` per window, when chosen)
    wall_s : float
    """
    delta: PremotorNetwork
    closed: PremotorNetwork
    delta_result: DeltaResult
    rmse_delta: np.ndarray
    rmse_closed: np.ndarray
    targets: np.ndarray
    inputs: np.ndarray
    window: int | None
    window_scores: np.ndarray | None
    wall_s: float

    def summary(self) -> dict:
        """Per leg and output: RMSE of both methods, epochs, convergence; plus window and wall time."""
        per = {}
        for i, leg in enumerate(LEGS):
            per[leg] = {out: {"rmse_delta": float(self.rmse_delta[i, j]), "rmse_closed": float(self.rmse_closed[i, j]),
                              "epochs": int(self.delta_result.epochs[i, j]),
                              "converged": bool(self.delta_result.converged[i, j])}
                        for j, out in enumerate(OUTPUTS)}
        return {"window": self.window, "wall_s": self.wall_s, "legs": per,
                **{k: self.delta.metadata[k] for k in ("mi", "centers", "phase_offset", "preset")}}


@dataclass(frozen=True)
class WindowScan:
    """The delta rule on every candidate window of the thesis's centre placement.

    Attributes
    ----------
    final_error : array, shape (60, 6, 4)
        Largest absolute error of the last epoch, per window, leg and output.
    epochs : array, shape (60, 6, 4), int
    converged : array, shape (60, 6, 4), bool
    wall_s : float
    """
    final_error: np.ndarray
    epochs: np.ndarray
    converged: np.ndarray
    wall_s: float

    def score(self, outputs: str = "all") -> np.ndarray:
        """Sum of final errors over the right legs and the outputs (``"all"`` or ``"joints"``), shape (60,).

        The right legs only, as the original trained three networks (the left legs reused them).
        """
        k = slice(None) if outputs == "all" else slice(0, 3)
        return self.final_error[:, :3, k].sum(axis=(1, 2))


def window_sweep(targets: np.ndarray, mi: float = 0.1, params: RBFParams | None = None) -> WindowScan:
    """The thesis's window search: the delta rule on every 40-step window of a 100-step CPG run.

    Parameters
    ----------
    targets : array, shape (40, 6, 4)
    """
    p = params or RBFParams()
    t0 = time.perf_counter()
    win = thesis_windows(mi, n=p.n_kernels)  # (60, 40, 2)
    K = kernels(win, win, p)  # (60, 40, 40)
    T = targets.reshape(targets.shape[0], -1)  # (40, 24)
    # left legs usually repeat the right legs' targets: train each distinct column once
    uniq, inverse = np.unique(T, axis=1, return_inverse=True)
    inverse = np.ravel(inverse)
    res = delta_rule(K, np.broadcast_to(uniq, (len(win),) + uniq.shape), p, history=False)
    shape = (len(win), 6, len(OUTPUTS))
    return WindowScan(final_error=res.last_error[..., inverse].reshape(shape),
                      epochs=res.epochs[..., inverse].reshape(shape),
                      converged=res.converged[..., inverse].reshape(shape), wall_s=time.perf_counter() - t0)


def train(traj: JointTrajectory, centers: str = "thesis", mi: float = 0.1, window="best", phase_offset: float = 0.0,
          params: RBFParams | None = None, preset: str = "") -> Training:
    """Train the six legs' networks on one cycle of joint trajectories.

    Parameters
    ----------
    traj : JointTrajectory with ``params.n_kernels`` samples
    centers : ``"thesis"`` (a 40-step window of a 100-step run) or ``"uniform"`` (one full period)
    mi : float
        Operating MI of the CPG the centres come from.
    window : ``"best"`` or int
        Thesis centres only: the window start (the original used 8).
    phase_offset : float or sequence of 6 floats
        Uniform centres only: cycles by which the centres are shifted along the limit cycle (per leg
        when a sequence is given).
    """
    p = params or RBFParams()
    if traj.n != p.n_kernels:
        raise invalid("train", "traj", f"{traj.n} samples", f"{p.n_kernels} samples (one per kernel)")
    if centers not in ("thesis", "uniform"):
        raise invalid("train", "centers", centers, "'thesis' or 'uniform'")
    t0 = time.perf_counter()
    targets = training_targets(traj)  # (40, 6, 4)
    scores = None
    if centers == "thesis":
        wins = thesis_windows(mi, n=p.n_kernels)
        if window == "best":
            scores = window_sweep(targets, mi, p).score()
            window = int(np.argmin(scores))
        elif not isinstance(window, (int, np.integer)) or not 0 <= int(window) < len(wins):
            raise invalid("train", "window", window, f"'best' or an integer in [0, {len(wins) - 1}]")
        window = int(window)
        c = wins[window]
    else:
        if window != "best":
            raise invalid("train", "window", window, "'best' (windows belong to the thesis centres)")
        window = None
        offsets = np.broadcast_to(np.asarray(phase_offset, float), (6,))
        if np.all(offsets == offsets[0]):
            c = uniform_centers(mi, p.n_kernels, float(offsets[0]))
        else:  # one centre set per leg
            c = np.stack([uniform_centers(mi, p.n_kernels, float(f)) for f in offsets])
    centers6 = np.broadcast_to(c, (6,) + c.shape[-2:]).copy()
    Kb = kernels(centers6, centers6, p)  # (6, 40, 40)
    T = np.moveaxis(targets, 0, 1)  # (6, 40, 4)
    res = delta_rule(Kb, T, p)
    w_closed = closed_form(Kb, T, p)
    wall = time.perf_counter() - t0
    meta = {"mi": mi, "centers": centers, "window": window,
            "phase_offset": (np.asarray(phase_offset, float).tolist() if centers == "uniform" else None),
            "preset": preset or traj.preset, "trajectories": traj.preset, "source": traj.source}
    # No hash of the trained floats: they differ between CPUs in the last bits (BLAS kernels), and the
    # metadata says only what is the same on every machine.
    return Training(
        delta=PremotorNetwork(centers6, res.weights, p, {**meta, "method": "delta"}),
        closed=PremotorNetwork(centers6, w_closed, p, {**meta, "method": "closed"}),
        delta_result=res, rmse_delta=rmse(Kb, res.weights, T), rmse_closed=rmse(Kb, w_closed, T),
        targets=targets, inputs=centers6, window=window, window_scores=scores, wall_s=wall,
    )


_KEYS = ("centers", "weights", "params", "metadata")


_FIXED_TIME = (1980, 1, 1, 0, 0, 0)


def _npy_bytes(a: np.ndarray) -> bytes:
    buf = io.BytesIO()
    np.lib.format.write_array(buf, np.ascontiguousarray(a), allow_pickle=False)
    return buf.getvalue()


def save(net: PremotorNetwork, path: Path | str, overwrite: bool = True) -> Path:
    """Write ``net`` as ``.npz`` atomically (a temporary file renamed into place), byte-reproducibly.

    An existing file is replaced only with ``overwrite``; a directory, link or device never is."""
    path = Path(path)
    if path.suffix != ".npz":
        raise invalid("save", "path", str(path), "a file name ending in .npz")
    text = {"params": json.dumps(asdict(net.params), sort_keys=True),
            "metadata": json.dumps({"format_version": FORMAT_VERSION, **net.metadata}, sort_keys=True)}
    entries = {"centers": np.asarray(net.centers, float), "weights": np.asarray(net.weights, float),
               **{k: np.frombuffer(v.encode(), dtype=np.uint8) for k, v in text.items()}}
    with atomic_target(path, overwrite) as tmp, zipfile.ZipFile(tmp, "w", compression=zipfile.ZIP_DEFLATED) as zf:
        for key in _KEYS:
            info = zipfile.ZipInfo(f"{key}.npy", date_time=_FIXED_TIME)
            info.compress_type = zipfile.ZIP_DEFLATED
            info.external_attr = 0o644 << 16
            zf.writestr(info, _npy_bytes(entries[key]))
    return path


def load(path: Path | str) -> PremotorNetwork:
    """Read a network written by :func:`save`; errors name the file and the problem."""
    path = Path(path)
    if not path.is_file():
        raise FileNotFoundError(f"{path}: no such file")
    if not zipfile.is_zipfile(path):
        raise ValueError(f"{path}: not a readable premotor network file (not an .npz archive)")
    try:
        with np.load(path, allow_pickle=False) as z:
            missing = [k for k in _KEYS if k not in z.files]
            if missing:
                raise ValueError(f"{path}: not a premotor network file (missing {', '.join(missing)})")
            centers, weights = z["centers"], z["weights"]
            params = json.loads(z["params"].tobytes().decode())
            meta = json.loads(z["metadata"].tobytes().decode())
        if centers.dtype.kind != "f" or weights.dtype.kind != "f":
            raise ValueError(f"{path}: centres and weights must be float arrays")
        if not isinstance(params, dict) or not isinstance(meta, dict):
            raise ValueError(f"{path}: params and metadata must be JSON objects")
    except ValueError as exc:
        if str(exc).startswith(str(path)):
            raise
        raise ValueError(f"{path}: not a readable premotor network file ({exc})") from None
    except Exception as exc:  # a damaged archive fails in zlib, zipfile or numpy's header parser
        raise ValueError(f"{path}: not a readable premotor network file ({type(exc).__name__}: {exc})") from None
    if meta.get("format_version") != FORMAT_VERSION:
        raise ValueError(f"{path}: format_version {meta.get('format_version')!r}, expected {FORMAT_VERSION}")
    meta.pop("format_version")
    if params.pop("kernel", "2sigma2") != "2sigma2":  # written before the online kernel became an evaluation choice
        raise ValueError(f"{path}: trained with the kernel exp(-d^2 / sigma); evaluate a network trained with "
                         "exp(-d^2 / (2 sigma^2)) online with online_denominators('sigma') instead")
    try:
        return PremotorNetwork(centers, weights, RBFParams(**params), meta)
    except (TypeError, ValueError) as exc:
        raise ValueError(f"{path}: {exc}") from None
