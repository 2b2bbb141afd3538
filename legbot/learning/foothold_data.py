"""Training heightmaps for the foothold classifier: terrain patterns seen by a simulated RGB-D camera.

As in the hyq paper (sec. V-A), every pattern (legbot.learning.foothold_labels) is built in
PyBullet and sampled 100 times by the depth sensor; each sample is a short approach (three
frames 15 cm apart, merged by the Alg. 1 mapper as on the robot) from a camera pose drawn
around the robot's (height, tilt, heading, lateral place), with 2 cm depth noise and the
heightmap centre off the foothold by up to 3 cm (foothold prediction error, which the
pattern's label must stand). Heights are
relative to the ground the foot expects (z = 0). Frames: the foothold frame of foothold_labels.
"""

import math

import numpy as np
import pybullet as p

from legbot.learning.foothold_labels import Box, Log, Pattern, shifted
from legbot.perception.cloud_mapper import CloudMapper
from legbot.perception.depth_cloud import camera_points
from legbot.perception.heightmap import heightmap
from legbot.sensors.camera import linear_depth, projection_matrix

FAMILIES = ("flat", "bar", "step_up", "step_down", "log", "stones", "side_bar", "pallet")
# the camera of scenarios/hyq (160 x 120, 58 x 45 deg, the Xtion's field of view), ~0.81 m up
CAMERA = {"width": 160, "height": 120, "hfov_deg": 58.0, "vfov_deg": 45.0, "near_m": 0.05, "far_m": 3.0}
CAMERA_HEIGHT_M = 0.81
CAMERA_PITCH_DEG = 60.0
DEPTH_NOISE_M = 0.02  # the issue: 2 cm depth noise
CENTRE_JITTER_M = 0.03  # foothold prediction error: sec. VI-C2


def random_pattern(family, rng):
    """One pattern of ``family`` with its sizes and place drawn from ``rng``."""
    u = rng.uniform
    wide = (-2.0, 2.0)
    if family == "flat":
        return Pattern(family, ())
    if family == "bar":
        x, w, h = u(-0.18, 0.18), u(0.03, 0.12), u(0.05, 0.12)
        return Pattern(family, (Box((x - w / 2, x + w / 2), wide, (0.0, h)),))
    if family == "step_up":
        x, h = u(-0.18, 0.18), u(0.05, 0.12)
        return Pattern(family, (Box((x, 2.0), wide, (0.0, h)),))
    if family == "step_down":
        x, h = u(-0.18, 0.18), u(0.05, 0.12)
        return Pattern(family, (Box((-2.0, x), wide, (-h, 0.0)),), ground_z=-h)
    if family == "log":
        return Pattern(family, (Log(u(-0.18, 0.18), u(0.03, 0.06)),))
    if family == "stones":
        stones = []
        for _ in range(int(rng.integers(1, 4))):
            x, y, s, h = u(-0.18, 0.18), u(-0.18, 0.18), u(0.06, 0.14), u(0.04, 0.10)
            stones.append(Box((x - s / 2, x + s / 2), (y - s / 2, y + s / 2), (0.0, h)))
        return Pattern(family, tuple(stones))
    if family == "side_bar":
        y, w, h = u(-0.16, 0.16), u(0.04, 0.12), u(0.05, 0.12)
        return Pattern(family, (Box(wide, (y - w / 2, y + w / 2), (0.0, h)),))
    if family == "pallet":
        x, length, h = u(-0.45, 0.18), u(0.3, 0.8), u(0.06, 0.12)
        return Pattern(family, (Box((x, x + length), wide, (0.0, h)),))
    raise ValueError(f"unknown pattern family {family!r}; expected one of {', '.join(FAMILIES)}")


def patterns(n, rng):
    """``n`` patterns, the families taken in turn so every family appears."""
    return [random_pattern(FAMILIES[i % len(FAMILIES)], rng) for i in range(n)]


INSTANCE_SHIFT_M = 0.02  # a new instance of a pattern: placed up to 2 cm off ...
INSTANCE_SCALE = 0.10  # ... and up to 10 % higher or lower


def instance(pattern, rng):
    """A new instance of ``pattern``: the same obstacle rebuilt up to INSTANCE_SHIFT_M off in x
    and y and its heights (log radii) scaled by up to INSTANCE_SCALE, as when a pattern is set
    up again in front of the sensor."""
    dx, dy = rng.uniform(-INSTANCE_SHIFT_M, INSTANCE_SHIFT_M, 2)
    k = 1.0 + rng.uniform(-INSTANCE_SCALE, INSTANCE_SCALE)
    parts = []
    for part in shifted(pattern, dx, dy).parts:
        if isinstance(part, Box):
            parts.append(Box(part.x, part.y, (part.z[0] * k, part.z[1] * k)))
        else:
            parts.append(Log(part.x, part.radius * k, part.base_z * k))
    return Pattern(pattern.family, tuple(parts), pattern.ground_z * k)


