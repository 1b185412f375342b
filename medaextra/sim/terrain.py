"""The ground the robot stands on: one frozen class per kind of terrain.

A terrain builds its bodies in the simulator's pybullet world (:meth:`Terrain.build`, called before the
robot is loaded) and says how high the ground is under a point (:meth:`Terrain.height_at`, used to
release the robot just above it and to tell a body that went through the ground). The foot forces are
measured against every body it builds. A new terrain is one subclass with these two methods, chosen
with ``SimParams(terrain=...)``.

:class:`Plane` is the thesis's floor (§2.4). :class:`Slope` tilts it about the lateral axis, uphill in
the walking direction. :class:`Rough` strews it with blocks of random height.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from medaextra.validation import check_in_range, check_int, check_positive, invalid

FLOOR_RGBA: tuple[float, float, float, float] = (0.82, 0.82, 0.78, 1.0)
BLOCK_RGBA: tuple[float, float, float, float] = (0.7, 0.68, 0.6, 1.0)
FLOOR_HALF_EXTENT_M: float = 10.0
"""Half the side of the floor's visible square, m (the collision plane itself is unbounded)."""


@dataclass(frozen=True, kw_only=True)
class Terrain:
    """Base class of the terrains: friction and restitution of the ground.

    Attributes
    ----------
    friction : float
        Lateral friction coefficient of the ground; Bullet multiplies it with the foot's (§2.4: the
        floor 1.0, the feet 0.5, so the scene's 0.5).
    restitution : float
        Restitution of the ground (§2.4: 0.5; the robot's links have 0, and Bullet multiplies them too).
    """

    friction: float = 1.0  # §2.4: floor 1.0 (product with the feet's 0.5: 0.5)
    restitution: float = 0.5  # §2.4

    def __post_init__(self) -> None:
        owner = type(self).__name__
        check_in_range(owner, "friction", self.friction, 0.0, 10.0, low_open=True)  # rubber on concrete ~1
        check_in_range(owner, "restitution", self.restitution, 0.0, 1.0)

    def build(self, call: Callable, pb) -> tuple[int, ...]:
        """Create the terrain's bodies with ``call(pb.function, *args, **kw)`` (the simulator's client);
        return their body ids."""
        raise NotImplementedError

    def height_at(self, x, y) -> np.ndarray:
        """Ground height (m, world z) under the world points ``(x, y)`` (arrays of one shape, m)."""
        raise NotImplementedError

    def height_under(self, x: float, y: float) -> float:
        """:meth:`height_at` of one point, as a float (m)."""
        return float(self.height_at(x, y))

    def _surface(self, call: Callable, pb, orientation=(0.0, 0.0, 0.0, 1.0)) -> int:
        col = call(pb.createCollisionShape, pb.GEOM_PLANE)
        vis = call(pb.createVisualShape, pb.GEOM_BOX, halfExtents=[FLOOR_HALF_EXTENT_M, FLOOR_HALF_EXTENT_M, 0.001],
                   rgbaColor=list(FLOOR_RGBA))
        body = call(pb.createMultiBody, baseMass=0.0, baseCollisionShapeIndex=col, baseVisualShapeIndex=vis,
                    basePosition=[0, 0, 0], baseOrientation=list(orientation))
        call(pb.changeDynamics, body, -1, lateralFriction=self.friction, restitution=self.restitution)
        return body


@dataclass(frozen=True, kw_only=True)
class Plane(Terrain):
    """A level floor through z = 0 (the thesis's scene)."""

    def build(self, call: Callable, pb) -> tuple[int, ...]:
        return (self._surface(call, pb),)

    def height_at(self, x, y) -> np.ndarray:
        return np.zeros(np.broadcast(np.asarray(x, float), np.asarray(y, float)).shape)

    def height_under(self, x: float, y: float) -> float:
        return 0.0  # the floor everywhere (the simulator asks every tick: no arrays)


@dataclass(frozen=True, kw_only=True)
class Slope(Terrain):
    """A plane through the origin that rises by ``angle_deg`` along +x (uphill when walking forward).

    Attributes
    ----------
    angle_deg : float
        Inclination, degrees (negative: downhill), at most 30 in magnitude.
    """

    angle_deg: float = 5.0  # design choice: a gentle incline

    def __post_init__(self) -> None:
        super().__post_init__()
        check_in_range("Slope", "angle_deg", self.angle_deg, -30.0, 30.0)

    def build(self, call: Callable, pb) -> tuple[int, ...]:
        half = -math.radians(self.angle_deg) / 2.0  # a rotation of -angle about y lifts the +x side
        return (self._surface(call, pb, (0.0, math.sin(half), 0.0, math.cos(half))),)

    def height_at(self, x, y) -> np.ndarray:
        x = np.asarray(x, float)
        return np.broadcast_to(x * math.tan(math.radians(self.angle_deg)), np.broadcast(x, np.asarray(y)).shape).copy()


