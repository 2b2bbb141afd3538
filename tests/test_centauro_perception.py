"""Open3D terrain segmentation on synthetic clouds with known boxes: sizes, poses, heights,
several obstacles, gaps between horizontal regions, and the scan map's world frame."""

import math

import numpy as np
import pytest

from legbot.perception.cloud_map import CloudMap
from legbot.perception.segmentation import crop_ahead, fit_plane, highest_per_cell, segment
from legbot.perception.segmentation_params import SegmentationParams
from legbot.readings import Reading

PARAMS = SegmentationParams()


def _box_surfaces(size, center, yaw_deg, spacing):
    """Top and robot-facing front face of a box standing on z = 0 (world points)."""
    d, w, h = size
    tu, tv = np.meshgrid(np.arange(-d / 2, d / 2, spacing) + spacing / 2, np.arange(-w / 2, w / 2, spacing) + spacing / 2)
    top = np.stack([tu.ravel(), tv.ravel(), np.full(tu.size, h)], 1)
    fz, fv = np.meshgrid(np.arange(0, h, spacing), np.arange(-w / 2, w / 2, spacing))
    face = np.stack([np.full(fz.size, -d / 2), fv.ravel(), fz.ravel()], 1)
    local = np.concatenate([top, face])
    c, s = math.cos(math.radians(yaw_deg)), math.sin(math.radians(yaw_deg))
    return np.stack([center[0] + c * local[:, 0] - s * local[:, 1], center[1] + s * local[:, 0] + c * local[:, 1],
                     local[:, 2]], 1)


def _scene(boxes, seed=0, spacing=0.02, noise=0.01):
    """A noisy cloud of flat ground (x 0..4 m, y +-2 m) with ``boxes`` (size, centre, yaw)."""
    rng = np.random.default_rng(seed)
    gx, gy = np.meshgrid(np.arange(0.0, 4.0, spacing), np.arange(-2.0, 2.0, spacing))
    ground = np.stack([gx.ravel(), gy.ravel(), np.zeros(gx.size)], 1)
    keep = np.ones(len(ground), bool)
    parts = []
    for size, center, yaw in boxes:
        c, s = math.cos(math.radians(yaw)), math.sin(math.radians(yaw))
        rel = ground[:, :2] - center
        keep &= ~((np.abs(rel @ [c, s]) <= size[0] / 2) & (np.abs(rel @ [-s, c]) <= size[1] / 2))
        parts.append(_box_surfaces(size, center, yaw, spacing))
    points = np.concatenate([ground[keep], *parts])
    return points + rng.normal(0.0, noise, points.shape)


@pytest.mark.parametrize("size, center, yaw", [
    ((0.25, 0.9, 0.12), (1.8, 0.0), 0.0),
    ((0.55, 0.6, 0.22), (2.2, -0.4), 15.0),
    ((0.35, 1.2, 0.08), (1.5, 0.3), -25.0),
    ((1.10, 0.7, 0.17), (2.4, 0.1), 5.0),
])
def test_a_box_of_known_size_gives_that_size_back(size, center, yaw):
    seg = segment(_scene([(size, center, yaw)]), (0.0, 0.0), 0.0, 0.0, PARAMS)
    assert len(seg.boxes) == 1
    box = seg.boxes[0]
    assert box.depth_m == pytest.approx(size[0], abs=0.035)  # front-face voxels at the top edge
    assert box.width_m == pytest.approx(size[1], abs=0.035)
    assert box.height_m == pytest.approx(size[2], abs=0.005)
    assert np.array(box.center_xy) == pytest.approx(center, abs=0.02)
    assert math.remainder(box.yaw_deg - yaw, 180.0) == pytest.approx(0.0, abs=3.0)
    assert seg.ground_z == pytest.approx(0.0, abs=0.005)


