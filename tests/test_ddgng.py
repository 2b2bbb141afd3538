"""DD-GNG and its affordances on synthetic clouds with known answers: a flat floor is safe
everywhere, a tilted plane has its tilt as facet slope, a box's sides are unsafe, attention
regions get more nodes, and the same seed gives the same map."""

import math

import numpy as np
import pytest

from legbot.perception.affordance import SAFE, UNSAFE, affordances, safe_foothold, triangles
from legbot.perception.ddgng import DDGng, GngParams, Region


def plane(n=20000, tilt_deg=0.0, seed=0):
    rng = np.random.default_rng(seed)
    x, y = rng.uniform(0, 1, n), rng.uniform(-0.5, 0.5, n)
    return np.c_[x, y, x * math.tan(math.radians(tilt_deg))]


def box_on_floor(seed=0):
    """A floor 1 x 1 m with a 0.2 x 0.3 x 0.12 m box at x 0.4..0.6, its top and its four sides."""
    rng = np.random.default_rng(seed)
    floor = plane(20000, seed=seed)
    floor = floor[~((floor[:, 0] > 0.4) & (floor[:, 0] < 0.6) & (abs(floor[:, 1]) < 0.15))]
    top = np.c_[rng.uniform(0.4, 0.6, 3000), rng.uniform(-0.15, 0.15, 3000), np.full(3000, 0.12)]
    z = rng.uniform(0, 0.12, 2000)
    sides = [np.c_[np.full(2000, x), rng.uniform(-0.15, 0.15, 2000), z] for x in (0.4, 0.6)]
    sides += [np.c_[rng.uniform(0.4, 0.6, 2000), np.full(2000, y), z] for y in (-0.15, 0.15)]
    return np.vstack([floor, top] + sides)


def fit(points, regions=(), seed=3, iterations=500):
    return DDGng(GngParams(max_nodes=300), seed=seed).fit(points, iterations, regions)


def test_triangles_are_the_3_cliques():
    edges = [(0, 1), (1, 2), (0, 2), (2, 3), (1, 3), (3, 4)]
    assert triangles(5, edges).tolist() == [[0, 1, 2], [1, 2, 3]]


def test_a_flat_floor_has_flat_facets_and_is_safe():
    gng = fit(plane())
    aff = affordances(gng.nodes, gng.edges)
    assert len(aff["triangles"]) > 50
    assert np.degrees(np.median(aff["slopes"])) < 3
    labelled = aff["labels"][aff["labels"] != "unknown"]
    assert (labelled == SAFE).mean() > 0.9


@pytest.mark.parametrize("tilt", [15.0, 30.0])
def test_a_tilted_plane_slopes_by_its_tilt(tilt):
    gng = fit(plane(tilt_deg=tilt))
    aff = affordances(gng.nodes, gng.edges)
    assert np.degrees(np.median(aff["slopes"])) == pytest.approx(tilt, abs=3.0)


def test_a_peak_with_a_level_mean_normal_is_unsafe():
    """A node 2 cm above a hexagon of floor nodes 2.5 cm away (a small block's top seen by one
    node): its six facets slope 39 deg on every side, their mean normal is vertical, the normals
    are not homogeneous (the paper's red nodes); the ring nodes' facets (the peak's and, beyond
    them, a second flat ring's) spread less; a flat hexagon's centre is safe."""
    ring = [(0.025 * math.cos(a), 0.025 * math.sin(a), 0.0) for a in np.radians(np.arange(0, 360, 60))]
    outer = [(0.06 * math.cos(a), 0.06 * math.sin(a), 0.0) for a in np.radians(np.arange(30, 390, 60))]
    edges = [(0, i) for i in range(1, 7)] + [(i, i % 6 + 1) for i in range(1, 7)]
    edges += [(i, 7 + (i - 1)) for i in range(1, 7)] + [(i % 6 + 1, 7 + (i - 1)) for i in range(1, 7)]
    for height, expected in ((0.02, UNSAFE), (0.0, SAFE)):
        nodes = np.array([(0.0, 0.0, height)] + ring + outer)
        aff = affordances(nodes, edges)
        assert aff["labels"][0] == expected
        assert np.degrees(aff["node_slope"][0]) < 1.0  # the mean normal is level either way


def test_a_box_has_unsafe_sides_and_safe_floor_far_from_it():
    gng = fit(box_on_floor(), regions=[Region("box", (0.5, 0.0, 0.06), 0.25, 4.0)], iterations=900)
    aff = affordances(gng.nodes, gng.edges)
    nodes, labels = gng.nodes, aff["labels"]
    far = (np.abs(nodes[:, 0] - 0.5) > 0.25) & (nodes[:, 2] < 0.01)
    near_side = (np.abs(np.abs(nodes[:, 0] - 0.5) - 0.1) < 0.01) & (nodes[:, 2] > 0.03) & (nodes[:, 2] < 0.09)
    assert (labels[far] == SAFE).mean() > 0.8
    side_labels = labels[near_side & (labels != "unknown")]
    assert len(side_labels) >= 3 and (side_labels == UNSAFE).all()
    foothold = safe_foothold(nodes, labels, (0.5, 0.0), clearance_m=0.05)  # the box centre asked for
    assert foothold is not None
    outside = np.abs(foothold[0] - 0.5) > 0.1 + 0.05 or np.abs(foothold[1]) > 0.15 + 0.05
    on_top = foothold[2] > 0.1 and np.abs(foothold[0] - 0.5) < 0.05 and np.abs(foothold[1]) < 0.1
    assert outside or on_top


def test_attention_regions_get_denser():
    region = Region("foothold", (0.5, 0.0, 0.0), 0.15, 6.0)
    plain, focused = fit(plane()), fit(plane(), regions=[region])
    area_share = math.pi * 0.15 ** 2  # of the 1 m^2 plane
    assert plain.counts_in([region])["foothold"] / len(plain.nodes) == pytest.approx(area_share, abs=0.04)
    assert focused.counts_in([region])["foothold"] / len(focused.nodes) > 2 * area_share


def test_same_seed_same_map_and_nodes_lie_on_the_cloud():
    a, b = fit(plane(), seed=5, iterations=300), fit(plane(), seed=5, iterations=300)
    assert np.array_equal(a.nodes, b.nodes) and np.array_equal(a.edges, b.edges)
    assert np.abs(a.nodes[:, 2]).max() < 1e-9
    c = fit(plane(), seed=6, iterations=300)
    assert not np.array_equal(a.nodes, c.nodes)
