"""HyQ perception on synthetic inputs with known answers: depth -> cloud, the Alg. 1 mapper,
15 x 15 heightmaps in the horizontal frame."""

import math

import numpy as np
import pybullet as p
import pytest

from legbot.perception.cloud_mapper import CloudMapper, voxel_means
from legbot.perception.depth_cloud import camera_points, world_points
from legbot.perception.heightmap import heightmap, to_horizontal
from legbot.readings import Reading
from legbot.sensors.camera import linear_depth, projection_matrix


def test_camera_points_of_a_wall_facing_the_camera_lie_on_it():
    depth = np.full((30, 40), 2.0)
    points = camera_points(depth, fx=20.0, fy=20.0, cx=20.0, cy=15.0)
    assert points[:, 0] == pytest.approx(2.0)
    assert points[:, 1].max() == pytest.approx(-points[:, 1].min()) == pytest.approx(19.5 / 20 * 2)
    assert points[0, 1] > 0 and points[0, 2] > 0  # top-left pixel: left of and above the axis


def test_world_points_of_a_pybullet_render_of_the_ground_have_zero_height():
    client = p.connect(p.DIRECT)
    try:
        p.createMultiBody(0, p.createCollisionShape(p.GEOM_PLANE, physicsClientId=client),
                          p.createVisualShape(p.GEOM_BOX, halfExtents=[5, 5, 0.0005], visualFramePosition=[0, 0, -0.0005],
                                              physicsClientId=client), physicsClientId=client)
        box = p.createMultiBody(0, p.createCollisionShape(p.GEOM_BOX, halfExtents=[0.1, 1, 0.05], physicsClientId=client),
                                p.createVisualShape(p.GEOM_BOX, halfExtents=[0.1, 1, 0.05], physicsClientId=client),
                                basePosition=[1.0, 0, 0.05], physicsClientId=client)
        assert box >= 0
        pitch = math.radians(50)
        position = np.array([0.0, 0.0, 0.8])
        quaternion = p.getQuaternionFromEuler([0, pitch, 0])
        rotation = np.array(p.getMatrixFromQuaternion(quaternion)).reshape(3, 3)
        w, h, hfov, vfov = 80, 60, math.radians(58), math.radians(45)
        view = p.computeViewMatrix(position.tolist(), (position + rotation[:, 0]).tolist(), rotation[:, 2].tolist(),
                                   physicsClientId=client)
        _, _, _, z_buffer, _ = p.getCameraImage(w, h, view, projection_matrix(hfov, vfov, 0.05, 5.0),
                                                renderer=p.ER_TINY_RENDERER, physicsClientId=client)
        depth = linear_depth(np.asarray(z_buffer, float).reshape(h, w), 0.05, 5.0)
        values = {"fx": w / 2 / math.tan(hfov / 2), "fy": h / 2 / math.tan(vfov / 2), "cx": w / 2, "cy": h / 2,
                  "position": position.tolist(), "orientation": list(quaternion)}
        points = world_points(Reading("cam", "camera", 0.0, values, depth=depth.astype(np.float32)))
    finally:
        p.disconnect(client)
    on_box = (np.abs(points[:, 0] - 1.0) < 0.08) & (np.abs(points[:, 1]) < 0.9)
    ground = (np.abs(points[:, 0] - 1.0) > 0.15)
    assert on_box.sum() > 20 and ground.sum() > 500
    assert points[on_box, 2] == pytest.approx(0.10, abs=0.01)  # the box top
    assert points[ground, 2] == pytest.approx(0.0, abs=0.01)


def test_mapper_replaces_what_the_new_cloud_covers_and_keeps_what_lies_behind():
    mapper = CloudMapper()
    grid = np.stack(np.meshgrid(np.arange(0.0, 1.0, 0.01), np.arange(-0.3, 0.3, 0.01)), -1).reshape(-1, 2)
    first = np.column_stack([grid, np.zeros(len(grid))])  # ground seen from x = 0
    mapper.update(first, [0, 0, 0.6], np.eye(3))
    assert 50 * 30 <= len(mapper.points) <= 51 * 31  # one point per 2 cm voxel of the 1 m x 0.6 m patch
    # the robot moved 0.5 m: the new cloud (x 0.5..1.5) shows a 5 cm step; the old ground under
    # it goes (but for its one-cell edge, where old and new points both stay)
    second = np.column_stack([grid + [0.5, 0], np.full(len(grid), 0.05)])
    points = mapper.update(second, [0.5, 0, 0.6], np.eye(3))
    old = points[:, 0] < 0.5
    under = (points[:, 0] >= 0.54) & (np.abs(points[:, 1]) < 0.26)
    assert points[old, 2] == pytest.approx(0.0) and points[under, 2] == pytest.approx(0.05)
    assert under.sum() >= 20 * 25
    # map box: 1.5 m behind the base; points farther back are cut
    points = mapper.update(second + [3.0, 0, 0], [3.5, 0, 0.6], np.eye(3))
    assert points[:, 0].min() >= 3.5 - 1.5 - 1e-9


