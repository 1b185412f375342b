"""medaextra: the MedaExtra stick-insect hexapod thesis, rebuilt as a reproducible package.

The package does all the work behind the executable book in this repository. Its folders are the
data flow, and a lower layer never imports a higher one (``tests/test_layers.py``):

``data``         Kiel tracker files, the synthetic stand-in, foot loops, the manifest, published numbers
``body``         the insect's tables, the robot's geometry and masses, kinematics, URDF, joint trajectories
``control``      SO(2) CPG, RBF premotor networks, forward model, learner, feedback rules, controller
``sim``          the pybullet world, terrains, the one rollout loop and its trace, pictures
``analysis``     footfalls and gait metrics of a trace
``experiments``  walks, the MI sweep, the self-organization study, checks, benchmarks, shipped artefacts
``plots``        one module per figure topic

Below all of them sit the helpers ``legs`` (the one leg order), ``validation``, ``paths``,
``settings``, ``imports`` (the import graph), ``fingerprint`` (what a result depends on), ``cache``
and ``workers``; above them ``cli``/``commands``, ``notebook`` and ``bookcache``.

References. "thesis §N" and "thesis Table/Fig/Eq N" point into the thesis. A bare "§N.M" and "bug N"
point into the book's appendix *What the original implementation did* (``book/original.md``), which
records the original implementation's data, constants and results and numbers its discrepancies
with the thesis. ":cite:`key`" names an entry of ``book/references.bib``.
"""

import hashlib as _hashlib
from importlib.metadata import PackageNotFoundError
from importlib.metadata import version as _version
from pathlib import Path as _Path

try:
    __version__ = _version("medaextra")
except PackageNotFoundError:  # pragma: no cover - running from a source tree without install
    __version__ = "0+unknown"


def source_digests(root: _Path | None = None) -> dict[str, str]:
    """sha256 of every source file of the package, by path relative to the package folder."""
    pkg = _Path(__file__).resolve().parent if root is None else _Path(root)
    return {p.relative_to(pkg).as_posix(): _hashlib.sha256(p.read_bytes()).hexdigest()
            for p in sorted(pkg.rglob("*.py")) if "__pycache__" not in p.parts}


SOURCES_AT_IMPORT: dict[str, str] = source_digests()
"""The package's sources as they were when this process first imported it (:mod:`medaextra.cache`
refuses to key results on sources that changed after that: the process may run older code)."""

__all__ = ["__version__", "source_digests", "SOURCES_AT_IMPORT"]
