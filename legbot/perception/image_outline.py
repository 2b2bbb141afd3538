"""The outline of an obstacle blob in a camera image (titan8 paper, section 3, Fig. 5): the
convex polygon of the blob (cv2.convexHull, cv2.approxPolyDP) grown to the pixel boundary, the
image borders it touches, and its edges classified as horizontal, vertical, receding (towards
the vanishing point) or along the border, walked from the front-bottom-right corner round to
the front-bottom-left one. legbot.perception.obstacle_image reads the visible faces and the
paper's corners P1..P6 off that walk."""

import dataclasses
import math

import cv2
import numpy as np

#: Edge classes of the obstacle outline in the level image.
HORIZONTAL, VERTICAL, RECEDING, BORDER = "H", "V", "R", "X"


def outline_polygon(blob, camera, epsilon_px):
    """The blob's convex outline in continuous pixels (N, 2), grown by half a pixel to the
    pixel boundary, and per vertex whether it lies on the image border."""
    hull = cv2.convexHull(blob)
    approx = cv2.approxPolyDP(hull, epsilon_px, True).reshape(-1, 2).astype(float)
    # vertices on the image border (pixel-index coordinates, before the half-pixel growth)
    on_border = ((approx[:, 0] <= 0.5) | (approx[:, 0] >= camera.width_px - 1.5)
                 | (approx[:, 1] <= 0.5) | (approx[:, 1] >= camera.height_px - 1.5))
    pts = _grow(approx + 0.5, 0.5)
    pts[:, 0] = np.clip(pts[:, 0], 0.0, camera.width_px)
    pts[:, 1] = np.clip(pts[:, 1], 0.0, camera.height_px)
    return pts, on_border


def _grow(pts, d):
    """A convex polygon (N, 2) with every edge moved outwards by ``d`` (px): the outline of
    boundary pixel centres becomes the outline of the pixels themselves."""
    n = len(pts)
    if n < 3:
        return pts
    area2 = np.sum(pts[:, 0] * np.roll(pts[:, 1], -1) - np.roll(pts[:, 0], -1) * pts[:, 1])
    sign = 1.0 if area2 > 0 else -1.0
    out = np.empty_like(pts)
    for i in range(n):
        a, b, c = pts[i - 1], pts[i], pts[(i + 1) % n]
        n1, n2 = _normal(b - a) * sign, _normal(c - b) * sign
        bisector = n1 + n2
        cos_half = max(0.2, math.sqrt(max(0.0, (1.0 + float(n1 @ n2)) / 2.0)))
        out[i] = b + bisector / max(np.linalg.norm(bisector), 1e-9) * d / cos_half
    return out


def _normal(v):
    """The unit normal (vy, -vx) / |v| of a 2-vector: outward for a polygon of positive area."""
    length = math.hypot(v[0], v[1])
    return np.array([v[1], -v[0]]) / max(length, 1e-12)


def cut_sides(polygon, on_border, camera):
    """Which image borders the outline's border vertices lie on."""
    sides = set()
    for (x, y), flag in zip(polygon, on_border):
        if not flag:
            continue
        if x <= 1.0:
            sides.add("left")
        if x >= camera.width_px - 1.0:
            sides.add("right")
        if y <= 1.0:
            sides.add("top")
        if y >= camera.height_px - 1.0:
            sides.add("bottom")
    return tuple(s for s in ("left", "right", "top", "bottom") if s in sides)


@dataclasses.dataclass
class Outline:
    """The outline in the level image as a chain from the front-bottom-right vertex round to
    the front-bottom-left one; ``mirrored`` when x was flipped about cx to put a side face
    on the left."""

    chain: np.ndarray
    pattern: str
    bottom_cut: bool
    mirrored: bool

    @classmethod
    def build(cls, level, on_border, camera, bottom_cut):
        """Classify the outline's edges; mirror when the side face is on the right, which is
        when the whole box lies left of the optical axis (its lowest right vertex has
        x < cx). ``bottom_cut``: the blob touches the image's lower border."""
        shape = cls._walk(level, on_border, camera, False, bottom_cut)
        if shape.chain[0][0] < camera.cx:
            flipped = level.copy()
            flipped[:, 0] = 2.0 * camera.cx - flipped[:, 0]
            shape = cls._walk(flipped, on_border, camera, True, bottom_cut)
        return shape

    @classmethod
    def _walk(cls, pts, on_border, camera, mirrored, bottom_cut):
        n = len(pts)
        # screen-counter-clockwise order (up the right side, across the top, down the left)
        area2 = np.sum(pts[:, 0] * np.roll(pts[:, 1], -1) - np.roll(pts[:, 0], -1) * pts[:, 1])
        order = np.arange(n) if area2 < 0 else np.arange(n)[::-1]
        pts, border = pts[order], on_border[order]
        # the bottom edge: the lowest vertex and its lower neighbour
        low = int(np.argmax(pts[:, 1]))
        prev, nxt = (low - 1) % n, (low + 1) % n
        other = prev if pts[prev, 1] > pts[nxt, 1] else nxt
        right, left = (low, other) if pts[low, 0] > pts[other, 0] else (other, low)
        bottom_cut = bool(border[left] and border[right] and bottom_cut)
        # in this order the bottom edge runs left -> right, so the walk from the right
        # vertex ends at the left one and the bottom edge closes it
        chain = np.roll(pts, -right, axis=0)
        cborder = np.roll(border, -right)
        vanishing = np.array([camera.cx, camera.cy])
        classes = [edge_class(chain[i], chain[i + 1], cborder[i] and cborder[i + 1], vanishing)
                   for i in range(len(chain) - 1)]
        # merge runs of one class into one edge (approxPolyDP may leave collinear vertices)
        keep = [0]
        merged = []
        for i, c in enumerate(classes):
            if merged and merged[-1] == c:
                keep[-1] = i + 1
            else:
                merged.append(c)
                keep.append(i + 1)
        return cls(chain[keep], "".join(merged), bottom_cut, mirrored)


def edge_class(a, b, on_border, vanishing):
    """H, V or R (towards the vanishing point) by the smallest angle; X along the border."""
    if on_border:
        return BORDER
    d = b - a
    length = math.hypot(*d)
    if length < 1e-9:
        return HORIZONTAL
    to_v = vanishing - (a + b) / 2.0
    angles = {HORIZONTAL: abs(d[1]) / length, VERTICAL: abs(d[0]) / length,
              RECEDING: abs(d[0] * to_v[1] - d[1] * to_v[0]) / (length * max(math.hypot(*to_v),
                                                                            1e-9))}
    return min(angles, key=angles.get)  # |sin| of the angle to each direction
