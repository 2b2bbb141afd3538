"""Plays the titan8 crawl's unit cycles over time (legbot.locomotion.crawl plans them): a queue
of PlannedCycles, the phase being executed at a time t, its foot targets in the body frame and
their joint angles, and a status a controller logs (paper sec. 4, 6)."""

import dataclasses

import numpy as np

from legbot.locomotion.crawl import (CRAWL_ORDER, CrawlGeometry, CrawlState, CrawlTiming,
                                     body_frame_feet, check_phases, phase_pose, plan_cycle)


@dataclasses.dataclass(frozen=True)
class CrawlStatus:
    """What the executor is doing at the last update, for a controller to log.

    ``cycle``: unit cycles started since the executor was created (1-based; 0 before the first);
    ``action``/``step``/``action_cycle``/``action_cycles``: of the cycle being executed (None
    when idle); ``phase``: "swing", "transfer" or "idle"; ``swing_leg``: the leg in the air or
    None; ``legs``: leg -> "swing" or "support"; ``body_plan_xyz``: the commanded (swayed) body
    origin in the plan frame (m); ``ground_m``: leg -> height of the foothold surface (m).
    """

    cycle: int
    action: str | None
    step: str | None
    action_cycle: int | None
    action_cycles: int | None
    phase: str
    swing_leg: str | None
    legs: dict
    body_plan_xyz: tuple
    ground_m: dict

    def as_dict(self):
        """A JSON-friendly dict of the status."""
        return dataclasses.asdict(self)


class CrawlExecutor:
    """Plays queued unit cycles on a quadruped card as foot targets and joint angles over time.

    ``card``: a RobotCard with legs LF, RF, LH, RH and a base box. Call ``enqueue`` with
    PlannedCycles (legbot.locomotion.actions builds them), then ``update(t)`` or
    ``joint_targets(t)`` at every control step; ``status()`` says what it is doing. Each queued
    cycle is checked for reach when enqueued (UnreachableError, nothing queued); a target out of
    reach at run time also raises UnreachableError rather than being clamped.
    """

    def __init__(self, card, timing=None, sway_margin_m=0.05, start_t=0.0):
        self.card = card
        self.timing = timing or CrawlTiming()
        self.geometry = CrawlGeometry.from_card(card, sway_margin_m)
        self.legs = {leg: card.leg(leg) for leg in CRAWL_ORDER}
        self._queue = []  # (PlannedCycle, phases)
        self._current = None  # (PlannedCycle, phases, start time of the cycle)
        self._state = CrawlState.standing(self.geometry)
        self._tail = self._state
        self._t = start_t
        self._cycles_started = 0
        self._body = self._state.body_xyz()
        self._feet = {leg: np.array(xyz) for leg, xyz in self._state.feet.items()}
        self._phase = None
        self._cycle_end_t = start_t  # when the last cycle ended (or the last idle update)

    @property
    def planning_state(self):
        """The CrawlState after every queued cycle: where the next enqueued cycle starts."""
        return self._tail

    @property
    def state(self):
        """The CrawlState at the start of the cycle being executed (or now, when idle)."""
        return self._state

    @property
    def idle(self):
        """True when no cycle is being executed or queued."""
        return self._current is None and not self._queue

    @property
    def queued(self):
        """Number of cycles queued or being executed."""
        return len(self._queue) + (self._current is not None)

    def plan(self, cycles, state=None):
        """Phases of ``cycles`` from ``state`` (default: the planning state), reach-checked.

        Returns a list of (PlannedCycle, phases). Raises UnreachableError naming the cycle.
        """
        state = state or self._tail
        planned = []
        for cycle in cycles:
            phases = plan_cycle(state, cycle.vector, self.geometry, self.timing)
            check_phases(phases, self.legs, self.timing,
                         where=f"{cycle.action} cycle {cycle.index + 1}/{cycle.count} ({cycle.step}): ")
            planned.append((cycle, phases))
            state = phases[-1].end
        return planned

    def enqueue(self, cycles):
        """Append PlannedCycles to the queue after checking that every foot target is reachable."""
        planned = self.plan(list(cycles))
        self._queue.extend(planned)
        if planned:
            self._tail = planned[-1][1][-1].end

    def clear(self):
        """Drop the queued cycles that have not started; the current cycle finishes."""
        self._queue = []
        self._tail = self._current[1][-1].end if self._current else self._state

    def update(self, t):
        """Advance to time ``t`` (s) and return leg -> foot target xyz (m, body frame)."""
        if t < self._t:
            raise ValueError(f"time went backwards: {t} s after {self._t} s")
        self._t = t
        self._phase = None
        while True:
            if self._current is None:
                if not self._queue:
                    break
                cycle, phases = self._queue.pop(0)
                self._current = (cycle, phases, self._cycle_end_t)
                self._cycles_started += 1
            cycle, phases, started = self._current
            elapsed = t - started
            for phase in phases:
                if elapsed < phase.duration_s:
                    self._phase = phase
                    self._body, self._feet = phase_pose(phase, elapsed / phase.duration_s, self.timing)
                    return self._targets()
                elapsed -= phase.duration_s
            self._state = phases[-1].end
            self._cycle_end_t = started + sum(p.duration_s for p in phases)
            self._current = None
            self._body = self._state.body_xyz()
            self._feet = {leg: np.array(xyz) for leg, xyz in self._state.feet.items()}
        self._cycle_end_t = t  # idle: a cycle enqueued later starts at its first update
        return self._targets()

    def _targets(self):
        return body_frame_feet(self._body, self._feet)

    def joint_targets(self, t):
        """Joint name -> angle (rad) at time ``t`` (s): the IK of ``update(t)``'s foot targets."""
        targets = {}
        for leg, xyz in self.update(t).items():
            targets.update(zip(self.legs[leg].joints, self.legs[leg].ik(xyz)))
        return targets

    def status(self):
        """The CrawlStatus at the last update."""
        phase = self._phase
        swing = phase.leg if phase is not None and phase.kind == "swing" else None
        cycle = self._current[0] if self._current is not None else None
        ground = phase.start.ground if phase is not None else self._state.ground
        return CrawlStatus(
            cycle=self._cycles_started, action=cycle.action if cycle else None, step=cycle.step if cycle else None,
            action_cycle=cycle.index + 1 if cycle else None, action_cycles=cycle.count if cycle else None,
            phase=phase.kind if phase is not None else "idle", swing_leg=swing,
            legs={leg: "swing" if leg == swing else "support" for leg in CRAWL_ORDER},
            body_plan_xyz=tuple(round(float(v), 5) for v in self._body),
            ground_m={leg: round(float(v), 5) for leg, v in ground.items()})
