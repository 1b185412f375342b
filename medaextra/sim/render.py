"""Pictures of the simulated robot: a TinyRenderer camera, named views, the book's start-pose pictures."""

from __future__ import annotations

import numpy as np

from medaextra.sim.frames import quat_to_matrix
from medaextra.sim.physics import SimParams
from medaextra.sim.rollout import Hold, run
from medaextra.sim.world import Observation, Simulator
from medaextra.validation import invalid

VIEWS: dict[str, dict] = {
    "perspective": {"yaw_deg": 35.0, "pitch_deg": -25.0, "distance": 1.0},
    "top": {"yaw_deg": 90.0, "pitch_deg": -89.0, "distance": 1.05},
    "side": {"yaw_deg": 0.0, "pitch_deg": -12.0, "distance": 1.5},
    "front": {"yaw_deg": 90.0, "pitch_deg": -10.0, "distance": 0.9},
}
"""Named camera set-ups for :func:`snapshot` (yaw 0 looks at the robot's right side)."""


def snapshot(sim: Simulator, width: int = 480, height: int = 320, distance: float = 1.1, yaw_deg: float = 35.0,
             pitch_deg: float = -25.0, target=None, fov_deg: float = 45.0) -> np.ndarray:
    """A TinyRenderer picture of the simulator's scene, shape (height, width, 3), uint8 RGB.

    The camera looks at ``target`` (default: the body's centre of mass region, 0.15 m ahead of
    the abdomen centre) from ``distance`` m, at ``yaw_deg`` about the vertical (0 = from the
    robot's right side, 90 = from the front) and ``pitch_deg`` (negative = from above).
    """
    pb = sim.pybullet
    if target is None:
        pos, quat = sim.base_pose()
        target = pos + quat_to_matrix(quat) @ np.array([0.15, 0.0, 0.0])
    view = sim.call(pb.computeViewMatrixFromYawPitchRoll, cameraTargetPosition=[float(v) for v in target],
                    distance=distance, yaw=yaw_deg, pitch=pitch_deg, roll=0.0, upAxisIndex=2)
    proj = sim.call(pb.computeProjectionMatrixFOV, fov=fov_deg, aspect=width / height, nearVal=0.02, farVal=20.0)
    img = sim.call(pb.getCameraImage, width, height, viewMatrix=view, projectionMatrix=proj,
                   renderer=pb.ER_TINY_RENDERER, shadow=1, lightDirection=[0.4, -0.6, 1.0])
    rgba = np.reshape(np.asarray(img[2], dtype=np.uint8), (height, width, 4))
    return rgba[..., :3].copy()


class Snapshots:
    """A hook taking a picture (:func:`medaextra.sim.render.snapshot`) at the ticks nearest to ``times_s``."""

    def __init__(self, times_s, dt: float, view: str = "perspective"):
        if view not in VIEWS:
            raise invalid("Snapshots", "view", view, f"one of {sorted(VIEWS)}")
        self.at = {int(round(ts / dt)): float(ts) for ts in times_s}
        self.view = view
        self.images: dict[float, np.ndarray] = {}

    def before(self, k, t, sim, policy) -> None:
        pass

    def after(self, k: int, t: float, sim: Simulator, obs: Observation) -> None:
        if k in self.at:
            self.images[self.at[k]] = snapshot(sim, **VIEWS[self.view])


def robot_pictures(mode: str = "free", views: tuple[str, ...] = ("perspective", "top"), settle_s: float = 1.0,
                   masses: str = "thesis", width: int = 480, height: int = 320) -> dict[str, np.ndarray]:
    """Pictures of the robot in its start pose, standing on the floor (``free``) or held in the air.

    The robot first settles for ``settle_s`` so a standing robot is shown under its own weight.
    Returns {view name: image (height, width, 3) uint8}.
    """
    unknown = [v for v in views if v not in VIEWS]
    if unknown:
        raise invalid("robot_pictures", "views", unknown, f"names from {sorted(VIEWS)}")
    with Simulator(SimParams(mode=mode, masses=masses)) as sim:
        run(sim, Hold(), int(round(settle_s / sim.params.control_dt_s)), record=())
        return {v: snapshot(sim, width=width, height=height, **VIEWS[v]) for v in views}