def test_mapper_keeps_the_map_beside_the_slanted_edge_of_the_camera_view():
    # the view is a trapezoid, narrow near the robot: a bar beside its near end lies inside the
    # cloud's bounding box, and a few new points fall in the 4 cm cells on the slanted edge
    mapper = CloudMapper()
    grid = np.stack(np.meshgrid(np.arange(0.3, 1.3, 0.01), np.arange(-0.7, 0.7, 0.01)), -1).reshape(-1, 2)
    bar = np.abs(grid[:, 0] - 0.5) <= 0.025
    mapper.update(np.column_stack([grid, np.where(bar, 0.10, 0.0)]), [0, 0, 0.6], np.eye(3))
    in_view = np.abs(grid[:, 1]) <= 0.1 + 0.5 * (grid[:, 0] - 0.3)
    before = mapper.points[mapper.points[:, 2] > 0.05]
    outside = np.abs(before[:, 1]) > 0.1 + 0.5 * (before[:, 0] - 0.3) + 0.01
    points = mapper.update(np.column_stack([grid[in_view], np.where(bar[in_view], 0.10, 0.0)]), [0, 0, 0.6],
                           np.eye(3))
    top = points[points[:, 2] > 0.05]
    assert len(top) >= len(before) and outside.sum() > 40
    kept = {tuple(np.round(p, 6)) for p in top}
    assert all(tuple(np.round(p, 6)) in kept for p in before[outside])  # every bar point outside the view stays


def test_a_map_the_camera_no_longer_refreshes_stays_as_it_was():
    # the robot walks on (1.3 cm and 0.5 deg a frame) and looks only far ahead: the voxel grid
    # is fixed in the world, so the map behind it is not re-gridded and thinned frame after frame
    mapper = CloudMapper()
    rng = np.random.default_rng(0)
    ground = np.column_stack([rng.uniform(0.0, 1.0, 6000), rng.uniform(-0.3, 0.3, 6000), rng.normal(0.0, 0.02, 6000)])
    first = mapper.update(ground, [0, 0, 0.6], np.eye(3)).copy()
    far = np.column_stack([rng.uniform(2.0, 2.5, 500), rng.uniform(-0.3, 0.3, 500), np.zeros(500)])
    for k in range(1, 41):
        yaw = math.radians(0.5 * k)
        rotation = np.array([[math.cos(yaw), -math.sin(yaw), 0], [math.sin(yaw), math.cos(yaw), 0], [0, 0, 1.0]])
        points = mapper.update(far, [0.013 * k, 0, 0.6], rotation)
    behind = points[points[:, 0] < 1.0]
    assert len(behind) == len(first)
    assert np.sort(behind[:, 0]) == pytest.approx(np.sort(first[:, 0]), abs=1e-9)


def test_the_voxel_filter_gives_open3ds_voxel_means_on_a_world_fixed_grid():
    # Open3D's voxel_down_sample_and_trace with the grid's bounds fixed is the reference
    o3d = pytest.importorskip("open3d")
    rng = np.random.default_rng(3)
    points = rng.uniform([-1.0, -1.0, -0.1], [2.0, 1.0, 0.3], (20000, 3))
    voxel = 0.02
    low, high = np.floor(points.min(axis=0) / voxel) * voxel, np.ceil(points.max(axis=0) / voxel) * voxel + voxel
    cloud = o3d.geometry.PointCloud(o3d.utility.Vector3dVector(points))
    reference = np.asarray(cloud.voxel_down_sample_and_trace(voxel, low, high, False)[0].points)
    ours = voxel_means(points, voxel)
    assert len(ours) == len(reference)
    assert ours[np.lexsort(ours.T)] == pytest.approx(reference[np.lexsort(reference.T)], abs=1e-12)


