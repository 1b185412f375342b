"""Groups of phase vectors that are one pattern: chapter 9's "cluster" of seeds and its mean.

Two phase vectors (6,) of lift-off phases relative to LH, cycles, are one pattern when every leg lies
within :data:`~medaextra.analysis.gait.PATTERN_TOLERANCE_CYCLES` of the other's, a vector's left-right
mirror image counting as the same pattern (the body is symmetric). The reduced model's vectorised form
of the same cluster, for many starts at once, is :func:`medaextra.analysis.phase_model.main_basin`.
"""

from __future__ import annotations

import numpy as np

from medaextra.analysis.gait import PATTERN_TOLERANCE_CYCLES, circular_mean, mirror_phases, phase_distance


def _cluster(vectors: list[np.ndarray], tolerance: float, mirror: bool) -> tuple[int | None, list[int]]:
    """The largest cluster's centre (an index into ``vectors``, None without a finite vector) and members."""
    vs = [np.asarray(v, float) for v in vectors]
    centre, best = None, []
    for c, v_c in enumerate(vs):
        if not np.all(np.isfinite(v_c)):
            continue
        group = []
        for j, v in enumerate(vs):
            if not np.all(np.isfinite(v)):
                continue
            d = phase_distance(v, v_c)
            if mirror:
                d = min(d, phase_distance(mirror_phases(v), v_c))
            if d <= tolerance:
                group.append(j)
        if len(group) > len(best):
            centre, best = c, group
    return centre, best


def largest_cluster(vectors: list[np.ndarray], tolerance: float = PATTERN_TOLERANCE_CYCLES,
                    mirror: bool = True) -> list[int]:
    """Indices of the largest group of phase vectors within ``tolerance`` cycles (max over legs) of one
    member, counting a vector's left-right mirror as the same pattern (chapter 9's "cluster")."""
    return _cluster(vectors, tolerance, mirror)[1]


def cluster_pattern(vectors: list[np.ndarray], tolerance: float = PATTERN_TOLERANCE_CYCLES) -> np.ndarray | None:
    """The circular mean (6,), cycles, of the :func:`largest_cluster` (mirrors counted), each member taken
    in the orientation, its own or its left-right mirror image's, nearer the cluster's centre: mirror
    images of one pattern are not averaged into a pattern no member walks. None without a finite vector."""
    centre, members = _cluster(vectors, tolerance, True)
    if centre is None:
        return None
    c = np.asarray(vectors[centre], float)
    oriented = []
    for j in members:
        v = np.asarray(vectors[j], float)
        m = mirror_phases(v)
        oriented.append(m if phase_distance(m, c) < phase_distance(v, c) else v)
    return circular_mean(np.array(oriented), axis=0)