def test_two_obstacles_are_two_boxes_nearest_first_and_gap_between_their_tops():
    boxes = [((0.3, 0.8, 0.15), (2.6, 0.0), 0.0), ((0.4, 0.8, 0.15), (1.5, 0.0), 0.0)]
    seg = segment(_scene(boxes, seed=1), (0.0, 0.0), 0.0, 0.0, PARAMS)
    assert [round(b.center_xy[0], 1) for b in seg.boxes] == [1.5, 2.6]
    assert [b.depth_m for b in seg.boxes] == pytest.approx([0.4, 0.3], abs=0.03)
    # the two top surfaces are horizontal regions 2.45 - 1.7 = 0.75 m apart along x
    assert len(seg.gaps_m) == 1 and seg.gaps_m[0] == pytest.approx(0.75, abs=0.05)
    labels = set(seg.labels.tolist())
    assert {-1, 0, 1} <= labels


def test_flat_ground_has_no_obstacle_and_drivable_bumps_are_ground():
    assert segment(_scene([]), (0.0, 0.0), 0.0, 0.0, PARAMS).boxes == ()
    low = segment(_scene([((0.3, 0.5, 0.02), (2.0, 0.0), 0.0)]), (0.0, 0.0), 0.0, 0.0, PARAMS)
    assert low.boxes == ()


