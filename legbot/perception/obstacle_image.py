"""Obstacle size from one camera image (titan8 paper, section 3: eqs 1-14, Figs. 2-9).

Pipeline (Fig. 5): RGB -> grey -> binary -> largest blob -> convex polygon (cv2.approxPolyDP)
-> which faces are visible -> corners P1..P6 -> width W, height H (eqs 1-4) and depth Zo (eq 6,
the rear face found through the vanishing point V).

Assumptions (the paper's): the obstacle is a rectangular box on flat ground with its front face
square to the camera's optical axis, and it renders darker in grey than the ground and the sky.
All image coordinates are continuous pixels (x right, y down, origin at the top-left corner of
the image; see legbot/perception/pinhole.py). A pitched camera's corners are first moved into
the level camera's image (rotation homography), where the paper's equations hold; the corners
reported are in the original image.

Readings of the paper's formulas (the OCR keeps them, but labels need the figures):
- Eqs 1-4 are used as printed: W = (Wc/X) w, Wc = 2 L tan(alpha/2); H = (2 Hc/Y) h,
  Hc = L tan(beta/2). They are the pinhole model with fx = (X/2)/tan(alpha/2).
- Eq 5, L1 = Ic / tan(beta/2), is the ground distance seen at the bottom image row. Without an
  ultrasonic range, L is taken from the row y_b of the obstacle's bottom edge by the same
  side-view geometry: L = L1 (Y/2) / (y_b - Y/2) (= L1 + L2 of Table 3).
- Eq 6, Zo = (sqrt(S1/S0) - 1) L, with S1, S0 the image areas of the front and rear faces.
- One surface (Fig. 6, eqs 7-8): P1 top-left, P2 bottom-right; w = x2 - x1, h = y2 - y1.
- Two surfaces, front + top (Fig. 7, eqs 9-10): P1 front-bottom-left, P3 front-bottom-right,
  P4 front-top-left, P5 front-top-right, P2 rear-top-left, P6 rear-top-right; w = x3 - x1,
  h = y1 - y4; V = line P2P4 x line P5P6; rear width x6 - x2; rear height from P2 down to
  line V-P1 (the hidden bottom edge of the side).
- Three surfaces (Fig. 8, eqs 11-12), side face on the left: P1 front-bottom-left,
  P6 front-bottom-right, P4 front-top-right, P5 rear-top-right, P2 rear-top-left,
  P3 rear-bottom-left; w = x4 - x1, h = y1 - y4; rear width |P2P5|, rear height |P2P3|.
- "Three surfaces with lacking parts" (Fig. 9, eqs 13-14): the only labelling that fits the
  text (V = P1P3 x P2P6, a horizontal through P2 parallel to P4P6 meeting V-P4) is a box
  taller than the camera, front + side visible and the top hidden: P1 front-bottom-left,
  P5 front-bottom-right, P4 front-top-right, P6 front-top-left, P2 rear-top-left,
  P3 rear-bottom-left; w = x4 - x1, h = y1 - y6; rear height |P2P3|, rear width from P2 to
  line V-P4. It is reported as n_surfaces = 2, surfaces ("front", "side").
A side face on the right is handled by mirroring the image about x = cx.

Beyond the paper (documented choices): the obstacle's bottom edge cut by the image's lower
border (the obstacle nearer than L1) gives H from the top edge's row and the camera height,
H = Ic - (2 Hc / Y)(y_t - Y/2) (eqs 3-4 applied to the offset from the image centre, Fig. 3),
and Zo from the widths of the two faces, S1/S0 = (w/w0)^2 (the rear face is the front face
scaled about V). A blob touching the left, right or top border gives None for what it cuts.

A blob touching both the left and the right border (an obstacle wider than the view, e.g. a
bar across the whole leg track) is measured from the rows of its horizontal edges instead
(legbot/perception/spanning.py, which documents the geometry): spans_view True, width_m None
(the caller treats it as spanning the path), L from the bottom edge's rays on the ground plane
(the eq-5 geometry), H from the grey step between the front and the top face on the front
plane (eqs 3-4 per ray), Zo from the blob's top row on the top face's plane (instead of eq 6);
n_surfaces 2 (front + top) when the step is found, else 1 (H from the blob's top row).
"""

