"""RGB-D pinhole camera rendered with PyBullet's TinyRenderer.

The optical axis is the mount's +x, image up is the mount's +z. hfov and vfov are both
honoured: fx = (W/2)/tan(hfov/2) and fy = (H/2)/tan(vfov/2) in pixels, and the projection
matrix is built from them directly (instead of computeProjectionMatrixFOV, which takes one fov
and an aspect). When W/H differs from tan(hfov/2)/tan(vfov/2) the pixels are not square.
"""

import dataclasses
import math

import numpy as np
import pybullet as p

from legbot.config import field
from legbot.readings import Reading
from legbot.sensors.base import Sensor, register
from legbot.sensors.frames import MountFrame


def projection_matrix(hfov_rad, vfov_rad, near, far):
    """OpenGL perspective matrix as PyBullet's flat column-major list of 16 floats."""
    matrix = np.array([
        [1.0 / math.tan(hfov_rad / 2.0), 0.0, 0.0, 0.0],
        [0.0, 1.0 / math.tan(vfov_rad / 2.0), 0.0, 0.0],
        [0.0, 0.0, -(far + near) / (far - near), -2.0 * far * near / (far - near)],
        [0.0, 0.0, -1.0, 0.0],
    ])
    return matrix.T.flatten().tolist()


def linear_depth(z_buffer, near, far):
    """Metres along the optical axis from OpenGL z-buffer values in [0, 1]; 0 at the far plane
    (nothing rendered there)."""
    depth = far * near / (far - (far - near) * z_buffer)
    return np.where(z_buffer >= 1.0, 0.0, depth)


@register("camera")
class Camera(Sensor):
    """An RGB-D camera.

    Reading.image: (H, W, 3) uint8 RGB, row 0 at the top. Reading.depth: (H, W) float32 metres
    along the optical axis, 0 where nothing lies within far_m. values: fx, fy, cx, cy (pixels),
    width, height, near_m, far_m and the camera's world pose (position m, orientation x y z w).
    """

    device_rate_hz = 30.0  # a USB camera's 30 fps

    @classmethod
    def load(cls, params):
        """Rays cast or pixels rendered per sample."""
        return {"pixels": params.width * params.height}

    @dataclasses.dataclass(frozen=True)
    class Params:
        width: int = field(320, doc="image width", unit="px", min=1, max=4096)
        height: int = field(240, doc="image height", unit="px", min=1, max=4096)
        hfov_deg: float = field(60.0, doc="horizontal field of view", unit="deg", gt=0.0,
                                max=170.0)
        vfov_deg: float = field(45.0, doc="vertical field of view", unit="deg", gt=0.0,
                                max=170.0)
        # TinyRenderer's float z-buffer: a near plane below 1 mm or a far one beyond 1 km gave NaN depths
        near_m: float = field(0.05, doc="near clipping plane, at least 1 mm", unit="m", min=0.001)
        far_m: float = field(5.0, doc="far clipping plane, at most 1 km; farther pixels have depth 0",
                             unit="m", gt=0.0, max=1000.0)
        depth_noise_std_m: float = field(0.002, doc="std of Gaussian noise on each depth pixel",
                                         unit="m", min=0.0)

        def __post_init__(self):
            if not self.near_m < self.far_m:
                raise ValueError(f"near_m ({self.near_m} m) must be below far_m ({self.far_m} m)")

    def __init__(self, name, params, mount, world, rng):
        super().__init__(name, params, mount, world, rng)
        self.frame = MountFrame(world, mount, f"sensors.{name}")
        hfov, vfov = math.radians(params.hfov_deg), math.radians(params.vfov_deg)
        self.projection = projection_matrix(hfov, vfov, params.near_m, params.far_m)
        self.intrinsics = {"fx": params.width / 2.0 / math.tan(hfov / 2.0),
                           "fy": params.height / 2.0 / math.tan(vfov / 2.0),
                           "cx": params.width / 2.0, "cy": params.height / 2.0,
                           "width": params.width, "height": params.height,
                           "near_m": params.near_m, "far_m": params.far_m}

    def read(self, t):
        """Render one RGB-D frame at time ``t`` (s)."""
        prm = self.params
        pose = self.frame.pose()
        forward, up = pose.rotation[:, 0], pose.rotation[:, 2]
        view = p.computeViewMatrix(pose.position.tolist(), (pose.position + forward).tolist(),
                                   up.tolist(), physicsClientId=self.world.client)
        _, _, rgba, z_buffer, _ = p.getCameraImage(
            prm.width, prm.height, view, self.projection, renderer=p.ER_TINY_RENDERER,
            flags=p.ER_NO_SEGMENTATION_MASK, physicsClientId=self.world.client)
        rgba = np.asarray(rgba, dtype=np.uint8).reshape(prm.height, prm.width, 4)
        depth = linear_depth(np.asarray(z_buffer, np.float64).reshape(prm.height, prm.width),
                             prm.near_m, prm.far_m)
        seen = depth > 0.0
        depth[seen] += self.rng.normal(0.0, prm.depth_noise_std_m, int(seen.sum()))
        values = {**self.intrinsics, **pose.as_values()}
        return Reading(self.name, self.kind, t, values, image=np.ascontiguousarray(rgba[..., :3]),
                       depth=depth.astype(np.float32))
