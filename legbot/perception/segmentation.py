"""Terrain segmentation of a merged LiDAR cloud with Open3D (the centauro paper, sec. 2.1).

Pure functions on (N, 3) world-frame point arrays (m). The pipeline: crop in front of the robot
(pass-through), voxel-grid downsampling, statistical outlier removal; the ground (the
RANSAC plane of the points near the height the robot's wheels stand on); horizontal planes
(normals, keep those within 45 deg of vertical, Euclidean clustering, a RANSAC plane per
cluster) and the gaps between them; obstacles (highest point per 3 cm x-y cell, clustering on
distance and height, a plane fit of each top surface, projection to x-y, oriented bounding box;
height = mean z of the top-surface points above the ground; an obstacle whose top the LiDAR did
not see, e.g. a column taller than the crop, gets the box of its footprint up to its highest
point, a lower bound marked ``top_seen=False``).
"""

import dataclasses
import math

import cv2
import numpy as np
import open3d as o3d


@dataclasses.dataclass(frozen=True)
class Box:
    """An obstacle's oriented box: depth along ``yaw_deg`` (world frame), width across it (m);
    height above the ground (m); ``center_xy`` (m, world); ``top_z`` world z of the top (m);
    ``top_seen`` False when no top surface was seen (the height is then that of the highest
    point seen, a lower bound)."""

    depth_m: float
    width_m: float
    height_m: float
    center_xy: tuple
    yaw_deg: float
    top_z: float
    n_top_points: int
    top_seen: bool = True

    def to_values(self):
        """The box as the JSON fields of the plan and perception logs."""
        return {"depth_m": self.depth_m, "width_m": self.width_m, "height_m": self.height_m,
                "center_xy": list(self.center_xy), "yaw_deg": self.yaw_deg}

    def to_estimate(self, t, source):
        """The box as a /perception/obstacle_estimates entry (box form: size along ``yaw``)."""
        return {"t": t, "source": source, "center": list(self.center_xy),
                "size": [self.depth_m, self.width_m, self.height_m], "yaw": math.radians(self.yaw_deg)}

    def contains(self, xy):
        """Whether the x-y point ``xy`` (m, world) lies inside the footprint."""
        return bool(_inside(np.asarray([xy], float), self)[0])

    def corners(self):
        """The four x-y corners (m, world) of the footprint, (4, 2)."""
        c, s = math.cos(math.radians(self.yaw_deg)), math.sin(math.radians(self.yaw_deg))
        u, v = np.array([c, s]), np.array([-s, c])
        half_d, half_w = self.depth_m / 2, self.width_m / 2
        centre = np.asarray(self.center_xy)
        return np.array([centre + a * half_d * u + b * half_w * v for a, b in ((1, 1), (-1, 1), (-1, -1), (1, -1))])


@dataclasses.dataclass(frozen=True)
class Plane:
    """A horizontal planar region: world z of its RANSAC plane at its centroid, centroid x-y,
    its x-y extent along the robot's heading (near, far) and across it (right, left), in m
    (world x-y projected on the heading and on its left normal)."""

    z: float
    centroid_xy: tuple
    near_far_m: tuple
    n_points: int
    side_m: tuple


@dataclasses.dataclass(frozen=True)
class Segmentation:
    """The pipeline's result: the filtered cloud with a label per point (-1 ground, -2 other
    non-obstacle, k >= 0 obstacle k), the ground z, horizontal planes, the gaps between them
    along the heading (m) and the obstacle boxes (nearest first), seen facing ``heading`` (rad)."""

    points: np.ndarray
    labels: np.ndarray
    ground_z: float
    planes: tuple
    gaps_m: tuple
    boxes: tuple
    obstacle_cells: np.ndarray
    heading: float

    def scene_boxes(self):
        """Planes and obstacle boxes to draw (legbot.readings.Reading.boxes, world frame): each
        plane a PLANE_THICKNESS_M thin box over its extent along and across the heading, each
        obstacle its oriented box from the ground to its top."""
        c, s = math.cos(self.heading), math.sin(self.heading)
        drawn = []
        for k, plane in enumerate(self.planes):
            along, side = sum(plane.near_far_m) / 2, sum(plane.side_m) / 2
            drawn.append({"position": [along * c - side * s, along * s + side * c, plane.z], "yaw": self.heading,
                          "size": [plane.near_far_m[1] - plane.near_far_m[0], plane.side_m[1] - plane.side_m[0],
                                   PLANE_THICKNESS_M], "color": GROUND_RGBA if k == 0 else PLANE_RGBA})
        for box in self.boxes:
            drawn.append({"position": [*box.center_xy, box.top_z - box.height_m / 2],
                          "yaw": math.radians(box.yaw_deg), "size": [box.depth_m, box.width_m, box.height_m],
                          "color": BOX_RGBA})
        return drawn