def _build(pattern, client):
    ground = p.createCollisionShape(p.GEOM_PLANE, physicsClientId=client)
    p.createMultiBody(0, ground, basePosition=[0, 0, pattern.ground_z], physicsClientId=client)
    for part in pattern.parts:
        if isinstance(part, Box):
            half = [(hi - lo) / 2 for lo, hi in (part.x, part.y, part.z)]
            centre = [(lo + hi) / 2 for lo, hi in (part.x, part.y, part.z)]
            shape = p.createCollisionShape(p.GEOM_BOX, halfExtents=half, physicsClientId=client)
            visual = p.createVisualShape(p.GEOM_BOX, halfExtents=half, physicsClientId=client)
            p.createMultiBody(0, shape, visual, basePosition=centre, physicsClientId=client)
        else:  # a log along y: PyBullet's cylinders stand along z, so roll it by 90 deg
            shape = p.createCollisionShape(p.GEOM_CYLINDER, radius=part.radius, height=4.0, physicsClientId=client)
            visual = p.createVisualShape(p.GEOM_CYLINDER, radius=part.radius, length=4.0, physicsClientId=client)
            p.createMultiBody(0, shape, visual, basePosition=[part.x, 0, part.base_z + part.radius],
                              baseOrientation=p.getQuaternionFromEuler([math.pi / 2, 0, 0]), physicsClientId=client)
    # PyBullet draws no plane: a thin ground slab for the renderer
    slab = p.createVisualShape(p.GEOM_BOX, halfExtents=[2, 2, 0.0005], physicsClientId=client)
    p.createMultiBody(0, -1, slab, basePosition=[0, 0, pattern.ground_z - 0.0005], physicsClientId=client)


class Renderer:
    """Depth frames of one pattern from camera poses in the foothold frame."""

    def __init__(self, pattern):
        self.client = p.connect(p.DIRECT)
        _build(pattern, self.client)
        cam = CAMERA
        hfov, vfov = math.radians(cam["hfov_deg"]), math.radians(cam["vfov_deg"])
        self.projection = projection_matrix(hfov, vfov, cam["near_m"], cam["far_m"])
        self.fx = cam["width"] / 2 / math.tan(hfov / 2)
        self.fy = cam["height"] / 2 / math.tan(vfov / 2)

    def close(self):
        """Disconnect the PyBullet session."""
        p.disconnect(self.client)

    def depth(self, position, rpy):
        """(depth image m, camera rotation) of a noise-free frame from ``position`` with ``rpy`` (rad)."""
        cam = CAMERA
        rotation = np.array(p.getMatrixFromQuaternion(p.getQuaternionFromEuler(rpy))).reshape(3, 3)
        position = np.asarray(position, dtype=float)
        view = p.computeViewMatrix(position.tolist(), (position + rotation[:, 0]).tolist(), rotation[:, 2].tolist(),
                                   physicsClientId=self.client)
        _, _, _, z_buffer, _ = p.getCameraImage(cam["width"], cam["height"], view, self.projection,
                                                renderer=p.ER_TINY_RENDERER, flags=p.ER_NO_SEGMENTATION_MASK,
                                                physicsClientId=self.client)
        return linear_depth(np.asarray(z_buffer, float).reshape(cam["height"], cam["width"]), cam["near_m"],
                            cam["far_m"]), rotation

    def points(self, depth, rotation, position, rng):
        """World points (N, 3) of ``depth`` with fresh 2 cm depth noise."""
        noisy = depth.copy()
        seen = noisy > 0
        noisy[seen] += rng.normal(0.0, DEPTH_NOISE_M, int(seen.sum()))
        points = camera_points(noisy, self.fx, self.fy, CAMERA["width"] / 2, CAMERA["height"] / 2)
        return points @ rotation.T + np.asarray(position, dtype=float)


APPROACH_M = (0.30, 0.15, 0.0)  # three frames 15 cm apart, the last one nearest the foothold


def _approach(rng):
    """Camera positions and rpy of one approach towards the foothold."""
    ahead = rng.uniform(0.25, 0.8)  # the foothold's distance ahead of the camera at the last frame
    y = rng.uniform(-0.15, 0.15)
    height = CAMERA_HEIGHT_M + rng.uniform(-0.03, 0.03)
    rpy = (0.0, math.radians(CAMERA_PITCH_DEG + rng.uniform(-3.0, 3.0)), math.radians(rng.uniform(-5.0, 5.0)))
    return [np.array([-(ahead + back), y, height]) for back in APPROACH_M], rpy


def sample_heightmaps(pattern, n, rng, poses=20):
    """(n, 15, 15) heightmaps of ``pattern`` as the robot's camera and mapper would see it, and
    their (n, 2) centres (m) in the pattern's frame.

    ``poses`` approaches are rendered (rendering dominates the cost); sample i uses approach
    i mod poses with its own depth noise and foothold error.
    """
    renderer = Renderer(pattern)
    try:
        approaches = []
        for _ in range(min(poses, n)):
            positions, rpy = _approach(rng)
            approaches.append([(position, *renderer.depth(position, rpy)) for position in positions])
    finally:
        renderer.close()
    maps, centres = [], []
    for i in range(n):
        frames = approaches[i % len(approaches)]
        last = frames[-1][0]
        # the map box of the last frame's base, cut to the foothold's surroundings (faster, same heightmap)
        mapper = CloudMapper(extent_x_m=(-last[0] - 0.35, -last[0] + 0.35 + APPROACH_M[0]),
                             half_width_m=0.35 + abs(last[1]))
        for position, depth, rotation in frames:
            mapper.update(renderer.points(depth, rotation, position, rng), position, np.eye(3))
        centre = rng.uniform(-CENTRE_JITTER_M, CENTRE_JITTER_M, 2)
        maps.append(heightmap(mapper.points, centre, default_z=0.0))
        centres.append(centre)
    return np.array(maps), np.array(centres)
