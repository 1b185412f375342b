"""Tests for medaextra.analysis.clusters: one pattern, mirror images included, and its mean."""

import numpy as np

from medaextra.analysis import clusters as C
from medaextra.analysis import gait as G
from medaextra.analysis.phase_model import main_basin


def test_largest_cluster_counts_mirrors():
    t = np.array(G.TEMPLATES["tetrapod"])
    vs = [t, G.mirror_phases(t), t + 0.02, np.array([0.1, 0.3, 0.9, 0.55, 0.75, 0.0])]
    assert sorted(C.largest_cluster(vs)) == [0, 1, 2]
    assert len(C.largest_cluster(vs, mirror=False)) == 2


def test_cluster_pattern_does_not_average_mirror_images():
    t = np.array(G.TEMPLATES["tetrapod"])
    vs = [t, G.mirror_phases(t), G.mirror_phases(t), t, np.array([0.1, 0.3, 0.9, 0.55, 0.75, 0.0])]
    mean = C.cluster_pattern(vs)  # centre: the first member, the tetrapod; its mirror images taken mirrored
    assert G.phase_distance(mean, t) < 1e-9
    naive = G.circular_mean(np.array(vs[:4]), axis=0)  # what averaging the members as they come gives
    assert min(G.phase_distance(naive, t), G.phase_distance(naive, G.mirror_phases(t))) > 0.1
    assert C.cluster_pattern([np.full(6, np.nan)]) is None and C.cluster_pattern([]) is None


def test_cluster_pattern_agrees_with_the_models_vectorised_basin():
    rng = np.random.default_rng(3)
    t = np.array(G.TEMPLATES["tetrapod"])
    vs = [np.mod((G.mirror_phases(t) if k % 3 else t) + rng.normal(0, 0.02, 6) * (np.arange(6) < 5), 1)
          for k in range(9)] + [rng.random(6) for _ in range(4)]
    size, centre = main_basin(np.array(vs))
    assert size == len(C.largest_cluster(vs)) == 9
    assert G.phase_distance(C.cluster_pattern(vs), centre) < 1e-12