PLANE_THICKNESS_M = 0.004
GROUND_RGBA, PLANE_RGBA, BOX_RGBA = (0.5, 0.5, 0.5, 0.3), (0.2, 0.4, 0.9, 0.5), (0.9, 0.4, 0.1, 0.6)


EDGE_QUANTILE = 0.05  # box extents from the 5th-95th percentile of the top points (see oriented_box)


def _cloud(points):
    cloud = o3d.geometry.PointCloud()
    cloud.points = o3d.utility.Vector3dVector(np.ascontiguousarray(points, dtype=np.float64))
    return cloud


def fit_plane(points, distance_m, rng, iterations=200, batch=16, score_points=3000):
    """RANSAC plane of ``points``: ((a, b, c, d) with unit normal, inlier indices), like Open3D's
    segment_plane (three-point samples, the model with most points within ``distance_m`` wins,
    then a least-squares refit on its inliers), but with samples drawn from numpy Generator
    ``rng`` in one thread; the models are scored on every k-th point, at most ``score_points``
    of them (a platform filling the view is ~12k points: its fits took ~100 ms CPU). Open3D's
    multi-threaded RANSAC gives other planes from run to run on the same cloud, even with its
    seed set (isl-org/Open3D#7270), so the same run would not give the same boxes."""
    samples = points[rng.integers(0, len(points), size=(iterations, 3))]
    normals = np.cross(samples[:, 1] - samples[:, 0], samples[:, 2] - samples[:, 0])
    lengths = np.linalg.norm(normals, axis=1)
    keep = lengths > 1e-12
    normals, origins = normals[keep] / lengths[keep, None], samples[keep, 0]
    if not len(normals):
        return np.array([0.0, 0.0, 1.0, -float(points[:, 2].mean())]), np.arange(len(points))
    offsets = np.einsum("ij,ij->i", origins, normals)
    stride = math.ceil(len(points) / score_points)  # every stride-th point scores the models
    coords = np.ascontiguousarray(points[::stride].T)  # x, y, z rows
    counts = np.concatenate([_inlier_counts(coords, normals[k:k + batch], offsets[k:k + batch], distance_m)
                             for k in range(0, len(normals), batch)])
    best = int(np.argmax(counts))
    inliers = np.flatnonzero(np.abs((points - origins[best]) @ normals[best]) <= distance_m)
    centroid = points[inliers].mean(axis=0)
    normal = np.linalg.svd(points[inliers] - centroid, full_matrices=False)[2][-1]  # least-squares refit
    normal = normal if normal[2] >= 0 else -normal
    inliers = np.flatnonzero(np.abs((points - centroid) @ normal) <= distance_m)
    return np.append(normal, -float(normal @ centroid)), inliers


def _inlier_counts(coords, normals, offsets, distance_m):
    """Per plane p.n = o (``normals`` (B, 3), ``offsets`` (B,)), how many points (``coords``: their
    x, y and z rows, (3, N)) lie within ``distance_m`` of it: the (B, N) distances built
    coordinate by coordinate, one contiguous row per model (a matrix product spreads over BLAS
    threads, which on a shared 2-core machine spin rather than count: 3-4x the CPU time; ``fit_plane``
    passes 16 models at a time, whose distances stay in the cache: a third of the time of 64)."""
    x, y, z = coords
    distance = normals[:, :1] * x
    distance += normals[:, 1:2] * y
    distance += normals[:, 2:3] * z
    distance -= offsets[:, None]
    np.abs(distance, out=distance)
    return np.count_nonzero(distance <= distance_m, axis=1)


