"""The titan8 actions fitted to a robot's legs: unchanged on the legbot titan8 robot, shrunk to
a reachable default step on a smaller quadruped (aquro), refused on a robot that cannot crawl."""

import dataclasses

import pytest

from legbot.locomotion.action_fit import fitted_params
from legbot.locomotion.actions import C1, ActionParams
from legbot.locomotion.crawl import check_phases, plan_cycle
from legbot.locomotion.crawl_executor import CrawlExecutor
from legbot.robots import UnreachableError, load_robot


def _reachable(executor, vector):
    check_phases(plan_cycle(executor.planning_state, vector, executor.geometry, executor.timing), executor.legs,
                 executor.timing)


def test_the_titan8_robot_keeps_the_papers_c1():
    executor = CrawlExecutor(load_robot("titan8"))
    assert fitted_params(executor, ActionParams()) == ActionParams()


def test_aquro_gets_the_longest_reachable_fraction_of_c1_with_every_length_scaled():
    executor = CrawlExecutor(load_robot("aquro"))
    with pytest.raises(UnreachableError):
        _reachable(executor, C1)  # the paper's 200 mm step is beyond aquro's legs
    params = fitted_params(executor, ActionParams())
    scale = params.default.dx_m / C1.dx_m
    assert 0.2 <= scale < 1.0
    _reachable(executor, params.default)
    assert params.default.up_m == pytest.approx(tuple(u * scale for u in C1.up_m))
    assert params.max_stride_m == pytest.approx(ActionParams().max_stride_m * scale)
    assert params.edge_margin_m == pytest.approx(ActionParams().edge_margin_m * scale)
    longer = dataclasses.replace(params.default, dx_m=params.default.dx_m / scale * (scale + 0.05))
    with pytest.raises(UnreachableError):
        _reachable(executor, longer)  # the next step up is out of reach: the fit is the longest


def test_aquro_crabs_each_way_within_its_hip_abduction():
    executor = CrawlExecutor(load_robot("aquro"))
    params = fitted_params(executor, ActionParams())
    assert 0.0 < params.max_crab_m <= ActionParams().max_crab_m
    for dy in (params.max_crab_m, -params.max_crab_m):
        _reachable(executor, dataclasses.replace(params.default, dx_m=0.0, dy_m=dy))


def test_a_step_no_fraction_of_c1_reaches_is_refused_with_the_limit():
    executor = CrawlExecutor(load_robot("aquro"))
    huge = dataclasses.replace(ActionParams(), default=dataclasses.replace(C1, dx_m=20.0))
    with pytest.raises(UnreachableError, match="default crawl step"):
        fitted_params(executor, huge)
