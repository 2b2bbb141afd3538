"""An obstacle box is trusted only where the LiDAR saw it end: synthetic VLP-16 scans (rays cast
analytically against flat ground and one box, no simulator) from too close, where the near part
of the top lies in the sensor's blind cone and the box comes out thin, and from a good distance."""

import dataclasses
import math

import numpy as np
import pytest

from legbot.planning.detour import path_back
from legbot.perception.cloud_map import CloudMap
from legbot.perception.edge_evidence import edge_coverage, ray_crossings, refine_box
from legbot.perception.segmentation import segment
from legbot.perception.segmentation_params import SegmentationParams
from legbot.readings import Reading
from legbot.sensors.rays import spin_directions

MOUNT = (0.285, 0.0, 1.413)  # the centauro LiDAR above the pelvis (robots/make_centauro.py), pitched 40 deg down
PITCH = math.radians(40.0)
BOX = ((0.40, 1.0, 0.15), (2.0, 0.0))  # obstacle B: depth, width, height; centre


def _cast(origin, directions, size, center):
    """Ranges from ``origin`` along world ``directions`` to the ground z = 0 or the box."""
    lo = np.array([center[0] - size[0] / 2, center[1] - size[1] / 2, 0.0])
    hi = np.array([center[0] + size[0] / 2, center[1] + size[1] / 2, size[2]])
    with np.errstate(divide="ignore", invalid="ignore"):
        t1, t2 = (lo - origin) / directions, (hi - origin) / directions
        near, far = np.nanmax(np.minimum(t1, t2), axis=1), np.nanmin(np.maximum(t1, t2), axis=1)
        ground = np.where(directions[:, 2] < 0, -origin[2] / directions[:, 2], np.inf)
    box = np.where((near <= far) & (far > 0), np.maximum(near, 0), np.inf)
    return np.minimum(box, ground)


def _scans(pelvis_x, n, seed=0, noise=0.03, box=BOX, cloud_map=None):
    """``n`` noisy scans merged into ``cloud_map`` (default a new CloudMap), the robot at x =
    ``pelvis_x`` facing +x, the box ``box`` (size, centre) on the ground."""
    rng = np.random.default_rng(seed)
    local = spin_directions(16, math.radians(30), math.radians(120), math.radians(0.2))
    c, s = math.cos(PITCH), math.sin(PITCH)
    world = local @ np.array([[c, 0, s], [0, 1, 0], [-s, 0, c]]).T  # pitched nose down
    origin = np.array([pelvis_x + MOUNT[0], MOUNT[1], MOUNT[2]])
    ranges = _cast(origin, world, *box)
    hit = np.isfinite(ranges) & (ranges < 8.0)
    cloud_map = CloudMap(max_scans=n) if cloud_map is None else cloud_map
    for k in range(n):
        noisy = ranges[hit] + rng.normal(0.0, noise, int(hit.sum()))
        points = (world[hit] * noisy[:, None]).astype(np.float32)  # world axes: identity orientation
        values = {"position": origin.tolist(), "orientation": [0, 0, 0, 1]}
        cloud_map.add(Reading("lidar", "lidar", pelvis_x + 0.1 * k, values, points=points))  # t: new per pose
    return cloud_map


def _box_and_coverage(pelvis_x):
    cloud_map = _scans(pelvis_x, 5)
    seg = segment(cloud_map.points(), (pelvis_x, 0.0), 0.0, 0.0, SegmentationParams())
    box = seg.boxes[0]
    return box, edge_coverage(box, cloud_map.points(), cloud_map.ray_origins())


def test_from_too_close_the_box_is_thin_and_its_near_edge_is_not_seen():
    box, (near, far) = _box_and_coverage(2.0 - 0.2 - 1.0)  # pelvis 1 m before the near face
    assert box.depth_m < 0.3  # the near part of the top lies below the lowest beam: a StepOver box
    assert near < 0.5  # but no ray went down in front of its near edge: its depth is not trusted


def test_from_a_good_distance_both_edges_are_seen_and_the_depth_is_right():
    box, (near, far) = _box_and_coverage(2.0 - 0.2 - 1.3)
    assert near > 0.5 and far > 0.5
    assert box.depth_m == pytest.approx(0.40, abs=0.06)