def crop_ahead(points, robot_xy, heading, params):
    """The points in a box ahead of the robot: x in crop_ahead_m and |y| <= crop_side_m in the
    robot's heading frame, z within crop_z_m (pass-through filter)."""
    c, s = math.cos(heading), math.sin(heading)
    rx, ry = points[:, 0] - robot_xy[0], points[:, 1] - robot_xy[1]
    x, y = rx * c + ry * s, rx * -s + ry * c  # element by element: no BLAS threads for a 2-vector product
    (x0, x1), (z0, z1) = params.crop_ahead_m, params.crop_z_m
    keep = (x >= x0) & (x <= x1) & (np.abs(y) <= params.crop_side_m) & (points[:, 2] >= z0) & (points[:, 2] <= z1)
    return points[keep]


def filter_cloud(points, params):
    """Voxel-grid downsampling, then statistical outlier removal (Open3D)."""
    cloud = _cloud(points).voxel_down_sample(params.voxel_m)
    if len(cloud.points) > params.outlier_neighbours:
        cloud, _ = cloud.remove_statistical_outlier(params.outlier_neighbours, params.outlier_std_ratio)
    return np.asarray(cloud.points)


def horizontal_mask(points, params):
    """True for points whose estimated normal is within horizontal_deg of vertical."""
    cloud = _cloud(points)
    cloud.estimate_normals(o3d.geometry.KDTreeSearchParamHybrid(radius=params.normal_radius_m, max_nn=30))
    return np.abs(np.asarray(cloud.normals)[:, 2]) >= math.cos(math.radians(params.horizontal_deg))


def horizontal_planes(points, heading, params, rng):
    """Planar horizontal regions: Euclidean clusters of the points, a RANSAC plane per cluster
    (samples from numpy Generator ``rng``)."""
    if len(points) < params.cluster_min_points:
        return []
    labels = np.asarray(_cloud(points).cluster_dbscan(params.cluster_eps_m, params.cluster_min_points))
    planes = []
    for k in range(labels.max() + 1 if len(labels) else 0):
        members = points[labels == k]
        if len(members) < 3:
            continue
        model, inliers = fit_plane(members, params.plane_distance_m, rng)
        a, b, c, d = model
        if abs(c) < 1e-6:
            continue
        centroid = members[inliers].mean(axis=0)
        z = -(a * centroid[0] + b * centroid[1] + d) / c
        planes.append(_plane(float(z), members[inliers], heading))
    return sorted(planes, key=lambda plane: -plane.n_points)


def _plane(z, points, heading):
    """The Plane at world height ``z`` spanned by the x-y of ``points``."""
    along = points[:, :2] @ [math.cos(heading), math.sin(heading)]
    side = points[:, :2] @ [-math.sin(heading), math.cos(heading)]
    return Plane(z, tuple(points[:, :2].mean(axis=0)), (float(along.min()), float(along.max())), len(points),
                 (float(side.min()), float(side.max())))


def plane_gaps(planes):
    """Distances (m) along the heading between consecutive horizontal regions, nearest first."""
    spans = sorted(plane.near_far_m for plane in planes)
    return tuple(max(0.0, b[0] - a[1]) for a, b in zip(spans, spans[1:]) if b[0] > a[1])


def ground_candidates(points, support_z, params):
    """The points within min_obstacle_height_m of ``support_z`` (m) that lie in no cell_m x-y
    cell holding, or next to one holding, a higher point: the foot of an obstacle's face (its
    points at ground height, spread by range noise) stays out of the ground's height, which
    it would raise by a centimetre when little ground is in view."""
    if len(points) == 0:
        return points
    cells = np.floor(points[:, :2] / params.cell_m).astype(np.int64)
    cells -= cells.min(axis=0) - 1
    raised = points[:, 2] - support_z >= params.min_obstacle_height_m
    blocked = np.zeros(tuple(cells.max(axis=0) + 2), np.uint8)
    blocked[cells[raised, 0], cells[raised, 1]] = 1
    blocked = cv2.dilate(blocked, np.ones((3, 3), np.uint8)).astype(bool)
    return points[(np.abs(points[:, 2] - support_z) < params.min_obstacle_height_m) & ~blocked[cells[:, 0], cells[:, 1]]]


def highest_per_cell(points, cell_m):
    """The highest point of every occupied x-y cell of size ``cell_m`` (m)."""
    if len(points) == 0:
        return points
    cells = np.floor(points[:, :2] / cell_m).astype(np.int64)
    order = np.lexsort((-points[:, 2], cells[:, 1], cells[:, 0]))
    cells, ordered = cells[order], points[order]
    first = np.ones(len(ordered), bool)
    first[1:] = np.any(cells[1:] != cells[:-1], axis=1)
    return ordered[first]


