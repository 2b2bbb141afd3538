"""Step-on affordances from a DD-GNG topological map (AQuRo paper, Affordance Detection for
Locomotion): triangular facets of the node graph, their normals (eq 1) and slopes (eq 2), and
per-node safe / unsafe labels.

Frames: world z up, so the paper's vertical reference N_ver = [0 1 0] (y up) is [0 0 1] here.
A facet is any 3-clique of the edge graph whose shape quality 4 sqrt(3) area / (a^2 + b^2 + c^2)
(1 for an equilateral triangle, 0 for a degenerate one) is at least ``MIN_QUALITY``: the normal
of a sliver is dominated by range noise. A node is ``safe`` to step on when it has at least
one facet, the area-weighted mean normal of its facets slopes less than ``max_slope_deg`` and
its facets' normals are homogeneous (their spread, the angle whose cosine is the length of that
area-weighted mean of unit normals, is below ``max_slope_deg`` too); ``unsafe`` otherwise
("nodes with non-homogeneous normal vectors", the red nodes of the paper's Fig. 13B: a node on
a small block's top edge has a level mean normal, its facets sloping down on every side);
``unknown`` without facets.
"""

import math

import numpy as np

UP = np.array([0.0, 0.0, 1.0])
MIN_QUALITY = 0.3
SAFE, UNSAFE, UNKNOWN = "safe", "unsafe", "unknown"


def triangles(n_nodes, edges):
    """(T, 3) node indices of every 3-clique of the undirected ``edges`` (E, 2), i < j < k."""
    edges = np.sort(np.asarray(edges, dtype=int).reshape(-1, 2), axis=1)
    if len(edges) == 0:
        return np.zeros((0, 3), dtype=int)
    adjacency = np.zeros((n_nodes, n_nodes), dtype=bool)
    adjacency[edges[:, 0], edges[:, 1]] = adjacency[edges[:, 1], edges[:, 0]] = True
    common = adjacency[edges[:, 0]] & adjacency[edges[:, 1]]
    e, k = np.nonzero(common)
    keep = k > edges[e, 1]
    return np.column_stack([edges[e[keep], 0], edges[e[keep], 1], k[keep]])


def facet_quality(nodes, tris):
    """Shape quality (T,) of triangles: 4 sqrt(3) area / sum of squared edge lengths, 0..1."""
    n0, n1, n2 = (nodes[tris[:, i]] for i in range(3))
    area = np.linalg.norm(np.cross(n1 - n0, n2 - n0), axis=1) / 2
    squares = ((n1 - n0) ** 2).sum(1) + ((n2 - n1) ** 2).sum(1) + ((n0 - n2) ** 2).sum(1)
    return 4 * math.sqrt(3) * area / np.where(squares > 0, squares, 1.0)


def facet_normals(nodes, tris):
    """Unit normals (T, 3) of triangles ``tris`` over ``nodes`` (eq 1), oriented upwards."""
    n0, n1, n2 = (nodes[tris[:, i]] for i in range(3))
    cross = np.cross(n0 - n1, n0 - n2)  # eq 1
    norm = np.linalg.norm(cross, axis=1, keepdims=True)
    normal = cross / np.where(norm > 0, norm, 1.0)
    return normal * np.where(normal @ UP < 0, -1.0, 1.0)[:, None]


def facet_slopes(normals):
    """Slope (rad) of each facet: the angle between its normal and the vertical (eq 2)."""
    return np.arccos(np.clip(normals @ UP, -1.0, 1.0))  # eq 2 with |N_ver| = |N| = 1


def node_labels(nodes, tris, normals, max_slope_deg=20.0):
    """Per node: (label safe/unsafe/unknown, slope (rad) of its area-weighted mean facet normal
    or nan). Averaging over a node's facets keeps range noise on small facets from making a
    flat floor look steep; the spread of the facets' normals about that mean (non-homogeneous
    normals) marks a peak or an edge whose mean normal is level."""
    n0, n1, n2 = (nodes[tris[:, i]] for i in range(3))
    area = np.linalg.norm(np.cross(n1 - n0, n2 - n0), axis=1) / 2
    summed, total = np.zeros((len(nodes), 3)), np.zeros(len(nodes))
    for i in range(3):
        np.add.at(summed, tris[:, i], normals * area[:, None])
        np.add.at(total, tris[:, i], area)
    length = np.linalg.norm(summed, axis=1)
    has = length > 0
    slope, spread = np.full(len(nodes), np.nan), np.full(len(nodes), np.nan)
    slope[has] = facet_slopes(summed[has] / length[has, None])  # eq 2 on the mean normal
    spread[has] = np.arccos(np.clip(length[has] / total[has], -1.0, 1.0))
    steep = np.maximum(slope, spread) > math.radians(max_slope_deg)
    labels = np.full(len(nodes), UNKNOWN, dtype=object)
    labels[has & ~steep] = SAFE
    labels[has & steep] = UNSAFE
    return labels, slope


def affordances(nodes, edges, max_slope_deg=20.0):
    """Facets, normals, slopes and node labels of a topological map: a dict of arrays."""
    nodes = np.asarray(nodes, dtype=float)
    tris = triangles(len(nodes), edges)
    tris = tris[facet_quality(nodes, tris) >= MIN_QUALITY] if len(tris) else tris
    normals = facet_normals(nodes, tris) if len(tris) else np.zeros((0, 3))
    slopes = facet_slopes(normals)
    labels, node_slope = node_labels(nodes, tris, normals, max_slope_deg)
    return {"triangles": tris, "normals": normals, "slopes": slopes, "labels": labels, "node_slope": node_slope}


def safe_foothold(nodes, labels, target_xy, clearance_m=0.04):
    """The safe node nearest ``target_xy`` (world x, y) that is at least ``clearance_m`` (in x-y)
    from every unsafe node; None when there is none."""
    nodes = np.asarray(nodes, dtype=float)
    safe, unsafe = labels == SAFE, labels == UNSAFE
    if not safe.any():
        return None
    candidates = nodes[safe]
    if unsafe.any():
        gap = np.linalg.norm(candidates[:, None, :2] - nodes[unsafe][None, :, :2], axis=2).min(axis=1)
        candidates = candidates[gap >= clearance_m]
    if len(candidates) == 0:
        return None
    return candidates[np.argmin(np.linalg.norm(candidates[:, :2] - np.asarray(target_xy), axis=1))]