import dataclasses
import math

import cv2
import numpy as np

from legbot.perception.image_outline import (BORDER, HORIZONTAL, RECEDING, VERTICAL, Outline,
                                             cut_sides, outline_polygon)
from legbot.perception.pinhole import CameraModel
from legbot.perception.spanning import measure_spanning

# outline patterns walked from the front-bottom-right corner up and round to the
# front-bottom-left one (the bottom edge excluded) -> visible faces; side on the left
_PATTERNS = {
    "VHV": ("front",),
    "VRHRV": ("front", "top"),
    "VRHVR": ("front", "top", "side"),
    "VHRVR": ("front", "side"),
}


@dataclasses.dataclass(frozen=True)
class ObstacleMeasurement:
    """What one image says about the obstacle in front of the camera.

    found: a blob of obstacle pixels was seen. n_surfaces: visible faces (0 when none found).
    surfaces: their names ("front", "top", "side"). width_m W, height_m H, depth_m Zo (m): None
    when not measurable (depth from the front face alone; any size without a distance; a size
    cut by the image border). distance_m: L used (m), distance_source "given" or "image".
    corners: the outline polygon's vertices [[x, y], ...] (px, this camera's image).
    labels: the paper's apexes {"P1": [x, y], ...} (px). vanishing_point: V [x, y] (px) or None.
    pattern: the outline's edge classes (H, V, R, X) from front-bottom-right round to
    front-bottom-left. cut: image borders the blob touches ("left", "right", "top", "bottom").
    threshold: the grey level used (pixels at or below it are obstacle). binary: (H, W) uint8,
    255 on obstacle pixels.
    spans_view: the blob touches both the left and the right border, so the obstacle is wider
    than the view (width_m None: treat it as spanning the path); H, Zo and L then come from the
    rows of its horizontal edges (legbot/perception/spanning.py). The next four are set for
    such blobs only (None / {} otherwise): height_min_m, depth_min_m (m): lower bounds when the
    front face / the top face runs out of the top of the image; yaw_deg: the front face's foot
    line in the ground plane (deg, positive when its right end is farther); edges:
    {"bottom" | "front_top" | "rear_top": [[x0, y0], [x1, y1]]} the edge lines used (px).
    """

    found: bool
    n_surfaces: int
    surfaces: tuple
    width_m: float | None
    height_m: float | None
    depth_m: float | None
    distance_m: float | None
    distance_source: str | None
    corners: list
    labels: dict
    vanishing_point: list | None
    pattern: str
    cut: tuple
    threshold: float
    binary: np.ndarray
    spans_view: bool = False
    height_min_m: float | None = None
    depth_min_m: float | None = None
    yaw_deg: float | None = None
    edges: dict = dataclasses.field(default_factory=dict)

    def to_values(self):
        """The measurement as a JSON-friendly dict (no binary image), for logging."""
        return {"found": self.found, "n_surfaces": self.n_surfaces,
                "surfaces": list(self.surfaces), "width_m": self.width_m,
                "height_m": self.height_m, "depth_m": self.depth_m,
                "distance_m": self.distance_m, "distance_source": self.distance_source,
                "corners": self.corners, "labels": self.labels,
                "vanishing_point": self.vanishing_point, "pattern": self.pattern,
                "cut": list(self.cut), "threshold": self.threshold,
                "spans_view": self.spans_view, "height_min_m": self.height_min_m,
                "depth_min_m": self.depth_min_m, "yaw_deg": self.yaw_deg, "edges": self.edges}