def obstacle_clusters(cells, ground_z, params):
    """Labels (k >= 0, -1 for none) of the obstacles among the highest-point ``cells``: DBSCAN's
    clusters on distance and height, then the Euclidean clusters of the cells DBSCAN leaves out
    that rise ``face_min_height_m`` above ``ground_z``: a thin wall or column seen face-on is a
    line of cells with few neighbours each, which a density threshold drops, while the tails of
    the range noise (single returns 5-12 cm up in a map merged while standing) stay out."""
    labels = np.asarray(_cloud(cells).cluster_dbscan(params.cluster_eps_m, params.cluster_min_points))
    left = np.flatnonzero(labels < 0)
    if len(left) < params.cluster_min_points:
        return labels
    faces = euclidean_clusters(cells[left], params.cluster_eps_m, params.cluster_min_points)
    for k in range(faces.max() + 1):
        members = left[faces == k]
        if cells[members, 2].max() - ground_z >= params.face_min_height_m:
            labels[members] = labels.max() + 1
    return labels


def euclidean_clusters(points, eps_m, min_size):
    """Labels (k >= 0, -1 for none) of the Euclidean clusters of ``points``: the sets connected
    by steps of at most ``eps_m``, those of at least ``min_size`` points kept (as PCL's
    EuclideanClusterExtraction, which the paper uses; Open3D's DBSCAN with one point per core
    gives the connected sets)."""
    labels = np.asarray(_cloud(points).cluster_dbscan(eps_m, 1))
    sizes = np.bincount(labels)
    kept = np.flatnonzero(sizes >= min_size)
    relabel = np.full(len(sizes), -1)
    relabel[kept] = np.arange(len(kept))
    return relabel[labels]


def oriented_box(top_points, footprint_points, ground_z, heading):
    """The Box of one obstacle: orientation from the minimum-area rectangle of the x-y
    projection of ``footprint_points`` (OpenCV); extent along each rectangle axis from the
    5th and 95th percentiles of the points, scaled by 1 / 0.9 as for points spread evenly over
    the top (the extreme points of a LiDAR with centimetres of range noise overshoot the edges
    by about two noise deviations; inner percentiles barely move); height from the mean z of
    ``top_points`` above ``ground_z``; depth is the side closer to ``heading``."""
    xy = footprint_points[:, :2]
    _, _, angle = cv2.minAreaRect(xy.astype(np.float32))
    sides = []
    for axis_angle in (math.radians(angle), math.radians(angle) + math.pi / 2):
        along = xy @ [math.cos(axis_angle), math.sin(axis_angle)]
        low, high = np.percentile(along, [EDGE_QUANTILE * 100, 100 - EDGE_QUANTILE * 100])
        sides.append((float(high - low) / (1 - 2 * EDGE_QUANTILE), axis_angle, (low + high) / 2))
    # the depth axis: the rectangle axis closest to the robot's heading, signed along it
    i = int(np.argmax([abs(math.cos(a - heading)) for _, a, _ in sides]))
    (depth, depth_axis, mid_d), (width, width_axis, mid_w) = sides[i], sides[1 - i]
    centre = (mid_d * np.array([math.cos(depth_axis), math.sin(depth_axis)]) +
              mid_w * np.array([math.cos(width_axis), math.sin(width_axis)]))
    if math.cos(depth_axis - heading) < 0:
        depth_axis += math.pi
    yaw = math.degrees(math.remainder(depth_axis, math.tau))
    top = float(top_points[:, 2].mean())
    return Box(depth, width, top - ground_z, (float(centre[0]), float(centre[1])), yaw, top, len(top_points))


