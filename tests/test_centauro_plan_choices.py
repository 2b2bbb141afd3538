"""The centauro planner's choices on boxes of many sizes stay those of the point-by-point IK
replay it had before it was vectorised (primitive sequence, pelvis height, support shortening,
the first swing and Reshape; recorded with that planner), its rejection reasons stay the same,
and the vectorised IK pieces it uses agree with their point-by-point definitions."""

import dataclasses
import hashlib
import json
import math

import numpy as np
import pytest

from legbot.errors import UserError
from legbot.legs.wheeled import JUMP_RAD, branches, track_paths
from legbot.locomotion.wheeled_motion import Stance, polylines, support_margin, support_margins, swing_margin, \
    swing_points
from legbot.methods import centauro_plan as cp
from legbot.methods.centauro_geometry import Polyline
from legbot.methods.centauro_replay import _lift_margins, _lines, _moves, failures
from legbot.perception.segmentation import Box
from legbot.robots import load_robot

PARAMS = cp.PlannerParams()
OVER = "V R O R O V R O R O V"  # Drive, Reshape, StepOver, ...
ON_DOWN = "V R N R N V R D R D V R N R N V R D R D V"  # front pair on, front down, rear on, rear down
ALL_ON = "V R N R N V R N R N V R D R D V R D R D V"  # all four wheels on top, then down
ON_DOWN_BACK = "V R N R N V V R D R D V R N R N V R D R D V"  # the front pair rolls back on the top: a second drive
ALL_ON_BACK = "V R N R N V R N R N V V R D R D V R D R D V"
NAMES = {"V": "Drive", "R": "Reshape", "O": "StepOver", "N": "StepOn", "D": "StepDown", "A": "DriveAround"}


@pytest.fixture(scope="module")
def geometry():
    geometry = cp.Geometry(load_robot("centauro"))
    geometry.precompute(PARAMS)
    return geometry


# depth, width, height (m), disabled, detour possible -> primitives, pelvis height (m), shortening (m) while the
# front pair steps and while the rear pair does,
# first swing (leg, set-down target, apex z, waypoints), first Reshape (leg, target)
CASES = [
    ((0.20, 1.0, 0.15), (), True, OVER, 0.740, (0.00, 0.00),
     ("FL", (0.57, 0.35, -0.74), -0.52, ((0.124, 0.35, -0.52), (0.57, 0.35, -0.52), (0.57, 0.35, -0.74))),
     ("FR", (0.1389, -0.09))),  # scenario A
    ((0.40, 1.0, 0.15), (), True, ON_DOWN, 0.740, (0.00, 0.25),
     ("FL", (0.382, 0.35, -0.59), -0.52, ((0.164, 0.35, -0.52), (0.382, 0.35, -0.52), (0.382, 0.35, -0.59))),
     ("FR", (0.1486, -0.08))),  # scenario B
    ((1.50, 0.8, 0.15), (), True, ALL_ON, 0.760, (0.00, 0.00),
     ("FL", (0.382, 0.325, -0.61), -0.54, ((0.164, 0.325, -0.54), (0.382, 0.325, -0.54), (0.382, 0.325, -0.61))),
     ("FR", (0.149, -0.0813))),  # scenario C
    ((0.20, 1.0, 0.15), ("StepOver",), True, ON_DOWN, 0.740, (0.00, 0.25), None, None),  # A without StepOver
    ((0.15, 0.45, 0.19), (), False, OVER, 0.780, (0.00, 0.00),
     ("FL", (0.53, 0.35, -0.78), -0.52, ((0.134, 0.35, -0.52), (0.53, 0.35, -0.52), (0.53, 0.35, -0.78))),
     None),  # scenario D when no detour exists
    ((0.11, 1.0, 0.15), (), True, OVER, 0.760, (0.10, 0.00), None, ("FR", (0.1396, -0.09))),  # the course's partial B
    ((0.12, 1.3, 0.10), (), True, OVER, 0.760, (0.00, 0.00),
     ("FL", (0.555, 0.35, -0.76), -0.59, ((0.189, 0.35, -0.59), (0.555, 0.35, -0.59), (0.555, 0.35, -0.76))),
     None),
    ((1.60, 1.0, 0.12), (), True, ALL_ON, 0.719, (0.00, 0.00),
     ("FL", (0.402, 0.35, -0.599), -0.529, ((0.184, 0.35, -0.529), (0.402, 0.35, -0.529), (0.402, 0.35, -0.599))),
     ("FR", (0.1469, -0.09))),
    ((0.50, 1.2, 0.14), (), True, ON_DOWN, 0.719, (0.00, 0.20), None, None),
    ((0.10, 1.0, 0.13), (), True, OVER, 0.719, (0.20, 0.45), None, None),
    ((0.05, 2.0, 0.12), (), False, OVER, 0.719, (0.00, 0.30), None, None),  # thin bars: the rear pair's lifts need
    ((0.08, 2.0, 0.10), (), False, OVER, 0.719, (0.10, 0.40), None, None),  # the front wheels rolled back far
    ((0.25, 1.0, 0.19), (), True, ON_DOWN, 0.780, (0.00, 0.30), None, None),
    ((0.25, 1.0, 0.21), (), True, ON_DOWN_BACK, 0.800, (0.10, 0.35), None, None),  # high: pelvis up, roll back on top
    ((1.10, 1.2, 0.21), (), True, ALL_ON_BACK, 0.800, (0.00, 0.25), None, None),
    ((0.08, 1.2, 0.25), (), True, OVER, 0.820, (0.00, 0.00), None, None),  # a thin high bar: the pelvis up
    ((0.75, 1.0, 0.15), (), True, ALL_ON, 0.780, (0.00, 0.30), None, None),  # middle depth: rear pair steps on nearer
    ((0.45, 1.2, 0.25), (), True, "A", None, None, None, None),  # no stepping plan: drive around
]