def binarise(image_rgb, threshold=None, max_threshold=170):
    """Grey (cv2.cvtColor) then binary (cv2.threshold): obstacle pixels 255, others 0.

    ``threshold`` None: Otsu's threshold, capped at ``max_threshold`` so that the simulated
    ground (light grey 0.85, about 200-217 once lit) and a white sky always stay background.
    Pixels with grey <= threshold are obstacle. Returns (binary (H, W) uint8, threshold used).
    """
    image = np.asarray(image_rgb)
    if image.ndim != 3 or image.shape[2] != 3 or image.dtype != np.uint8:
        raise ValueError(f"expected an (H, W, 3) uint8 RGB image, got {image.dtype} {image.shape}")
    grey = cv2.cvtColor(image, cv2.COLOR_RGB2GRAY)
    if threshold is None:
        threshold, binary = cv2.threshold(grey, 0, 255, cv2.THRESH_BINARY_INV | cv2.THRESH_OTSU)
        if threshold <= max_threshold:
            return binary, float(threshold)
        threshold = max_threshold
    _, binary = cv2.threshold(grey, threshold, 255, cv2.THRESH_BINARY_INV)
    return binary, float(threshold)


def measure_obstacle(image_rgb, camera: CameraModel, distance_m=None, *, threshold=None,
                     min_area_px=40, epsilon_px=1.5, vanishing="lines", depth_from="edge",
                     min_step_grey=6.0):
    """Measure the largest dark obstacle in ``image_rgb`` ((H, W, 3) uint8 RGB, this camera).

    distance_m: L (m), camera to the obstacle's front face along the level optical axis (the
    paper's ultrasonic range); None estimates it from the bottom edge's row (eq 5 geometry).
    threshold: binarisation grey level, None for Otsu (see ``binarise``). min_area_px: smaller
    blobs are ignored. epsilon_px: cv2.approxPolyDP tolerance (px). vanishing: "lines" takes
    V from the receding edges as the paper does, "camera" uses the level camera's principal
    point (exact for a box square to the camera). depth_from: "edge" (S1/S0 of eq 6 from the
    rear edge seen on the outline), "area" (S1/S0 = w h / (w0 h0) as printed); see _area_ratio.
    min_step_grey: for a blob across the whole view (spans_view), the least grey-level step
    between the front and the top face that counts as their common edge.
    """
    if image_rgb.shape[:2] != (camera.height_px, camera.width_px):
        raise ValueError(f"image {image_rgb.shape[1]}x{image_rgb.shape[0]} px does not match the"
                         f" camera's {camera.width_px}x{camera.height_px} px")
    if distance_m is not None and not distance_m > 0.0:
        raise ValueError(f"distance_m = {distance_m} m must be positive")
    if vanishing not in ("lines", "camera"):
        raise ValueError(f"vanishing = {vanishing!r}; expected 'lines' or 'camera'")
    if depth_from not in ("edge", "area"):
        raise ValueError(f"depth_from = {depth_from!r}; expected 'edge' or 'area'")
    binary, used = binarise(image_rgb, threshold)
    empty = ObstacleMeasurement(False, 0, (), None, None, None, distance_m,
                                "given" if distance_m is not None else None, [], {}, None, "",
                                (), used, binary)
    contours, _ = cv2.findContours(binary, cv2.RETR_EXTERNAL, cv2.CHAIN_APPROX_SIMPLE)
    if not contours:
        return empty
    blob = max(contours, key=cv2.contourArea)
    if cv2.contourArea(blob) < min_area_px:
        return empty
    polygon, on_border = outline_polygon(blob, camera, epsilon_px)
    level = camera.to_level(polygon)
    cut = cut_sides(polygon, on_border, camera)
    shape = Outline.build(level, on_border, camera, "bottom" in cut)
    if "left" in cut and "right" in cut:
        return _measure_spanning(image_rgb, blob, camera, distance_m, min_step_grey, polygon,
                                 shape.pattern, cut, used, binary)
    return _measure(shape, camera, distance_m, vanishing, depth_from, polygon, cut, used, binary)


