"""AQuRo's attention-driven topological map: the quad-ToF head's four clouds merged in the world
frame, a DD-GNG grown over them, step-on affordances on its facets.

Attention (paper, Avoiding a Sudden Obstacle): regions around the intended footholds, and
around every node the last update found unsafe ("the affordance system asks the attention
process to focus on the obstacle"), so an obstacle gains nodes over successive updates.
"""

import dataclasses

import numpy as np

from legbot.perception.affordance import SAFE, UNSAFE, affordances
from legbot.perception.ddgng import DDGng, GngParams, Region
from legbot.readings import Reading
from legbot.sensors.frames import rotation_matrix

COLOURS = {SAFE: (0.1, 0.8, 0.2, 1.0), UNSAFE: (0.9, 0.1, 0.1, 1.0), "unknown": (0.6, 0.6, 0.6, 1.0)}


def merge_tof(readings):
    """(M, 3) world-frame points of every ``tof`` Reading in ``readings`` (name -> Reading)."""
    clouds = []
    for reading in readings.values():
        if reading.kind != "tof" or reading.points is None or not len(reading.points):
            continue
        rotation = rotation_matrix(reading.values["orientation"])
        clouds.append(reading.points.astype(float) @ rotation.T + np.asarray(reading.values["position"]))
    return np.vstack(clouds) if clouds else np.zeros((0, 3))


def crop(points, centre_xy, yaw, ahead_m=(0.05, 1.5), half_width_m=0.5, max_z_m=1.0):
    """Points in a box ahead of the body: ``ahead_m`` (min, max) along the heading from
    ``centre_xy``, within ``half_width_m`` sideways and below ``max_z_m``."""
    d = points[:, :2] - np.asarray(centre_xy)
    along = d @ np.array([np.cos(yaw), np.sin(yaw)])
    side = d @ np.array([-np.sin(yaw), np.cos(yaw)])
    keep = (along >= ahead_m[0]) & (along <= ahead_m[1]) & (np.abs(side) <= half_width_m) & (points[:, 2] < max_z_m)
    return points[keep]


@dataclasses.dataclass(frozen=True)
class MapParams:
    """Topological map settings: DD-GNG iterations per update, attention region radii and
    weights, the affordance slope limit, the node budget, and the cloud size an update samples
    from (a larger merged cloud is randomly thinned to ``max_points`` first; the gas draws only
    iterations x batch points per update anyway)."""

    iterations: int = 40
    foothold_radius_m: float = 0.08
    foothold_weight: float = 6.0
    obstacle_radius_m: float = 0.05
    obstacle_weight: float = 6.0
    max_obstacle_regions: int = 20
    max_slope_deg: float = 20.0
    max_nodes: int = 300
    max_points: int = 20000


class TopologicalMap:
    """Updates a DD-GNG from merged ToF clouds and labels its nodes safe / unsafe."""

    def __init__(self, params=MapParams(), seed=0):
        self.params = params
        self.gng = DDGng(GngParams(max_nodes=params.max_nodes), seed=seed)
        self.labels = np.zeros(0, dtype=object)
        self.regions = ()

    def _attention(self, footholds):
        p = self.params
        regions = [Region(f"foothold_{name}", tuple(xyz), p.foothold_radius_m, p.foothold_weight)
                   for name, xyz in footholds.items()]
        unsafe = self.gng.nodes[self.labels == UNSAFE][: p.max_obstacle_regions] if len(self.labels) else []
        regions += [Region(f"obstacle_{i}", tuple(n), p.obstacle_radius_m, p.obstacle_weight)
                    for i, n in enumerate(unsafe)]
        return regions

    def update(self, points, footholds):
        """One update over world ``points`` with attention on ``footholds`` (name -> xyz m)."""
        self.regions = self._attention(footholds)
        if len(points) > self.params.max_points:
            points = points[self.gng.rng.choice(len(points), self.params.max_points, replace=False)]
        self.gng.fit(points, self.params.iterations, self.regions)
        self.labels = affordances(self.gng.nodes, self.gng.edges, self.params.max_slope_deg)["labels"]
        return self

    def counts(self):
        """Node counts: per foothold region, in the obstacle regions together, and outside them all."""
        nodes, out = self.gng.nodes, {}
        inside_any, obstacle = np.zeros(len(nodes), dtype=bool), np.zeros(len(nodes), dtype=bool)
        for region in self.regions:
            inside = np.linalg.norm(nodes - np.asarray(region.center), axis=1) <= region.radius
            inside_any |= inside
            if region.name.startswith("obstacle_"):
                obstacle |= inside
            else:
                out[region.name] = int(inside.sum())
        out["obstacle"] = int(obstacle.sum())
        out["outside"] = int((~inside_any).sum())
        return out

    def reading(self, name, t):
        """The map as a Reading: values (node counts) and ``markers`` for the SceneUpdate."""
        labels = self.labels
        values = {"n_nodes": int(len(self.gng.nodes)), "n_edges": int(len(self.gng.edges)),
                  "n_safe": int((labels == SAFE).sum()), "n_unsafe": int((labels == UNSAFE).sum()),
                  "regions": self.counts()}
        colours = np.array([COLOURS[str(label)] for label in labels]) if len(labels) else np.zeros((0, 4))
        markers = {"nodes": self.gng.nodes.copy(), "edges": self.gng.edges.copy(), "colors": colours}
        return Reading(name, "ddgng", t, values, markers=markers)