@pytest.mark.parametrize("size, disabled, around, primitives, height, shortening, swing, reshape", CASES)
def test_planner_choices_on_boxes_of_many_sizes(geometry, size, disabled, around, primitives, height, shortening,
                                                 swing, reshape):
    box = Box(*size, (2.0, 0.0), 0.0, size[2], 200)
    plan = cp.plan_crossing(box, geometry, PARAMS, disabled, lambda: around)
    assert plan.primitives == [NAMES[p] for p in primitives.split()]
    if height is not None:
        front, rear = shortening
        shortened = (f"{front:.2f} m" if front == rear else
                     f"{front:.2f} m while the front pair steps, {rear:.2f} m while the rear pair does")
        assert plan.reason.endswith(f"pelvis {height:.3f} m up, support polygon shortened by {shortened}")
    if swing is not None:
        step = next(a for a in plan.actions if a.kind == "step")
        leg, target, apex, path = swing
        assert step.leg == leg and step.apex_z == pytest.approx(apex, abs=1e-6)
        assert np.allclose(step.target, target, atol=1e-6) and np.allclose(step.path, path, atol=1e-6)
    if reshape is not None:
        first = next(a for a in plan.actions if a.kind == "reshape")
        assert first.leg == reshape[0] and np.allclose(first.target, reshape[1], atol=1e-4)


def _flat(value):
    """The leaves of an action dict (keys sorted), numbers rounded to 1e-6 m."""
    if isinstance(value, dict):
        for key in sorted(value):
            yield key
            yield from _flat(value[key])
    elif isinstance(value, (list, tuple)):
        for item in value:
            yield from _flat(item)
    else:
        yield round(float(value), 6) if isinstance(value, float) else value


@pytest.mark.parametrize("size, n_actions, digest", [
    ((0.20, 1.0, 0.15), 22, "8706768d518c0366"),  # A and C as main planned them before the planner's speed-ups
    ((0.40, 1.0, 0.15), 39, "a5652bf6233763be"),  # B since each pair's lifts find their own tuck
    ((1.50, 0.8, 0.15), 35, "82b08a9ebab15495"),
])
def test_whole_plans_of_the_shipped_boxes_stay_the_same(geometry, size, n_actions, digest):
    plan = cp.plan_crossing(Box(*size, (2.0, 0.0), 0.0, size[2], 200), geometry, PARAMS, (), lambda: True)
    rows = [list(_flat(dataclasses.asdict(action))) for action in plan.actions]
    assert (len(rows), hashlib.sha1(json.dumps(rows).encode()).hexdigest()[:16]) == (n_actions, digest)


def test_a_box_no_swing_clears_fails_with_the_reasons(geometry):
    box = Box(0.45, 1.2, 0.25, (2.0, 0.0), 0.0, 0.25, 200)
    with pytest.raises(UserError, match=r"StepOver: no swing of the legs clears it at pelvis heights \[0.719, "
                                        r"0.74, 0.76, 0.78, 0.8, 0.82, 0.85\] m; StepOn/StepDown: no swing"):
        cp.plan_crossing(box, geometry, PARAMS, (), lambda: False)