def _measure_spanning(image_rgb, blob, camera, distance_m, min_step_grey, polygon, pattern,
                      cut, threshold, binary):
    """A blob across the whole view: no W; H, Zo, L from its edge rows (spanning.py)."""
    mask = np.zeros(binary.shape, np.uint8)
    cv2.drawContours(mask, [blob], -1, 255, thickness=cv2.FILLED)
    grey = cv2.cvtColor(np.asarray(image_rgb), cv2.COLOR_RGB2GRAY)
    span = measure_spanning(grey, mask > 0, camera, distance_m, min_step_grey=min_step_grey)
    return ObstacleMeasurement(
        found=True, n_surfaces=len(span.surfaces), surfaces=span.surfaces, width_m=None,
        height_m=span.height_m, depth_m=span.depth_m, distance_m=span.distance_m,
        distance_source=span.distance_source,
        corners=[[round(float(x), 2), round(float(y), 2)] for x, y in polygon], labels={},
        vanishing_point=None, pattern=pattern, cut=cut, threshold=threshold, binary=binary,
        spans_view=True, height_min_m=span.height_min_m, depth_min_m=span.depth_min_m,
        yaw_deg=span.yaw_deg, edges=span.edges)


def _measure_partial(shape, camera):
    """Outlines cut by the image border. Returns (faces, w, h, y_top, V, rear) in level-image
    px, with rear = (w0, None, "w") so that eq 6 uses S1/S0 = (w / w0)^2.

    - top cut (an X edge across the top): faces as if the X were H (or HR beside a side
      face); w from the bottom edge; no height, no depth.
    - bottom cut with a side face (the walk ends early at the lower border): the front-left
      corner is hidden, so the rear/front scale s = |PV - V| / |PF - V| along the top receding
      edge (PF on the front face, PR on the rear one) gives the front width w = w0 / s and
      eq 6 with S1/S0 = 1/s^2; V is the principal point (only one receding edge is seen).
    - no cut but an unknown pattern (a face a pixel or two wide merged away): w from the
      bottom edge, h from the far vertical edge, top / side seen when vertices lie above /
      beside the front face, Zo from the scale s along the top's right receding edge (or
      the side's bottom one).
    Anything else: (), no sizes.
    """
    c, pattern = shape.chain, shape.pattern
    v_cam = np.array([camera.cx, camera.cy])
    if not shape.bottom_cut and BORDER in pattern:
        # the top border cuts the front top edge (H) or, beside a side face, the edge runs
        # front-top-left -> rear-top-left too (HR)
        faces = _PATTERNS.get(pattern.replace(BORDER, HORIZONTAL)) or _PATTERNS.get(
            pattern.replace(BORDER, HORIZONTAL + RECEDING))
        if faces is not None:
            return faces, c[0][0] - c[-1][0], None, None, None, None
    if shape.bottom_cut and len(pattern) >= 4:
        if "VRHVR".startswith(pattern):  # front + top + side: B, P4, P5, P2, ...
            front, rear_pt, rear_left = c[1], c[2], c[3]
            faces, y_top = ("front", "top", "side"), c[1][1]
        elif "VHRVR".startswith(pattern):  # front + side: B, P4, P6, P2, ...
            front, rear_pt, rear_left = c[2], c[3], c[3]
            faces, y_top = ("front", "side"), c[2][1]
        else:
            return (), None, None, None, None, None
        s = np.linalg.norm(rear_pt - v_cam) / max(np.linalg.norm(front - v_cam), 1e-9)
        if pattern.startswith("VRH"):
            w0 = rear_pt[0] - rear_left[0]
            w = w0 / s if s > 0 else None
        else:
            w = c[1][0] - c[2][0]  # the front top edge P6P4 is seen whole
            w0 = w * s
        return faces, w, None, y_top, v_cam, (w0, None, "w")
    if not shape.bottom_cut and BORDER not in pattern and pattern.startswith(VERTICAL):
        # a face too thin for approxPolyDP: the front face from the bottom edge and the
        # far vertical edge, the other faces from the vertices outside it
        w, h, y_top = c[0][0] - c[-1][0], c[0][1] - c[1][1], c[1][1]
        faces = ("front",)
        if np.any(c[:, 1] < y_top - 2.0):
            faces += ("top",)
        if np.any(c[:, 0] < c[-1][0] - 2.0):
            faces += ("side",)
        rear = None
        if pattern[1:2] == RECEDING and len(c) > 2:  # front-top-right -> rear-top-right
            s = np.linalg.norm(c[2] - v_cam) / max(np.linalg.norm(c[1] - v_cam), 1e-9)
            rear = (w * s, None, "w")
        elif pattern.endswith(VERTICAL + RECEDING) and "side" in faces:  # rear -> front bottom
            s = np.linalg.norm(c[-2] - v_cam) / max(np.linalg.norm(c[-1] - v_cam), 1e-9)
            rear = (w * s, None, "w")
        return faces, w, h, y_top, v_cam if rear else None, rear
    return (), None, None, None, None, None