def test_a_box_cut_short_of_its_true_far_edge_is_not_seen_to_end_there():
    cloud_map = _scans(2.0 - 0.2 - 1.3, 5)
    box, _ = _box_and_coverage(2.0 - 0.2 - 1.3)
    short = dataclasses.replace(box, depth_m=box.depth_m - 0.2, center_xy=(box.center_xy[0] - 0.1, box.center_xy[1]))
    near, far = edge_coverage(short, cloud_map.points(), cloud_map.ray_origins())
    assert near > 0.5 and far == 0.0  # the rays there hit the top: no free space beside that edge


@pytest.mark.parametrize("size, center", [((0.40, 1.0, 0.15), (2.0, 0.0)), ((0.15, 0.45, 0.19), (2.1, 0.2)),
                                          ((0.27, 0.8, 0.11), (1.9, -0.1))])
def test_depth_from_the_rays_is_not_stretched_by_range_noise(size, center):
    cloud_map = CloudMap(max_scans=20)
    for gap in np.arange(1.6, 1.24, -0.025):  # one scan every 2.5 cm, driving up to the box
        pelvis_x = center[0] - size[0] / 2 - gap
        _scans(pelvis_x, 1, seed=int(gap * 1000), box=(size, center), cloud_map=cloud_map)
    box = segment(cloud_map.points(), (pelvis_x, 0.0), 0.0, 0.0, SegmentationParams()).boxes[0]
    assert box.depth_m > size[0] + 0.03  # noisy hits beyond both edges, kept by the voxel grid
    refined = refine_box(box, cloud_map.points(), cloud_map.ray_origins())
    assert refined.depth_m == pytest.approx(size[0], abs=0.015)
    assert refined.center_xy[0] == pytest.approx(center[0], abs=0.015)
    assert refined.height_m == pytest.approx(size[2], abs=0.005)  # the mean of the hits, not of the highest
    assert refined.width_m == box.width_m


def test_ray_crossings_of_a_plane():
    points = np.array([[2.0, 0.0, 0.0], [1.0, 1.0, 0.5]])
    origins = np.array([[0.0, 0.0, 1.0], [0.0, 0.0, 1.0]])
    assert ray_crossings(points, origins, 0.5, drop_m=0.1) == pytest.approx(np.array([[1.0, 0.0]]))


def test_a_look_back_retraces_the_body_path_up_to_its_length():
    trail = ([(float(x), 0.0) for x in np.arange(0.0, 1.01, 0.05)] +
             [(1.0, float(y)) for y in np.arange(0.05, 0.51, 0.05)])  # along x, then a turn to +y
    back = path_back(trail, (1.0, 0.5), 0.6, 0.2)
    assert back[0] == pytest.approx((1.0, 0.3)) and back[-1] == pytest.approx((0.9, 0.0))
    assert all(0.1 <= math.dist(a, b) <= 0.25 for a, b in zip([(1.0, 0.5)] + back, back))
    assert path_back(trail[:3], (0.1, 0.0), 0.6, 0.2)[-1] == (0.0, 0.0)  # a short trail: back to its start


def test_the_map_keeps_a_few_scans_per_view_and_the_views_on_the_way():
    cloud_map = CloudMap(max_scans=4, scans_per_view=2)
    points = np.array([[1.0, 0.0, -1.0]], np.float32)
    for k, x in enumerate((0.0, 0.0, 0.0, 0.0, 0.1, 0.2, 0.2)):  # standing, then two moves
        values = {"position": [x, 0.0, 1.4], "orientation": [0, 0, 0, 1]}
        assert cloud_map.add(Reading("lidar", "lidar", 0.1 * k, values, points=points))
    assert cloud_map.points()[:, 0] == pytest.approx([1.0, 1.1, 1.2, 1.2])  # 2 of 4 standing scans, then 3
    assert cloud_map.ray_origins()[:, 0] == pytest.approx([0.0, 0.1, 0.2, 0.2])


def test_older_scans_stay_as_keyframes_one_per_spacing_of_the_path():
    cloud_map = CloudMap(max_scans=2, keyframes=2, keyframe_m=0.1)
    points = np.array([[1.0, 0.0, -1.0]], np.float32)
    for k, x in enumerate((0.0, 0.05, 0.1, 0.15, 0.2, 0.25, 0.3, 0.35)):
        cloud_map.add(Reading("lidar", "lidar", 0.1 * k, {"position": [x, 0.0, 1.4], "orientation": [0, 0, 0, 1]},
                              points=points))
    # keyframes: 0.1 and 0.2 (0.0 went when 0.2 came, 0.05 / 0.15 / 0.25 were too near), the latest 0.3 and 0.35
    assert cloud_map.ray_origins()[:, 0] == pytest.approx([0.1, 0.2, 0.3, 0.35])
