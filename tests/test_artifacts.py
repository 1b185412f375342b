"""The shipped networks regenerate: byte-identical on one machine, numerically equal on any other.

Both training methods go through BLAS/LAPACK (the closed form's SVD, the delta rule's solves and matrix
products), whose kernels round differently on different CPUs. The closed form is a ridge-regularised
solve (ridge 1e-6): its filter factors s / (s^2 + ridge) amplify a relative perturbation of the kernel
matrix by at most s_max / (2 sqrt(ridge)) ~ 2.4e3 (s_max ~ 4.8), so rounding (2.2e-16) moves the weights
by about 5e-13 of their scale; seen across two CPUs: 5.4e-13 (corrected) and 3.2e-13 (thesis, delta rule)
of the largest weight. The tolerance, 1e-9 of each network's largest weight
(:data:`medaextra.control.networks.WEIGHT_TOLERANCE`, which chapter 5's check uses too), is over a thousand
times that and still far below anything a walk resolves in the weights' own units (rad per kernel).
"""

import numpy as np

from medaextra.control import networks as N
from medaextra.control import premotor as PM
from medaextra.experiments import artifacts
from medaextra.paths import DATA_DIR

WEIGHT_RTOL = N.WEIGHT_TOLERANCE  # of the network's largest |weight|; see the module docstring
CENTRE_ATOL = 1e-12  # centres are O(1) CPG outputs from cos/sin of the limit cycle


def test_shipped_networks_regenerate(tmp_path):
    artifacts.regenerate_shipped(tmp_path / "a")
    artifacts.regenerate_shipped(tmp_path / "b")
    for name in N.DERIVED.values():
        a, b = (tmp_path / "a" / name).read_bytes(), (tmp_path / "b" / name).read_bytes()
        assert a == b  # bit-identical on one machine
        shipped = PM.load(DATA_DIR / "derived" / name)
        fresh = PM.load(tmp_path / "a" / name)
        assert fresh.weights.shape == shipped.weights.shape
        scale = np.abs(shipped.weights).max()
        np.testing.assert_allclose(fresh.weights, shipped.weights, rtol=0, atol=WEIGHT_RTOL * scale)
        np.testing.assert_allclose(fresh.centers, shipped.centers, rtol=0, atol=CENTRE_ATOL)
        assert fresh.params == shipped.params
        assert fresh.metadata == shipped.metadata  # nothing in it depends on the machine's rounding
    assert N.shipped_network("thesis").metadata["window"] == 8


def test_the_tolerance_would_catch_a_real_change(tmp_path):
    """A weight moved by 1e-6 of the scale (a retrained network, not rounding) fails the comparison."""
    shipped = PM.load(DATA_DIR / "derived" / N.DERIVED["corrected"])
    scale = np.abs(shipped.weights).max()
    moved = shipped.weights.copy()
    moved[2, 7, 1] += 1e-6 * scale
    assert np.abs(moved - shipped.weights).max() > WEIGHT_RTOL * scale


def test_metadata_holds_no_hash_of_float_bits():
    for name in N.DERIVED.values():
        meta = PM.load(DATA_DIR / "derived" / name).metadata
        assert not any("sha" in k or "hash" in k for k in meta), meta