VIDEO_VIEW: dict = {"yaw_deg": 0.0, "pitch_deg": -12.0, "distance": 0.95}
"""The side-tracking camera of :class:`Frames`: from the robot's right side, following the body and its heading."""


def frame_rates(dt: float) -> tuple[float, ...]:
    """The whole-number frame rates (per simulated second) that take a picture every whole number of
    control ticks of ``dt`` s: the divisors of ``1 / dt`` (at 10 ms: 1, 2, 4, 5, 10, 20, 25, 50, 100)."""
    rate = 1.0 / dt
    n = int(round(rate))
    if abs(rate - n) > 1e-9 * rate:
        return ()
    return tuple(float(f) for f in range(1, n + 1) if n % f == 0)


def ticks_per_frame(dt: float, fps: float) -> int:
    """Control ticks between pictures at ``fps``; an error unless ``fps`` divides the control rate (a
    rate between two whole tick counts would give a video of the wrong length)."""
    every = 1.0 / (fps * dt) if fps > 0 else float("inf")
    n = int(round(every)) if np.isfinite(every) else 0
    if not fps > 0 or n < 1 or abs(every - n) > 1e-6 * every:
        raise invalid("Frames", "fps", fps, f"a divisor of the {1.0 / dt:g} Hz control rate (one picture every whole "
                                            f"number of ticks), e.g. {', '.join(f'{r:g}' for r in frame_rates(dt))}")
    return n


class Frames:
    """A hook taking a side-tracking picture (:data:`VIDEO_VIEW`, turned with the body's heading) every ``1 / fps`` s of simulated time
    inside the ``windows`` (pairs of start and end times, s). Without a ``sink``, ``frames`` (list of
    (height, width, 3) uint8) and ``times`` (s) collect them; with one, each picture is handed to
    ``sink(picture, t)`` as it is taken and nothing is kept (a long video needs no memory).

    Parameters
    ----------
    dt : float
        Control tick, s.
    fps : float
        Pictures per simulated second (a video played at this rate runs in real time); a divisor of
        the control rate ``1 / dt`` (:func:`frame_rates`), so the video lasts as long as the walk.
    windows : sequence of (float, float)
        Where to take pictures, s (default: the whole run).
    width, height : int
        Picture size, pixels (multiples of 16 encode without resizing).
    sink : callable (picture, t), optional
        Receives each picture instead of :attr:`frames` (a video encoder, :mod:`medaextra.plots.video`).
    """

    def __init__(self, dt: float, fps: float = 20.0, windows=((0.0, float("inf")),), width: int = 384,
                 height: int = 224, sink=None):
        if not 0 < fps <= 1.0 / dt:
            raise invalid("Frames", "fps", fps, f"in (0, {1.0 / dt:g}] (one picture per tick at most)")
        for name, v in (("width", width), ("height", height)):
            if not isinstance(v, int) or not 16 <= v <= 4096:
                raise invalid("Frames", name, v, "an integer number of pixels in [16, 4096]")
        self.every = ticks_per_frame(dt, fps)
        self.windows = tuple((float(a), float(b)) for a, b in windows)
        self.width, self.height = width, height
        self.sink = sink
        self.frames: list[np.ndarray] = []
        self.times: list[float] = []
        self.count = 0

    def before(self, k, t, sim, policy) -> None:
        pass

    def after(self, k: int, t: float, sim: Simulator, obs: Observation) -> None:
        if k % self.every == 0 and any(a <= t <= b for a, b in self.windows):
            _, quat = sim.base_pose()
            r = quat_to_matrix(quat)
            heading = float(np.degrees(np.arctan2(r[1, 0], r[0, 0])))  # the camera turns with the body
            view = {**VIDEO_VIEW, "yaw_deg": VIDEO_VIEW["yaw_deg"] + heading}
            picture = snapshot(sim, width=self.width, height=self.height, **view)
            self.count += 1
            if self.sink is not None:
                self.sink(picture, float(t))
            else:
                self.frames.append(picture)
                self.times.append(float(t))