def _intersect(p1, p2, p3, p4):
    """The intersection of line p1p2 with line p3p4 (px), or None when parallel."""
    d1, d2 = p2 - p1, p4 - p3
    den = d1[0] * d2[1] - d1[1] * d2[0]
    if abs(den) < 1e-9:
        return None
    t = ((p3[0] - p1[0]) * d2[1] - (p3[1] - p1[1]) * d2[0]) / den
    return p1 + t * d1


def _area_ratio(w, h, rear, depth_from):
    """S1/S0 of eq 6 from the front face (w, h px) and rear = (w0, h0, seen) px, where
    ``seen`` names the rear dimension read directly off the outline ("w" or "h"; the other was
    constructed through V). depth_from "area": w h / (w0 h0) as the paper writes it; "edge":
    the square of the seen dimensions' ratio (the rear face is the front face scaled about V,
    so both are the same for exact corners, and the seen edge has well-placed end corners)."""
    w0, h0, seen = rear
    if depth_from == "area" and h is not None and h > 0 and w0 and h0 and w0 > 0 and h0 > 0:
        return (w * h) / (w0 * h0)
    if seen == "h" and h is not None and h > 0 and h0 and h0 > 0:
        return (h / h0) ** 2
    if w0 and w0 > 0:
        return (w / w0) ** 2
    return None