def test_rejection_reasons_name_the_first_failing_action(geometry):
    geometry.forget()
    box = Box(0.4, 1.0, 0.15, (2.0, 0.0), 0.0, 0.15, 200)
    plan = cp.step_on(box, geometry, PARAMS, 0.74, 0.0, 0.0)  # B without shortening the support polygon
    assert cp.unexecutable(plan, geometry, PARAMS) == ("lifting HR leaves the centre of mass -0.006 m (during "
                                                       "the swing -0.006 m) inside the support triangle")
    assert cp.first_failure(plan, geometry, PARAMS) is not None
    far = cp.Plan([], [cp.Action("stance", feet={"FL": (1.2, 0.35)})], "", 0.4)
    assert cp.unexecutable(far, geometry, PARAMS) == "leg FL cannot follow [0.35, 0.35, -0.719] -> [1.2, 0.35, -0.719]"


def test_no_drive_rolls_a_wheel_into_the_box_or_off_its_top(geometry):
    # a pallet shallower than the wheelbase: the front pair's drive to the far edge brought the
    # rear wheels (rolled forward for the front lifts) into the near face
    pallet = Box(0.672, 2.1, 0.125, (2.0, 0.0), 0.0, 0.125, 200)
    plan = cp.plan_crossing(pallet, geometry, PARAMS, (), lambda: False)
    assert [p for p in plan.primitives if p.startswith("Step")] == ["StepOn"] * 2 + ["StepDown"] * 2 + \
        ["StepOn"] * 2 + ["StepDown"] * 2
    assert cp.unexecutable(plan, geometry, PARAMS) is None
    into = cp.Plan([], [cp.Action("drive", legs=("FL", "FR"), u=-0.6)], "", 0.4)  # the front wheels stop short
    assert cp.unexecutable(into, geometry, PARAMS) is None
    into.actions.append(cp.Action("drive", legs=("FL", "FR"), u=0.5))
    assert cp.unexecutable(into, geometry, PARAMS).startswith("the drive to u 0.500 m rolls wheel FL into the box")
    top = next(a for a in plan.actions if a.kind == "step" and a.primitive == "StepOn")
    off = cp.Plan([], [cp.Action("drive", legs=("FL", "FR"), u=-0.6), top, cp.Action("drive", legs=("FL", "FR"),
                                                                                     u=0.6)], "", 0.672)
    assert any("rolls wheel FL off the top" in f.reason for f in failures(off, geometry, PARAMS))


def test_lift_margins_at_once_equal_the_stance_margins_one_by_one(geometry):
    geometry.forget()
    box = Box(0.4, 1.0, 0.15, (2.0, 0.0), 0.0, 0.15, 200)
    _, lifts, _ = _moves(cp.step_on(box, geometry, PARAMS, 0.74, 0.1, 0.1), geometry)  # B: eight lifts
    margins, swings = _lift_margins(geometry.stance, lifts)
    stance = geometry.stance
    for (_, action, feet), margin, swing in zip(lifts, margins, swings, strict=True):
        stance.feet, stance.grounded = feet, set(feet)
        assert margin == stance.margin(set(feet) - {action.leg})
        assert swing == swing_margin(stance, action.leg, [feet[action.leg], *action.path])
    assert len(lifts) == 8 and min(margins) < PARAMS.min_support_margin_m < max(margins)


def _point_by_point(leg, points, near):
    """How far WheeledLeg.ik(near=previous) follows ``points`` on one branch, and the angles."""
    path, q = [], near
    for point in points:
        try:
            new = leg.ik(point, heading=None, near=q)
        except ValueError:
            break
        if q is not None and max(abs(a - b) for a, b in zip(new[:4], q[:4])) > JUMP_RAD:
            break
        path.append(new)
        q = new
    return path


