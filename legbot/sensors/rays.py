"""Ray-cast range sensors: ultrasonic (cone, nearest distance), LiDAR (spinning multi-beam)
and ToF (pinhole ray grid), all on p.rayTestBatch.

Rays start at the sensor origin. rayTestBatch in pybullet 3.2.7 cannot exclude a body, so a
ray that hits the robot itself is re-cast from ``SELF_HIT_STEP_M`` beyond that hit, up to
``MAX_SELF_HITS`` times; a ray still hitting the robot after that counts as no return. The
step must exceed Bullet's ~1 mm ray margin (a ray starting less than that inside a shape hits
it again at fraction 0), so a surface within 2 mm behind a robot surface is not seen. Batches hold at most
16,383 rays (a batch of exactly 16,384 silently returns nothing). A scan is instantaneous: the
LiDAR's rotation during one revolution is not modelled. A LiDAR may also turn as a whole about its
mount's x axis (``roll_rate_deg_s``, as CENTAURO's head turns its Puck): each scan is then cast
from the sensor frame turned by that rate times the scan's time (legbot.sensors.frames.rolled).

Cost: a ray that crosses one of the robot's mesh collision hulls costs ~10x a ray that does
not (Bullet's convex ray test), so mount ray sensors clear of the body's hull where possible.
"""

import dataclasses
import math
import operator

import numpy as np
import pybullet as p

from legbot.config import field
from legbot.readings import Reading
from legbot.sensors.base import Sensor, register
from legbot.sensors.frames import MountFrame, rolled

MAX_BATCH = 16_383
MAX_SELF_HITS = 6
SELF_HIT_STEP_M = 0.002
_BODY, _FRACTION = operator.itemgetter(0), operator.itemgetter(2)  # fields of a rayTestBatch result


def cast(world, origin, directions, max_range):
    """Distances (m) from world point ``origin`` along unit world ``directions`` (N, 3) to the
    first surface that is not the robot; inf where nothing lies within ``max_range`` (m)."""
    n = len(directions)
    distance = np.full(n, np.inf)
    start = np.zeros(n)
    pending = np.arange(n)
    for _ in range(MAX_SELF_HITS + 1):
        if pending.size == 0:
            break
        dirs = directions[pending]
        froms = origin + dirs * start[pending, None]
        tos = origin + dirs * max_range
        body, fraction = _ray_batches(world.client, froms, tos)
        travelled = start[pending] + fraction * (max_range - start[pending])
        other = (body >= 0) & (body != world.robot_id)
        distance[pending[other]] = travelled[other]
        own = body == world.robot_id
        pending = pending[own]
        start[pending] = travelled[own] + SELF_HIT_STEP_M
        pending = pending[start[pending] < max_range]
    return distance


def _ray_batches(client, froms, tos):
    """Hit body ids (-1: none) and hit fractions of rays froms -> tos, in batches <= MAX_BATCH."""
    bodies, fractions = [], []
    for i in range(0, len(froms), MAX_BATCH):  # arrays go in as they are: .tolist() costs more
        results = p.rayTestBatch(froms[i:i + MAX_BATCH], tos[i:i + MAX_BATCH], physicsClientId=client)
        if results:  # np.fromiter over an itemgetter: ~5x cheaper than zip(*results) into np.array
            bodies.append(np.fromiter(map(_BODY, results), np.int64, len(results)))
            fractions.append(np.fromiter(map(_FRACTION, results), np.float64, len(results)))
    if not bodies:
        return np.zeros(0, np.int64), np.zeros(0)
    return np.concatenate(bodies), np.concatenate(fractions)


def _noisy_ranges(rng, distance, std, min_range, max_range):
    """Ranges with Gaussian noise (std, m) and a mask of returns inside [min_range, max_range]."""
    hit = np.isfinite(distance)
    ranges = np.where(hit, distance, 0.0)
    ranges[hit] += rng.normal(0.0, std, int(hit.sum()))
    return ranges, hit & (ranges >= min_range) & (ranges <= max_range)


def _check_range(params):
    if not params.min_range_m < params.max_range_m:
        raise ValueError(f"min_range_m ({params.min_range_m} m) must be below"
                         f" max_range_m ({params.max_range_m} m)")


def cone_directions(cone_rad, n_rays):
    """Unit directions (n_rays, 3) in the sensor frame filling a cone of full angle
    ``cone_rad`` around +x: the axis first, then a golden-angle spiral out to the rim."""
    k = np.arange(n_rays)
    theta = 0.5 * cone_rad * np.sqrt(k / max(n_rays - 1, 1))
    phi = k * math.pi * (3.0 - math.sqrt(5.0))
    return np.stack([np.cos(theta), np.sin(theta) * np.cos(phi), np.sin(theta) * np.sin(phi)], 1)