def _measure(shape, camera, distance_m, vanishing, depth_from, polygon, cut, threshold,
             binary):
    """Apply eqs 1-14 to the classified outline."""
    faces = _PATTERNS.get(shape.pattern)
    c = shape.chain
    width_ok = not {"left", "right"} & set(cut)
    labels, rear, w, h, v = {}, None, None, None, None
    y_top = None  # the front face's top row (px, level image)
    if faces == ("front",):
        p1, p2 = c[2], c[0]  # Fig. 6: top-left, bottom-right
        labels = {"P1": p1, "P2": p2}
        w, h = p2[0] - p1[0], p2[1] - p1[1]  # eqs 7-8
        y_top = p1[1]
    elif faces == ("front", "top"):
        labels = dict(zip(("P3", "P5", "P6", "P2", "P4", "P1"), c))  # Fig. 7
        p = labels
        w, h = p["P3"][0] - p["P1"][0], p["P1"][1] - p["P4"][1]  # eqs 9-10
        y_top = p["P4"][1]
        v = _intersect(p["P2"], p["P4"], p["P5"], p["P6"])  # V = P2P4 x P5P6
        if vanishing == "camera" or v is None:
            v = np.array([camera.cx, camera.cy])
        rear_w = p["P6"][0] - p["P2"][0]
        foot = _intersect(p["P2"], p["P2"] + (0.0, 1.0), v, p["P1"])  # vertical via P2 x V-P1
        rear_h = None if foot is None else foot[1] - p["P2"][1]
        rear = (rear_w, rear_h, "w")  # the rear top edge P2P6 is seen
    elif faces == ("front", "top", "side"):
        labels = dict(zip(("P6", "P4", "P5", "P2", "P3", "P1"), c))  # Fig. 8
        p = labels
        w, h = p["P4"][0] - p["P1"][0], p["P1"][1] - p["P4"][1]  # eqs 11-12
        y_top = p["P4"][1]
        v = _intersect(p["P4"], p["P5"], p["P1"], p["P3"])
        if vanishing == "camera" or v is None:
            v = np.array([camera.cx, camera.cy])
        rear = (float(np.linalg.norm(p["P5"] - p["P2"])),
                float(np.linalg.norm(p["P3"] - p["P2"])), "w")
    elif faces == ("front", "side"):
        labels = dict(zip(("P5", "P4", "P6", "P2", "P3", "P1"), c))  # Fig. 9
        p = labels
        w, h = p["P4"][0] - p["P1"][0], p["P1"][1] - p["P6"][1]  # eqs 13-14
        y_top = p["P6"][1]
        v = _intersect(p["P1"], p["P3"], p["P2"], p["P6"])  # V = P1P3 x P2P6
        if vanishing == "camera" or v is None:
            v = np.array([camera.cx, camera.cy])
        # horizontal through P2 (parallel to P4P6) x line V-P4: the hidden rear-top-right corner
        corner = _intersect(p["P2"], p["P2"] + (1.0, 0.0), v, p["P4"])
        rear = (None if corner is None else corner[0] - p["P2"][0],
                float(np.linalg.norm(p["P3"] - p["P2"])), "h")  # the rear edge P2P3 is seen
    elif faces is None:
        faces, w, h, y_top, v, rear = _measure_partial(shape, camera)

    # distance: given (ultrasonic) or from the bottom edge row (eq 5 geometry)
    source = "given" if distance_m is not None else None
    if distance_m is None and faces and not shape.bottom_cut:
        y_bottom = (c[0][1] + c[-1][1]) / 2.0
        if y_bottom > camera.cy + 0.5:
            l1 = camera.height_m / math.tan(math.radians(camera.vfov_deg) / 2.0)  # eq 5
            distance_m, source = l1 * (camera.height_px / 2.0) / (y_bottom - camera.cy), "image"

    width = height = depth = None
    if faces and distance_m is not None:
        wc = 2.0 * distance_m * math.tan(math.radians(camera.hfov_deg) / 2.0)  # eq 2
        hc = distance_m * math.tan(math.radians(camera.vfov_deg) / 2.0)  # eq 4
        if width_ok and w is not None:
            width = wc / camera.width_px * w  # eq 1
        if y_top is None:
            pass  # the front face's top is out of view
        elif shape.bottom_cut:
            # bottom out of view: H from the top edge's drop below the image centre (Fig. 3)
            height = camera.height_m - 2.0 * hc / camera.height_px * (y_top - camera.cy)
        else:
            height = 2.0 * hc / camera.height_px * h  # eq 3
        if rear is not None and width_ok and w is not None:
            ratio = _area_ratio(w, h, rear, depth_from)
            if ratio is not None:
                depth = (math.sqrt(ratio) - 1.0) * distance_m  # eq 6

    def original(pt):
        """A level-image point of the (possibly mirrored) outline -> this camera's pixels."""
        q = np.array(pt, float)
        if shape.mirrored:
            q[0] = 2.0 * camera.cx - q[0]
        return [round(float(x), 2) for x in camera.from_level(q[None])[0]]

    return ObstacleMeasurement(
        found=True, n_surfaces=len(faces), surfaces=faces,
        width_m=_f(width), height_m=_f(height), depth_m=_f(depth),
        distance_m=_f(distance_m), distance_source=source,
        corners=[[round(float(x), 2), round(float(y), 2)] for x, y in polygon],
        labels={k: original(pt) for k, pt in sorted(labels.items())},
        vanishing_point=None if v is None else original(v), pattern=shape.pattern,
        cut=cut, threshold=threshold, binary=binary)


def _f(x):
    """A float or None, for JSON."""
    return None if x is None else float(x)