def test_vectorised_track_follows_the_branch_the_ik_follows_point_by_point():
    card = load_robot("centauro")
    rng = np.random.default_rng(7)
    paths = []
    for leg in card.legs:
        home = np.array([*leg.neutral_foot_xyz[:2], -card.standing_height_m])
        for k in range(60):  # lines through the workspace and past its borders (flips, limits, out of reach)
            a, b = home + rng.uniform([-0.4, -0.4, -0.1], [0.4, 0.4, 0.35], (2, 3))
            n = int(rng.integers(2, 50))
            near = None if k % 6 == 0 else leg.ik(home, heading=None)
            paths.append((leg, a + (b - a) * np.arange(n)[:, None] / (n - 1), near))
    tracks = track_paths(paths)
    stopped = changed = 0
    for k, (leg, points, near) in enumerate(paths):
        expected = _point_by_point(leg, points, near)
        assert tracks.reached[k] == len(expected)
        if expected:
            assert np.allclose(tracks.path(k), np.array(expected), rtol=0, atol=1e-12)  # numpy's arccos: last bit
            changed += len({(round(q[0], 1), q[2] > 0) for q in expected}) > 1
        stopped += len(expected) < len(points)
    assert stopped > 20 and changed > 0  # the lines did leave the workspace and change branch
    geometry = cp.Geometry(card)  # the planner's rounds (cut at the first unreachable point): the same
    followed = geometry.follow([(leg.name, points, near) for leg, points, near in paths if near is not None])
    kept = [k for k, (_, _, near) in enumerate(paths) if near is not None]
    for k, (angles, whole) in zip(kept, followed):
        assert np.array_equal(angles, tracks.path(k)[:, :4]) and whole == tracks.followed(k)
    corners = [(leg, (tuple(points[0]), tuple(points[len(points) // 2]), tuple(points[-1])), None)
               for leg, points, _ in paths]  # as Polylines from the IK's first choice: whether followed to the end
    drawn = geometry.follow([(leg.name, Polyline(c), near) for leg, c, near in corners])
    lines = track_paths([(leg, points, near) for (leg, _, near), points in zip(corners, polylines(
        [c for _, c, _ in corners], 0.02))])
    assert [whole for _, whole in drawn] == [lines.followed(k) for k in range(len(corners))]
    assert 0 < sum(whole for _, whole in drawn) < len(drawn)


def test_polylines_margins_and_swing_margin_match_their_point_by_point_forms():
    rng = np.random.default_rng(3)
    polys = [[tuple(rng.uniform(-1, 1, 3)) for _ in range(int(rng.integers(1, 5)))] for _ in range(30)]
    polys.append([(0.1, 0.35, -0.7), (0.1, 0.35, -0.48)])  # a length that is a whole number of steps
    for got, poly in zip(polylines(polys, 0.02), polys):
        assert np.array_equal(got, swing_points(poly, 0.02))
    lines = np.round(rng.uniform(-0.5, 0.5, (40, 3, 3)), 2)  # the array form: 40 polylines of 3 corners
    for got, poly in zip(polylines(lines, 0.01), lines):
        assert np.array_equal(got, swing_points(poly, 0.01))
    pairs = [(tuple(rng.uniform(-1, 1, 3)), tuple(rng.uniform(-1, 1, 3))) for _ in range(20)] + [
        ((0.1, 0.35, -0.7), (0.1, 0.35, -0.65)), ((0.2, 0.1, -0.7), (0.2, 0.1, -0.7))]  # whole steps; no move
    for got, (a, b) in zip(_lines(pairs), pairs):  # the replay's lines: a + (b - a) k / n, k = 0 ... n
        delta = np.subtract(b, a)
        n = max(1, math.ceil(np.linalg.norm(delta) / 0.01))
        assert np.array_equal(got, np.asarray(a) + delta * np.arange(n + 1)[:, None] / n)
    triangle, coms = [(0.3, 0.3), (-0.3, 0.3), (0.0, -0.4)], rng.uniform(-0.5, 0.5, (50, 2))
    assert np.array_equal(support_margins(triangle, coms), [support_margin(triangle, c) for c in coms])
    stance = Stance(load_robot("centauro"))
    path = [stance.feet["FL"].copy(), (0.5, 0.35, -0.5), (0.6, 0.35, -0.7)]
    margins = []
    for point in swing_points(path, 0.05):
        stance.feet["FL"] = np.asarray(point)
        margins.append(stance.margin(stance.grounded - {"FL"}))
    stance.feet["FL"] = np.asarray(path[0])
    assert swing_margin(stance, "FL", path) == min(margins) and not math.isnan(min(margins))


def test_reach_scans_equal_the_full_grid_scan_and_a_boxs_own_are_forgotten():
    geometry = cp.Geometry(load_robot("centauro"))
    geometry.precompute(PARAMS)
    xs = np.arange(-1.0, 1.0, 0.005)
    for leg in geometry.card.legs:  # the scan skips only x where no IK branch exists: it finds what the full grid does
        for y in (-0.45, -0.2, 0.0, 0.17, 0.325, 0.5):
            for z in (-0.95, -0.85, -0.74, -0.6, -0.4):
                points = np.column_stack([xs, np.full(len(xs), y), np.full(len(xs), z)])
                reached = xs[branches([leg], np.zeros(len(xs), int), points)[1].any(axis=0)]
                expected = (float(reached.min()), float(reached.max())) if len(reached) else (math.nan, math.nan)
                geometry.forget()
                got = geometry.reach_x(leg.name, y, z)
                assert got == expected or math.isnan(got[0]) and math.isnan(expected[0])
    scanned = len(geometry._reach)
    geometry.forget()  # the robot's own scans stay, a box's wheel y is scanned again in the next plan
    assert len(geometry._reach) == 2 * len(PARAMS.body_heights_m) < scanned