@dataclass(frozen=True, kw_only=True)
class Rough(Terrain):
    """The level floor strewn with square blocks of random height: rough ground.

    The square of side ``extent_m`` around the origin is cut into ``block_m`` cells; each cell's top lies
    at a height drawn uniformly from ``levels + 1`` steps between 0 and ``max_height_m`` (0: bare floor),
    from ``seed``. Outside the square the floor is level. The blocks are one Bullet height field sampled
    every ``resolution_m``: flat on each block, with a ramp one sample wide down from a higher block's edge.

    Attributes
    ----------
    max_height_m : float
        Highest block, m.
    block_m : float
        Side of a block, m (a multiple of ``resolution_m``).
    extent_m : float
        Side of the rough square, m (a multiple of ``block_m``).
    resolution_m : float
        Sample spacing of the height field, m.
    levels : int
        Height steps (``max_height_m / levels`` apart).
    seed : int
        Seed of the block heights.
    """

    max_height_m: float = 0.01  # rough ground: random blocks up to 1 cm
    block_m: float = 0.1  # design choice: about the length of a foot's stance stroke
    extent_m: float = 8.0  # design choice: a 40-s walk stays inside (about 10 m of path, turning)
    resolution_m: float = 0.02
    levels: int = 10
    seed: int = 0

    def __post_init__(self) -> None:
        super().__post_init__()
        check_in_range("Rough", "max_height_m", self.max_height_m, 0.0, 0.1, low_open=True)
        check_in_range("Rough", "resolution_m", self.resolution_m, 0.005, 0.1)
        check_in_range("Rough", "block_m", self.block_m, self.resolution_m, 1.0)
        check_in_range("Rough", "extent_m", self.extent_m, self.block_m, 20.0)
        for name, whole, part in (("block_m", self.block_m, self.resolution_m), ("extent_m", self.extent_m, self.block_m)):
            if abs(whole / part - round(whole / part)) > 1e-6:
                raise invalid("Rough", name, whole, f"a whole multiple of {part}")
        check_int("Rough", "levels", self.levels, 1, 100)
        check_int("Rough", "seed", self.seed, 0)

    @property
    def cells(self) -> int:
        """Blocks per side."""
        return int(round(self.extent_m / self.block_m))

    def heights(self) -> np.ndarray:
        """Block top heights, shape (cells, cells), m; ``[i, j]`` is the i-th block along x, j-th along y."""
        steps = np.random.default_rng(self.seed).integers(0, self.levels + 1, (self.cells, self.cells))
        return steps * (self.max_height_m / self.levels)

    def _blocks(self, v: np.ndarray, pad: float) -> tuple[np.ndarray, np.ndarray]:
        """Indices of the first and last block within ``pad`` of the coordinates ``v`` (clipped)."""
        u = (v + self.extent_m / 2) / self.block_m
        lo = np.floor(u - pad / self.block_m + 1e-9).astype(int)
        hi = np.floor(u + pad / self.block_m - 1e-9).astype(int)
        return np.clip(lo, 0, self.cells - 1), np.clip(hi, 0, self.cells - 1)

    def _highest(self, x: np.ndarray, y: np.ndarray, pad: float) -> np.ndarray:
        """The highest block within ``pad`` of each point (0 outside the square)."""
        h = self.heights()
        x0, x1 = self._blocks(x, pad)
        y0, y1 = self._blocks(y, pad)
        out = np.maximum.reduce([h[a, b] for a in (x0, x1) for b in (y0, y1)])
        inside = (np.abs(x) < self.extent_m / 2 + pad) & (np.abs(y) < self.extent_m / 2 + pad)
        return np.where(inside, out, 0.0)

    def build(self, call: Callable, pb) -> tuple[int, ...]:
        n = int(round(self.extent_m / self.resolution_m)) + 1
        k = np.arange(n) * self.resolution_m - self.extent_m / 2
        gx, gy = np.meshgrid(k, k, indexing="ij")
        samples = self._highest(gx, gy, 1e-6)  # a sample on a block edge takes the higher block
        col = call(pb.createCollisionShape, pb.GEOM_HEIGHTFIELD, meshScale=[self.resolution_m, self.resolution_m, 1.0],
                   heightfieldData=samples.T.ravel().tolist(), numHeightfieldRows=n, numHeightfieldColumns=n)
        top = float(samples.max())
        body = call(pb.createMultiBody, baseMass=0.0, baseCollisionShapeIndex=col,
                    basePosition=[0.0, 0.0, top / 2])  # Bullet centres a height field on its height range
        call(pb.changeVisualShape, body, -1, rgbaColor=list(BLOCK_RGBA))
        call(pb.changeDynamics, body, -1, lateralFriction=self.friction, restitution=self.restitution)
        return (self._surface(call, pb), body)

    def height_at(self, x, y) -> np.ndarray:
        """The block height under each point; within one sample of a higher block's edge, that block's
        height (an upper bound on the ramp there)."""
        x, y = np.broadcast_arrays(np.asarray(x, float), np.asarray(y, float))
        return self._highest(x, y, self.resolution_m)


TERRAINS: dict[str, type] = {"plane": Plane, "slope": Slope, "rough": Rough}
"""The grounds an experiment can walk on, by name (each with its defaults; a new ground is one entry)."""