def test_crop_keeps_only_points_ahead_in_the_heading_frame():
    points = np.array([[1.0, 0.0, 0.0], [-1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [1.0, 1.9, 0.0], [1.0, 0.0, 2.0]])
    assert crop_ahead(points, (0, 0), 0.0, PARAMS).tolist() == [[1.0, 0.0, 0.0]]
    assert crop_ahead(points, (0, 0), math.pi / 2, PARAMS).tolist() == [[0.0, 1.0, 0.0], [1.0, 1.9, 0.0]]


def test_highest_point_per_cell():
    points = np.array([[0.01, 0.01, 0.1], [0.02, 0.02, 0.3], [0.05, 0.01, 0.2]])
    assert sorted(highest_per_cell(points, 0.03)[:, 2].tolist()) == [0.2, 0.3]


def test_scans_merge_into_the_world_frame_with_their_pose():
    cloud_map = CloudMap(max_scans=2)
    quarter = [0.0, 0.0, math.sin(math.pi / 4), math.cos(math.pi / 4)]  # yaw +90 deg
    reading = Reading("lidar", "lidar", 0.1, {"position": [1.0, 2.0, 1.5], "orientation": quarter},
                      points=np.array([[1.0, 0.0, -1.5]], np.float32))
    assert cloud_map.add(reading) and not cloud_map.add(reading)
    assert cloud_map.points() == pytest.approx(np.array([[1.0, 3.0, 0.0]]), abs=1e-6)
    for t in (0.2, 0.3):
        cloud_map.add(Reading("lidar", "lidar", t, reading.values, points=reading.points))
    assert len(cloud_map) == 2


def test_fit_plane_finds_a_known_tilted_plane_among_outliers_and_repeats_itself():
    rng = np.random.default_rng(3)
    xy = rng.uniform(-1, 1, size=(3000, 2))
    z = 0.1 * xy[:, 0] - 0.05 * xy[:, 1] + 0.4 + rng.normal(0, 0.002, 3000)  # z = 0.1 x - 0.05 y + 0.4
    outliers = rng.uniform(-1, 1, size=(1000, 3))
    points = np.vstack([np.column_stack([xy, z]), outliers])
    model, inliers = fit_plane(points, 0.01, np.random.default_rng(0))
    expected = np.array([-0.1, 0.05, 1.0, -0.4]) / np.linalg.norm([-0.1, 0.05, 1.0])
    assert np.allclose(model, expected, atol=2e-3)
    assert np.count_nonzero(inliers < 3000) >= 2950 and np.count_nonzero(inliers >= 3000) < 50
    again, again_inliers = fit_plane(points, 0.01, np.random.default_rng(0))
    assert np.array_equal(model, again) and np.array_equal(inliers, again_inliers)


def test_a_platform_filling_the_view_ahead_is_an_obstacle_of_its_height_not_the_ground():
    # 0.18 m platform from x = 1.0 m on, wider and deeper than the crop: most of the view ahead
    cloud = _scene([((3.2, 4.0, 0.18), (2.6, 0.0), 0.0)], seed=2)
    seg = segment(cloud, (0.0, 0.0), 0.0, 0.0, PARAMS)  # the robot's wheels on the ground, z = 0
    assert seg.ground_z == pytest.approx(0.0, abs=0.005)
    assert len(seg.boxes) == 1 and seg.boxes[0].top_seen
    assert seg.boxes[0].height_m == pytest.approx(0.18, abs=0.005)
    near = seg.boxes[0].corners() @ [1.0, 0.0]
    assert near.min() == pytest.approx(1.0, abs=0.04)
    # standing on the platform, its top is the ground
    on_top = segment(cloud, (1.5, 0.0), 0.0, 0.18, PARAMS)
    assert on_top.ground_z == pytest.approx(0.18, abs=0.005) and on_top.boxes == ()


def test_a_column_seen_only_by_its_face_is_a_box_at_least_as_tall_as_its_highest_point():
    rng = np.random.default_rng(4)
    gx, gy = np.meshgrid(np.arange(0.0, 4.0, 0.02), np.arange(-2.0, 2.0, 0.02))
    ground = np.stack([gx.ravel(), gy.ravel(), np.zeros(gx.size)], 1)
    ground = ground[~((np.abs(ground[:, 0] - 1.6) <= 0.175) & (np.abs(ground[:, 1]) <= 0.175))]
    fz, fy = np.meshgrid(np.arange(0.0, 1.5, 0.02), np.arange(-0.175, 0.175, 0.02))
    face = np.stack([np.full(fz.size, 1.6 - 0.175), fy.ravel(), fz.ravel()], 1)  # 1.5 m tall, top above the crop
    cloud = np.concatenate([ground, face]) + rng.normal(0.0, 0.01, (len(ground) + len(face), 3))
    seg = segment(cloud, (0.0, 0.0), 0.0, 0.0, PARAMS)
    assert len(seg.boxes) == 1
    box = seg.boxes[0]
    assert not box.top_seen
    assert box.top_z >= seg.points[:, 2].max() - 1e-9 and box.height_m >= 0.95  # crop_z_m ends at 1.0 m
    assert box.width_m == pytest.approx(0.35, abs=0.04)
    assert box.center_xy[1] == pytest.approx(0.0, abs=0.02)
    assert abs(box.center_xy[0] - (1.6 - 0.175)) <= 0.05


def test_the_tails_of_the_range_noise_are_no_obstacle_but_a_thin_tall_face_is():
    rng = np.random.default_rng(6)
    gx, gy = np.meshgrid(np.arange(0.0, 4.0, 0.02), np.arange(-2.0, 2.0, 0.02))
    ground = np.stack([gx.ravel(), gy.ravel(), np.zeros(gx.size)], 1) + rng.normal(0.0, 0.005, (gx.size, 3))
    # a 0.4 m patch of ground seen over and over while standing still: 20k returns with 2.5 cm of
    # noise in z, whose tails reach 6-12 cm up
    patch = np.column_stack([rng.uniform(2.8, 3.2, 20000), rng.uniform(0.1, 0.5, 20000), rng.normal(0.0, 0.025, 20000)])
    seg = segment(np.concatenate([ground, patch]), (0.0, 0.0), 0.0, 0.0, PARAMS)
    assert seg.boxes == ()
    # the same patch as the face of a 0.5 m wall, one 2 cm column of returns per 3 cm cell
    fy, fz = np.meshgrid(np.arange(0.1, 0.5, 0.03), np.arange(0.0, 0.5, 0.02))
    face = np.column_stack([np.full(fy.size, 3.0), fy.ravel(), fz.ravel()])
    seg = segment(np.concatenate([ground, face]), (0.0, 0.0), 0.0, 0.0, PARAMS)
    assert len(seg.boxes) == 1 and not seg.boxes[0].top_seen and seg.boxes[0].height_m >= 0.45