def grid_directions(width, height, hfov_rad, vfov_rad):
    """Unit directions (height, width, 3) in the sensor frame through the pixel centres of a
    pinhole grid; row 0 is the top (+z), column 0 the left (+y)."""
    u = (np.arange(width) + 0.5) / width * 2.0 - 1.0
    v = (np.arange(height) + 0.5) / height * 2.0 - 1.0
    y = -u * math.tan(hfov_rad / 2.0)
    z = -v * math.tan(vfov_rad / 2.0)
    rays = np.stack(np.broadcast_arrays(1.0, y[None, :], z[:, None]), -1)
    return rays / np.linalg.norm(rays, axis=-1, keepdims=True)


def spin_directions(n_beams, vfov_rad, hfov_rad, resolution_rad):
    """Unit directions (n_beams * n_azimuths, 3) in the sensor frame of a spinning LiDAR:
    beams evenly spread over +-vfov/2 in elevation, azimuths evenly spread over hfov
    centred on +x, about ``resolution_rad`` apart."""
    elevation = np.linspace(-vfov_rad / 2.0, vfov_rad / 2.0, n_beams) if n_beams > 1 else np.zeros(1)
    n_az = max(1, round(hfov_rad / resolution_rad))
    azimuth = -hfov_rad / 2.0 + (np.arange(n_az) + 0.5) * hfov_rad / n_az
    el, az = np.meshgrid(elevation, azimuth, indexing="ij")
    return np.stack([np.cos(el) * np.cos(az), np.cos(el) * np.sin(az), np.sin(el)], -1).reshape(-1, 3)


class _RaySensor(Sensor):
    """A sensor that casts a fixed bundle of rays (``self.directions``, sensor frame)."""

    def __init__(self, name, params, mount, world, rng):
        super().__init__(name, params, mount, world, rng)
        self.frame = MountFrame(world, mount, f"sensors.{name}")

    def _scan(self, pose=None):
        """The sensor Pose (default: the mount frame's now), noisy ranges (m) and the
        valid-return mask of every ray."""
        pose = self.frame.pose() if pose is None else pose
        distance = cast(self.world, pose.position, pose.to_world(self.directions),
                        self.params.max_range_m)
        ranges, valid = _noisy_ranges(self.rng, distance, self.params.range_noise_std_m,
                                      self.params.min_range_m, self.params.max_range_m)
        return pose, ranges, valid


@register("ultrasonic")
class Ultrasonic(_RaySensor):
    """An ultrasonic ranger: the nearest echo within a cone, distance only (no bearing).

    values: {"distance": m, "hit": bool}. With no echo inside max_range_m, distance is
    max_range_m and hit is false; an echo nearer than min_range_m reads min_range_m.
    """

    device_rate_hz = 20.0  # a 50 ms ping cycle of small ultrasonic rangers

    @classmethod
    def load(cls, params):
        """Rays cast or pixels rendered per sample."""
        return {"rays": params.n_rays}

    @dataclasses.dataclass(frozen=True)
    class Params:
        cone_deg: float = field(30.0, doc="full opening angle of the sound cone", unit="deg",
                                gt=0.0, max=170.0)
        n_rays: int = field(19, doc="rays sampling the cone (the axis plus a spiral)", min=1,
                            max=1000)
        min_range_m: float = field(0.02, doc="blind zone: nearer echoes read as this",
                                   unit="m", min=0.0)
        max_range_m: float = field(0.6, doc="farthest echo reported", unit="m", gt=0.0)
        range_noise_std_m: float = field(0.003, doc="std of Gaussian noise on the distance",
                                         unit="m", min=0.0)

        def __post_init__(self):
            _check_range(self)

    def __init__(self, name, params, mount, world, rng):
        super().__init__(name, params, mount, world, rng)
        self.directions = cone_directions(math.radians(params.cone_deg), params.n_rays)

    def read(self, t):
        """Nearest echo distance (m) along the cone at time ``t`` (s)."""
        pose = self.frame.pose()
        distance = cast(self.world, pose.position, pose.to_world(self.directions),
                        self.params.max_range_m).min()
        hit = bool(np.isfinite(distance))
        if hit:
            noisy = distance + self.rng.normal(0.0, self.params.range_noise_std_m)
            distance = float(np.clip(noisy, self.params.min_range_m, self.params.max_range_m))
        else:
            distance = self.params.max_range_m
        return Reading(self.name, self.kind, t, {"distance": distance, "hit": hit})