def test_heightmap_has_mean_heights_a_default_where_empty_and_the_foothold_in_the_middle():
    xy = np.stack(np.meshgrid(np.arange(-0.2, 0.2, 0.005), np.arange(-0.2, 0.2, 0.005)), -1).reshape(-1, 2)
    z = np.where(xy[:, 0] > 0.05, 0.1, 0.0)  # a 10 cm step up 5 cm ahead of the foothold
    z[(xy[:, 1] > 0.1)] = np.nan  # nothing seen on the far left
    points = np.column_stack([xy, z])[~np.isnan(z)]
    points_hf = to_horizontal(points + [1.0, 2.0, 0.0], [1.0, 2.0, 0.6], 0.0)
    hm = heightmap(points_hf, (0.0, 0.0), default_z=-0.6)
    assert hm.shape == (15, 15)
    assert hm[0:5, 3:7] == pytest.approx(-0.6)  # rows back, columns right: all on the ground, shifted by -0.6
    assert hm[12:, 3:7] == pytest.approx(-0.5)  # the step's top, ahead
    assert hm[7, 7] == pytest.approx(-0.6)  # the foothold pixel
    assert hm[:, 14] == pytest.approx(-0.6)  # empty pixels get the default (here equal to the ground)
    # yaw: the same step seen by a base turned 90 deg left lies along -y of its horizontal frame
    turned = to_horizontal(points, [0.0, 0.0, 0.0], math.pi / 2)
    assert turned[:, 1] == pytest.approx(-points[:, 0])


def test_the_map_index_cuts_the_same_heightmap_as_the_whole_map():
    from legbot.perception.heightmap import MapIndex

    rng = np.random.default_rng(3)
    points = np.column_stack([rng.uniform(-2, 2, 20000), rng.uniform(-1, 1, 20000), rng.uniform(0, 0.1, 20000)])
    base, yaw = np.array([0.3, -0.2, 0.6]), 0.4
    index = MapIndex(points)
    for center in ((0.45, 0.3), (-0.3, -0.32), (1.2, 0.0)):
        expected = heightmap(to_horizontal(points, base, yaw), center, default_z=-0.6)
        assert index.heightmap(base, yaw, center, default_z=-0.6) == pytest.approx(expected, abs=1e-12)


@pytest.mark.parametrize("yaw", [0.0, 0.4, -1.3, math.pi / 2])
def test_the_map_index_cuts_the_same_heightmaps_from_a_map_of_several_points_per_column(yaw):
    from legbot.perception.heightmap import MapIndex

    # several points per 2 cm column, as in a run's map (2-4 voxel means), here 4-8 on a
    # 1 cm lattice, so that with yaw 0 many points lie on a pixel border (the cut must put them
    # where the whole map's heightmap puts them)
    rng = np.random.default_rng(5)
    x, y = np.meshgrid(np.round(np.arange(-100, 150) * 0.01, 10), np.round(np.arange(-100, 100) * 0.01, 10),
                       indexing="ij")
    per_column = rng.integers(1, 3, x.size)
    xy = np.repeat(np.column_stack([x.ravel(), y.ravel()]), per_column, axis=0)
    points = np.column_stack([xy, rng.uniform(0.0, 0.12, len(xy))])
    base = np.array([0.0, 0.0, 0.6])
    index = MapIndex(points)
    whole = to_horizontal(points, base, yaw)
    for center in ((0.45, 0.32), (-0.30, -0.32), (0.0, 0.0)):
        for side, edges in ((15, False), (21, False), (21, True)):
            expected = heightmap(whole, center, default_z=-0.6, side_px=side, edges=edges)
            got = index.heightmap(base, yaw, center, default_z=-0.6, side_px=side, edges=edges)
            assert got == pytest.approx(expected, abs=1e-12)


def test_the_landing_height_is_the_ground_under_the_foot_where_the_cell_mean_straddles_a_bar_edge():
    from legbot.perception.foothold import cell_heights, landing_height

    hm = np.zeros((15, 15))
    hm[9:, :] = 0.10  # a bar whose rear face lies 4 cm ahead of the foothold, inside its cell
    assert cell_heights(hm)[1, 1] == pytest.approx(0.02)  # the cell's mean: ground that is not there
    assert landing_height(hm, 0, 0) == pytest.approx(0.0)  # under the foot: the ground
    assert landing_height(hm, 1, 0) == pytest.approx(0.10)  # the forward cell: the bar's top
