"""The swing redirect's judgement of a landing area from map nodes, and the redirected foot's
path over the obstacle, on synthetic inputs with known answers."""

import types

import numpy as np
import pytest

from legbot.methods.cpg_params import CpgParams
from legbot.methods.cpg_redirect import judge_landing, land_offset, over_obstacle, reachable, touch_down
from legbot.perception.affordance import SAFE, UNSAFE
from legbot.robots import UnreachableError, load_robot


def _floor_with_block(height=0.02):
    """Nodes on a 1 cm grid of flat floor (safe) with a 3 x 3 cm block at the origin (its top
    nodes unsafe)."""
    g = np.arange(-0.1, 0.101, 0.01)
    xx, yy = np.meshgrid(g, g)
    nodes = np.column_stack([xx.ravel(), yy.ravel(), np.zeros(xx.size)])
    on_block = (np.abs(nodes[:, 0]) <= 0.015) & (np.abs(nodes[:, 1]) <= 0.015)
    nodes[on_block, 2] = height
    return nodes, np.where(on_block, UNSAFE, SAFE)


def test_a_block_seen_in_two_updates_moves_the_landing_point_clear_of_it():
    nodes, labels = _floor_with_block()
    params = CpgParams()
    unsafe, choice, height = judge_landing(nodes, labels, np.zeros(3), params, seen_before=False)
    assert unsafe and choice is None  # one update is not enough
    unsafe, choice, height = judge_landing(nodes, labels, np.zeros(3), params, seen_before=True)
    assert height == pytest.approx(0.02)
    gap = np.linalg.norm(nodes[labels == UNSAFE][:, :2] - choice[:2], axis=1).min()
    assert gap >= params.redirect_clearance_m and np.linalg.norm(choice[:2]) <= params.max_redirect_m


def test_the_landing_point_moves_only_where_the_paw_can_reach():
    nodes, labels = _floor_with_block()
    params = CpgParams()
    nearest = judge_landing(nodes, labels, np.zeros(3), params, seen_before=True)[1]
    only_behind = judge_landing(nodes, labels, np.zeros(3), params, seen_before=True,
                                reachable=lambda xy: xy[:, 0] < -0.01)[1]
    assert nearest[0] >= -0.01  # the nearest clear node is not behind the block...
    assert only_behind[0] < -0.01  # ...so with only the nodes behind it reachable, another is chosen
    assert judge_landing(nodes, labels, np.zeros(3), params, seen_before=True,
                         reachable=lambda xy: np.zeros(len(xy), dtype=bool))[1] is None


def test_a_flat_floor_keeps_the_landing_point():
    nodes, labels = _floor_with_block(height=0.0)
    labels[:] = SAFE
    assert judge_landing(nodes, labels, np.zeros(3), CpgParams(), seen_before=True)[1:] == (None, 0.0)


def test_the_redirected_foot_stays_up_until_over_its_new_landing_point():
    leg = types.SimpleNamespace(redirect_lift=0.5, over_dz=0.05)
    blend, dz = over_obstacle(leg, 0.5, 0.03)
    assert (blend, dz) == (0.0, 0.03)  # continuous at the redirect
    blend, dz = over_obstacle(leg, 0.5 + 0.5 * 0.5, 0.01)  # half-way through the rest of the lift
    assert 0 < blend < 1 and dz == pytest.approx(0.05)
    blend, dz = over_obstacle(leg, 0.5 + 0.5 * 0.8, 0.005)  # over the new point, still up
    assert blend == pytest.approx(1.0) and dz == pytest.approx(0.05)
    assert over_obstacle(leg, 1.0, 0.0) == (1.0, 0.0)  # landed


def test_a_redirected_paw_measured_down_early_lands_where_it_is():
    leg = types.SimpleNamespace(redirect_lift=0.5, airborne=False, touch_dz=None, dx=0.01, dy=0.0, dz=0.03,
                                land_dx=0.08, land_dy=-0.04, swing_from_dx=0.0, swing_from_dy=0.0)
    touch_down(leg, 0.8, 0.5, down=True, sway_fraction=0.4)
    assert leg.touch_dz is None and leg.land_dx == 0.08  # never seen up in this lift: still on its way
    touch_down(leg, 0.6, 0.5, down=False, sway_fraction=0.4)
    touch_down(leg, 0.6, 0.5, down=True, sway_fraction=0.4)
    assert leg.touch_dz is None  # not yet risen over the obstacle: against its edge, not down
    leg.dx, leg.dy, leg.dz = 0.03, -0.01, 0.025
    touch_down(leg, 0.7, 0.55, down=True, sway_fraction=0.4)
    assert (leg.land_dx, leg.land_dy, leg.swing_from_dx, leg.swing_from_dy) == (0.03, -0.01, 0.03, -0.01)
    assert leg.dz == pytest.approx(0.025)  # it holds its lift through the rest of the flight...
    touch_down(leg, 1.0, 0.8, down=False, sway_fraction=0.4)  # ...a later bounce changes nothing...
    assert leg.land_dx == 0.03 and leg.dz == pytest.approx(0.025 * 0.5)  # ...and it fades in the closing sway
    touch_down(leg, 1.0, 1.0, down=True, sway_fraction=0.4)
    assert leg.dz == 0.0


def test_a_landing_point_counts_as_reachable_exactly_when_the_legs_ik_reaches_it():
    leg = load_robot("aquro").leg("LF")
    pose = types.SimpleNamespace(values={"position": [1.0, -0.5, 0.27], "yaw": 0.6})
    shift = np.array([0.03, -0.05])
    yaw = pose.values["yaw"]
    g = np.linspace(-0.3, 0.3, 31)  # base-frame offsets around the neutral foot, most out of reach
    base = np.array(leg.neutral_foot_xyz[:2]) + np.array([(x, y) for x in g for y in g])
    world = np.column_stack([1.0 + np.cos(yaw) * base[:, 0] - np.sin(yaw) * base[:, 1],
                             -0.5 + np.sin(yaw) * base[:, 0] + np.cos(yaw) * base[:, 1]])
    got = reachable(leg, pose, world, shift)

    def ik_ok(xy):
        land = land_offset(leg, pose, xy, shift)
        try:
            for s in (shift, (0.0, 0.0)):
                leg.ik(np.array(leg.neutral_foot_xyz) + [land[0] + s[0], land[1] + s[1], 0.0])
        except UnreachableError:
            return False
        return True

    assert 0 < got.sum() < len(got)  # both kinds of point
    assert list(got) == [ik_ok(xy) for xy in world]
    assert land_offset(leg, pose, world[0], shift) == pytest.approx(base[0] - leg.neutral_foot_xyz[:2] - shift)
