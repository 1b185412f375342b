"""medaextra: the MedaExtra stick-insect hexapod thesis, rebuilt as a reproducible package.

The package does all the work behind the executable book in this repository: insect data
(:mod:`medaextra.morphology`), the one leg order (:mod:`medaextra.legs`) and notebook glue
(:mod:`medaextra.notebook`). Later chapters add traces, kinematics, the pybullet robot, the
SO(2) CPG, the RBF premotor network and the online learner.
"""

from importlib.metadata import PackageNotFoundError, version as _version

try:
    __version__ = _version("medaextra")
except PackageNotFoundError:  # pragma: no cover - running from a source tree without install
    __version__ = "0+unknown"

__all__ = ["__version__"]