def segment(points, robot_xy, heading, support_z, params):
    """Run the whole pipeline on world-frame ``points`` seen from a robot at ``robot_xy``
    facing ``heading`` (rad) whose wheels stand at world height ``support_z`` (m); returns a
    Segmentation (boxes nearest first).

    The ground is the plane the robot stands on: the RANSAC plane of the filtered crop's points
    near ``support_z`` (ground_candidates; a platform that fills the view ahead is then an
    obstacle, not the ground); without such points in view, or when their plane is not
    horizontal, there is no ground to measure heights from and no box. Normals, horizontal
    planes and obstacle clusters are computed on the raised points only, which keeps one merged
    scan within the paper's 10 Hz.
    """
    # RANSAC samples at random: same cloud, same boxes; the ground's own stream, so that how many
    # ground points are in view does not change the samples of the obstacles' fits
    ground_rng, rng = np.random.default_rng(params.ransac_seed).spawn(2)
    cropped = filter_cloud(crop_ahead(points, robot_xy, heading, params), params)
    empty = Segmentation(cropped, np.full(len(cropped), -2), float(support_z), (), (), (), np.zeros((0, 3)), heading)
    near = ground_candidates(cropped, support_z, params)
    if len(near) < params.cluster_min_points:
        return empty  # no ground in view
    model, inliers = fit_plane(near, params.plane_distance_m, ground_rng)
    if abs(model[2]) < math.cos(math.radians(params.horizontal_deg)):
        return empty  # no horizontal ground in view
    ground_pts = near[inliers]
    ground_z = float(ground_pts[:, 2].mean())
    labels = np.full(len(cropped), -2)
    above = cropped[:, 2] - ground_z
    labels[above < params.min_obstacle_height_m] = -1
    raised = cropped[above >= params.min_obstacle_height_m]
    planes = [_plane(ground_z, ground_pts, heading)]
    flat = horizontal_mask(raised, params) if len(raised) >= params.cluster_min_points else np.zeros(0, bool)
    if len(raised) >= params.cluster_min_points:
        planes += horizontal_planes(raised[flat], heading, params, rng)
    cells = highest_per_cell(raised, params.cell_m)
    boxes, box_labels = [], np.full(len(cells), -1)
    if len(cells) >= params.cluster_min_points:
        box_labels = obstacle_clusters(cells, ground_z, params)
    for k in range(box_labels.max() + 1 if len(box_labels) else 0):
        boxes.append(_cluster_box(cells[box_labels == k], raised[flat], ground_z, heading, params, rng))
    origin = np.asarray(robot_xy)
    boxes.sort(key=lambda box: float(np.linalg.norm(np.asarray(box.center_xy) - origin)))
    for k, box in enumerate(boxes):
        labels[_inside(cropped, box) & (above >= params.min_obstacle_height_m)] = k
    return Segmentation(cropped, labels, ground_z, tuple(planes), plane_gaps(planes[1:]), tuple(boxes),
                        cells[box_labels >= 0] if len(cells) else cells, heading)


def _cluster_box(cells, raised, ground_z, heading, params, rng):
    """The Box of one cluster of highest-point cells: its top surface is the RANSAC plane of
    the raised horizontal-normal points ``raised`` over the cluster's cells (front-face points,
    with horizontal normals, stay out); the footprint is the x-y projection of the cluster's
    highest points at the top surface's height together with the top-surface points. A cluster
    with no horizontal top surface in view (only its face seen, e.g. a column taller than the
    crop or seen from close) is still an obstacle: the box of its cells' footprint up to its
    highest point, ``top_seen`` False."""
    lo, hi = cells[:, :2].min(axis=0) - params.cell_m, cells[:, :2].max(axis=0) + params.cell_m
    near = raised[np.all((raised[:, :2] >= lo) & (raised[:, :2] <= hi), axis=1)]
    top_z = cells[:, 2].max()
    candidates = near[near[:, 2] >= top_z - 3 * params.plane_distance_m]
    if len(candidates) >= 3:
        model, inliers = fit_plane(candidates, params.top_distance_m, rng)
        if abs(model[2]) >= math.cos(math.radians(params.horizontal_deg)) and len(inliers) >= 3:
            top = candidates[inliers]
            top_z = top[:, 2].mean()
            edges = cells[cells[:, 2] >= top_z - params.top_distance_m]  # highest points on the top, edges included
            return oriented_box(top, np.concatenate([top, edges]), ground_z, heading)
    highest = cells[[int(np.argmax(cells[:, 2]))]]  # no top surface seen: the height is a lower bound
    return dataclasses.replace(oriented_box(highest, cells, ground_z, heading), top_seen=False)


def _inside(points, box):
    """True for points whose x-y projection lies inside the box footprint."""
    c, s = math.cos(math.radians(box.yaw_deg)), math.sin(math.radians(box.yaw_deg))
    rel = points[:, :2] - np.asarray(box.center_xy)
    return (np.abs(rel @ [c, s]) <= box.depth_m / 2) & (np.abs(rel @ [-s, c]) <= box.width_m / 2)