@register("lidar")
class Lidar(_RaySensor):
    """A spinning multi-beam LiDAR (VLP-16-like by default), one full scan per read.

    Reading.points: (N, 3) float32 returns in the sensor frame (m), hits only.
    values: n_rays, n_points and the sensor's world pose (position m, orientation x y z w).
    """

    device_rate_hz = 10.0  # a VLP-16 spins at 10 Hz (0.2 deg azimuth steps at that rate)

    @classmethod
    def load(cls, params):
        """Rays cast or pixels rendered per sample."""
        azimuths = max(1, round(params.horizontal_fov_deg / params.horizontal_resolution_deg))
        return {"rays": params.n_beams * azimuths}

    @dataclasses.dataclass(frozen=True)
    class Params:
        n_beams: int = field(16, doc="lasers stacked in elevation", min=1, max=256)
        vertical_fov_deg: float = field(30.0, doc="elevation span, centred on the horizon",
                                        unit="deg", min=0.0, max=180.0)
        horizontal_fov_deg: float = field(360.0, doc="azimuth span, centred on +x", unit="deg",
                                          gt=0.0, max=360.0)
        horizontal_resolution_deg: float = field(0.2, doc="azimuth step between firings",
                                                 unit="deg", gt=0.0, max=90.0)
        min_range_m: float = field(0.1, doc="nearer returns are dropped", unit="m", min=0.0)
        max_range_m: float = field(10.0, doc="farther returns are dropped", unit="m", gt=0.0)
        range_noise_std_m: float = field(0.01, doc="std of Gaussian noise on each range",
                                         unit="m", min=0.0)
        roll_rate_deg_s: float = field(0.0, doc="the whole scanner turns continuously about the mount's x axis "
                                       "at this rate, so that over half a turn its fan sweeps a cone around that "
                                       "axis (CENTAURO's head turns its Puck, paper sec. 4.1); 0: fixed. Its "
                                       "frame is then on /tf, turned by the rate times the time",
                                       unit="deg/s", min=-3600.0, max=3600.0)

        def __post_init__(self):
            _check_range(self)

    def __init__(self, name, params, mount, world, rng):
        super().__init__(name, params, mount, world, rng)
        self.roll_rate_rad_s = math.radians(params.roll_rate_deg_s)
        self.directions = spin_directions(
            params.n_beams, math.radians(params.vertical_fov_deg),
            math.radians(params.horizontal_fov_deg), math.radians(params.horizontal_resolution_deg))

    def read(self, t):
        """One scan at time ``t`` (s): returns as points in the sensor frame (turned by
        ``roll_rate_deg_s`` times ``t`` about the mount's x axis)."""
        pose = self.frame.pose()
        if self.roll_rate_rad_s:
            pose = rolled(pose, self.roll_rate_rad_s * t)
        pose, ranges, valid = self._scan(pose)
        points = (self.directions[valid] * ranges[valid, None]).astype(np.float32)
        values = {"n_rays": len(self.directions), "n_points": len(points), **pose.as_values()}
        return Reading(self.name, self.kind, t, values, points=points)


@register("tof")
class TimeOfFlight(_RaySensor):
    """A time-of-flight depth sensor: a width x height pinhole grid of rays.

    Reading.depth: (height, width) float32 metres along the optical axis (+x), 0 where there
    is no return; row 0 is the top. Reading.points: (N, 3) float32 returns in the sensor frame.
    values: the intrinsics fx, fy, cx, cy (pixels), n_points and the sensor's world pose.
    """

    device_rate_hz = 45.0  # a CamBoard pico flexx's 45 fps (ROBOT-FACTS.md)

    @classmethod
    def load(cls, params):
        """Rays cast or pixels rendered per sample."""
        return {"rays": params.width * params.height}

    @dataclasses.dataclass(frozen=True)
    class Params:
        width: int = field(64, doc="pixels across", min=1, max=1024)
        height: int = field(48, doc="pixels down", min=1, max=1024)
        hfov_deg: float = field(60.0, doc="horizontal field of view", unit="deg", gt=0.0,
                                max=170.0)
        vfov_deg: float = field(45.0, doc="vertical field of view", unit="deg", gt=0.0,
                                max=170.0)
        min_range_m: float = field(0.05, doc="nearer returns are dropped", unit="m", min=0.0)
        max_range_m: float = field(4.0, doc="farther returns are dropped", unit="m", gt=0.0)
        range_noise_std_m: float = field(0.005, doc="std of Gaussian noise on each range",
                                         unit="m", min=0.0)

        def __post_init__(self):
            _check_range(self)

    def __init__(self, name, params, mount, world, rng):
        super().__init__(name, params, mount, world, rng)
        hfov, vfov = math.radians(params.hfov_deg), math.radians(params.vfov_deg)
        self.directions = grid_directions(params.width, params.height, hfov, vfov).reshape(-1, 3)
        self.intrinsics = {"fx": params.width / 2.0 / math.tan(hfov / 2.0),
                           "fy": params.height / 2.0 / math.tan(vfov / 2.0),
                           "cx": params.width / 2.0, "cy": params.height / 2.0}

    def read(self, t):
        """One depth frame at time ``t`` (s)."""
        pose, ranges, valid = self._scan()
        points = self.directions * np.where(valid, ranges, 0.0)[:, None]
        depth = points[:, 0].reshape(self.params.height, self.params.width).astype(np.float32)
        points = points[valid].astype(np.float32)
        values = {**self.intrinsics, "n_points": len(points), **pose.as_values()}
        return Reading(self.name, self.kind, t, values, depth=depth, points=points)
