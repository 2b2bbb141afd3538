"""What a titan8 run did, from its MCAP log: action sequence, unit cycles, foot heights, contacts.

The titan8 paper (titan8-vision-ultrasonic-behaviors.txt, sec. 6) reports each experiment as an
action sequence ("A = {A1 A1 A1 A1 A1 A2 A1 A1 A1 A1}", written here run-length encoded as
"A1x5 A2 A1x4"), the unit cycles per action ("5 + 6 + 4 = 15"), foot-tip z traces (Fig. 11, 13,
16, 18) and whether a leg tip touched the obstacle during swing or support.

Where each input comes from (the titan8 controller's log contract):
- /controller/decisions: {"kind": "action", "action": "A1".."A4", "cycles": planned unit cycles,
  ...} at the start of every action (A1 once per A1 cycle); {"kind": "finished"} at the end.
- /controller/state, every control step: the crawl executor's status, {"cycle": unit cycles
  started (1-based), "action", "action_cycle", "action_cycles", "phase", "swing_leg",
  "legs": {leg: "swing" | "support"}, ...}.
- /contacts: robot link / obstacle contact begin and end events.
- /tf_static and /tf: the link frame tree; "<leg>_foot" is the foot sphere centre (m).
- /scene (through analyze()): the obstacles' boxes, for the height of their top faces.

The functions below are pure (decoded messages in, results out); ``analyze_titan8`` reads a log
and calls them. Legs are named LF, RF, LH, RH (TITAN-VIII legs 1, 2, 3, 4). Times in s, lengths
in m.
"""

import bisect
import dataclasses
import re

import numpy as np

from legbot.analysis.analyze import Analysis, analyze
from legbot.analysis.frames import frame_positions
from legbot.errors import UserError
from legbot.recording import channels
from legbot.recording.reader import open_log

#: TITAN-VIII leg numbers (paper) -> leg names (legbot).
LEG_NUMBERS = {1: "LF", 2: "RF", 3: "LH", 4: "RH"}
LEGS = tuple(LEG_NUMBERS.values())
#: The link whose frame is the foot tip (foot sphere centre) of each leg.
FOOT_LINKS = {leg: f"{leg}_foot" for leg in LEGS}

# Scenario names of the titan8 experiments: "titan8-6.1-stride" -> "6.1".
_EXPERIMENT = re.compile(r"^titan8-(\d+\.\d+)(?:-|$)")
# One group of a run-length encoded sequence: "A1x5" or "A2".
_GROUP = re.compile(r"^(A\d+)(?:x(\d+))?$")
# Two events closer than this (s) count as simultaneous (decision and cycle start in one step).
_SAME_STEP_S = 1e-6


def experiment_id(scenario_name):
    """The paper's experiment number in a scenario name ("titan8-6.1-stride" -> "6.1"), or None."""
    match = _EXPERIMENT.match(scenario_name or "")
    return match.group(1) if match else None


# --- action sequences --------------------------------------------------------------------------

def run_length(symbols):
    """Consecutive equal symbols collapsed: ["A1", "A1", "A2"] -> [("A1", 2), ("A2", 1)]."""
    groups = []
    for symbol in symbols:
        if groups and groups[-1][0] == symbol:
            groups[-1] = (symbol, groups[-1][1] + 1)
        else:
            groups.append((symbol, 1))
    return groups


def group_label(symbol, count):
    """"A1x5" for five A1 in a row, "A2" for one."""
    return symbol if count == 1 else f"{symbol}x{count}"


def format_sequence(groups):
    """Run-length groups as the paper's sequence text: [("A1", 5), ("A2", 1)] -> "A1x5 A2"."""
    return " ".join(group_label(symbol, count) for symbol, count in groups)


def parse_sequence(text):
    """The inverse of ``format_sequence``: "A1x5 A2" -> [("A1", 5), ("A2", 1)]; ValueError on
    anything else."""
    groups = []
    for token in text.split():
        match = _GROUP.match(token)
        if not match:
            raise ValueError(f"{token!r} in {text!r} is not an action group like A1x5 or A2")
        groups.append((match.group(1), int(match.group(2) or 1)))
    return groups


def sequence_pattern(text):
    """A sequence with the A1 counts dropped ("A1x5 A2 A1x4" -> "A1 A2 A1"): the order of the
    avoidance actions, which does not depend on how far the robot starts from the obstacle."""
    return " ".join(symbol if symbol == "A1" else group_label(symbol, count)
                    for symbol, count in merge_groups(parse_sequence(text)))


def merge_groups(groups):
    """Merge adjacent groups of one symbol: [("A1", 2), ("A1", 3)] -> [("A1", 5)]."""
    merged = []
    for symbol, count in groups:
        if merged and merged[-1][0] == symbol:
            merged[-1] = (symbol, merged[-1][1] + count)
        else:
            merged.append((symbol, count))
    return merged


# --- unit cycles -------------------------------------------------------------------------------

@dataclasses.dataclass(frozen=True)
class ExecutedCycle:
    """One unit cycle the crawl executor started: its 1-based ``number`` in the run, the
    ``action`` it belongs to, its 1-based place ``action_cycle`` of ``action_cycles`` in that
    action, and ``start_s``, the time of the first state message showing it (s)."""

    number: int
    action: str | None
    action_cycle: int | None
    action_cycles: int | None
    start_s: float


def executed_cycles(states):
    """The unit cycles started, from /controller/state messages ``states`` [(t s, payload)] in
    time order: one ExecutedCycle each time the "cycle" counter moves on (a counter that jumps
    by more than one, e.g. with a coarse state rate, yields one entry per cycle number)."""
    cycles = []
    last = 0
    for t, state in states:
        number = state.get("cycle")
        if not isinstance(number, int) or number <= last:
            continue
        for missed in range(last + 1, number):
            cycles.append(ExecutedCycle(missed, None, None, None, t))
        cycles.append(ExecutedCycle(number, state.get("action"), state.get("action_cycle"),
                                    state.get("action_cycles"), t))
        last = number
    return cycles


def executed_actions(cycles):
    """ExecutedCycles split into action executions: a new one starts where the action symbol
    changes or the cycle's place in its action does not follow on from the previous one
    (action_cycle back to 1, as between two A1 in a row). Returns lists of ExecutedCycle."""
    runs = []
    for cycle in cycles:
        previous = runs[-1][-1] if runs else None
        follows = (previous is not None and previous.action == cycle.action
                   and cycle.action_cycle is not None and previous.action_cycle is not None
                   and cycle.action_cycle == previous.action_cycle + 1)
        if follows:
            runs[-1].append(cycle)
        else:
            runs.append([cycle])
    return runs


@dataclasses.dataclass(frozen=True)
class ActionRun:
    """One action the controller chose and what the executor made of it.

    ``decided_s``: time of the decision (s); ``planned_cycles``: the unit cycles it planned
    (None when not logged); ``executed_cycles``: unit cycles of it the executor started;
    ``start_s``: when its first cycle started (s; None when none did); ``decision``: the logged
    decision dict (distance_m, width_m, height_m, depth_m, n_surfaces, reason).
    """

    action: str
    decided_s: float
    planned_cycles: int | None
    executed_cycles: int
    start_s: float | None
    decision: dict


def match_actions(decisions, cycles):
    """Pair each action decision with the unit cycles executed for it.

    ``decisions``: (t s, payload) of /controller/decisions (kinds other than "action" are
    skipped); ``cycles``: ExecutedCycles. Each execution (see ``executed_actions``) goes to the
    earliest decision not yet used, of the same symbol, made no later than the execution
    started and after the decision of the previous execution. A decision with no execution
    (cancelled, or cut off by the end of the run) gets 0 executed cycles. Executions no decision
    explains are returned as extra ActionRuns with ``planned_cycles`` None, decided at their start.
    Returns ActionRuns in time order.
    """
    actions = [(t, d) for t, d in decisions if d.get("kind") == "action" and d.get("action")]
    executed = {i: [] for i in range(len(actions))}
    orphans = []
    next_free = 0
    for run in executed_actions(cycles):
        start, symbol = run[0].start_s, run[0].action
        match = None
        for i in range(next_free, len(actions)):
            t, decision = actions[i]
            if t > start + _SAME_STEP_S:
                break
            if decision["action"] == symbol:
                match = i
                break
        if match is None:
            orphans.append(run)
            continue
        executed[match] = run
        next_free = match + 1
    result = [ActionRun(action=d["action"], decided_s=float(d.get("t", t)),
                        planned_cycles=d.get("cycles"), executed_cycles=len(executed[i]),
                        start_s=executed[i][0].start_s if executed[i] else None, decision=d)
              for i, (t, d) in enumerate(actions)]
    result += [ActionRun(action=run[0].action or "?", decided_s=run[0].start_s, planned_cycles=None,
                         executed_cycles=len(run), start_s=run[0].start_s, decision={})
               for run in orphans]
    return sorted(result, key=lambda a: (a.start_s if a.start_s is not None else a.decided_s, a.decided_s))


@dataclasses.dataclass(frozen=True)
class ActionGroup:
    """A run of consecutive actions of one symbol, as the paper counts them ("A1x5": 5 cycles).

    ``count``: actions in the run; ``planned_cycles``: the sum of their planned cycles (None
    when any is unknown); ``executed_cycles``: the sum of their executed cycles; ``start_s``: when
    the run's first cycle started, or its first decision when none did (s).
    """

    action: str
    count: int
    planned_cycles: int | None
    executed_cycles: int
    start_s: float

    @property
    def label(self):
        """"A1x5" or "A2"."""
        return group_label(self.action, self.count)


def group_actions(actions):
    """ActionRuns collapsed into ActionGroups of consecutive equal symbols."""
    groups = []
    for symbol, count in run_length([a.action for a in actions]):
        members, actions = actions[:count], actions[count:]
        planned = [a.planned_cycles for a in members]
        started = [a.start_s for a in members if a.start_s is not None]
        groups.append(ActionGroup(
            action=symbol, count=count,
            planned_cycles=None if any(p is None for p in planned) else int(sum(planned)),
            executed_cycles=sum(a.executed_cycles for a in members),
            start_s=started[0] if started else members[0].decided_s))
    return groups


# --- foot heights and contacts ------------------------------------------------------------------

@dataclasses.dataclass(frozen=True)
class HeightTrace:
    """z of one link frame in the world over time: ``t`` (N,) s, ``z`` (N,) m."""

    t: np.ndarray
    z: np.ndarray

    def at(self, t):
        """z (m) of the latest sample at or before ``t`` (s); the first sample before it; None
        when there are no samples."""
        if not len(self.t):
            return None
        i = int(np.searchsorted(self.t, t + _SAME_STEP_S, side="right")) - 1
        return float(self.z[max(i, 0)])


def link_heights(transforms, links):
    """Link name -> HeightTrace (world z of the link origin) from /tf_static and /tf messages
    ``transforms`` [(topic, t s, FrameTransforms)] in log order; ``links``: names to keep."""
    positions = frame_positions(transforms, sorted(links))
    return {name: HeightTrace(ts, xyz[:, 2]) for name, (ts, xyz) in positions.items()}


def foot_traces(heights):
    """Leg -> HeightTrace of its foot tip, from ``link_heights`` output (legs without a foot
    frame in the log are left out)."""
    return {leg: heights[link] for leg, link in FOOT_LINKS.items() if link in heights}


def leg_of_link(link):
    """The leg a robot link belongs to by its name prefix ("LF_tibia" -> "LF"), None for body
    links (base, camera, front sonar)."""
    prefix = link.split("_", 1)[0]
    return prefix if prefix in LEGS and "_" in link else None


@dataclasses.dataclass(frozen=True)
class ContactClass:
    """One robot link / obstacle contact begin, classified by the gait phase of its leg.

    ``phase``: "swing" or "support" (the leg's state in the latest /controller/state at ``t``),
    "body" for a link of no leg, "unknown" before the first state. ``tip``: the link is a foot.
    ``action``: the action being executed (None when idle). ``link_z_m``: z of the link frame at
    ``t`` from /tf (foot: the sphere centre), None without /tf. ``top_z_m``: z of the obstacle's
    top (centre z + half its height). ``on_top``: the link frame is above the obstacle's top, i.e.
    the contact is from above rather than against a side face; None when a height is unknown.
    """

    t: float
    link: str
    leg: str | None
    obstacle: int
    phase: str
    tip: bool
    action: str | None
    link_z_m: float | None
    top_z_m: float | None
    on_top: bool | None


def obstacle_tops(obstacles):
    """z (m) of each obstacle's top from analyze()'s obstacle dicts (position z + size z / 2)."""
    return [float(o["position"][2]) + float(o["size"][2]) / 2.0 for o in obstacles]


def classify_contacts(contacts, states, heights=None, tops=()):
    """ContactClass of every "begin" in ``contacts`` [(t s, payload)] of /contacts.

    ``states``: (t s, payload) of /controller/state in time order; the state used is the latest
    at or before the contact (the simulator logs a step's state before that step's contacts).
    ``heights``: link name -> HeightTrace (``link_heights``), for ``link_z_m``; ``tops``: obstacle
    index -> top z (m) (``obstacle_tops``).
    """
    heights = heights or {}
    times = [t for t, _ in states]
    result = []
    for t, event in contacts:
        if event.get("event") != "begin":
            continue
        t = float(event.get("t", t))
        link, obstacle = event["link"], int(event["obstacle"])
        leg = leg_of_link(link)
        i = bisect.bisect_right(times, t + _SAME_STEP_S) - 1
        state = states[i][1] if i >= 0 else None
        if leg is None:
            phase = "body"
        elif state is None:
            phase = "unknown"
        else:
            phase = _leg_phase(state, leg)
        trace = heights.get(link)
        z = trace.at(t) if trace is not None else None
        top = tops[obstacle] if 0 <= obstacle < len(tops) else None
        result.append(ContactClass(
            t=t, link=link, leg=leg, obstacle=obstacle, phase=phase, tip=link.endswith("_foot"),
            action=state.get("action") if state else None, link_z_m=z, top_z_m=top,
            on_top=None if z is None or top is None else z > top))
    return result


def _leg_phase(state, leg):
    """"swing" or "support" of ``leg`` in one /controller/state payload."""
    legs = state.get("legs") or {}
    if leg in legs:
        return "swing" if legs[leg] == "swing" else "support"
    return "swing" if state.get("swing_leg") == leg else "support"


# --- one run -----------------------------------------------------------------------------------

@dataclasses.dataclass(frozen=True)
class Titan8Analysis:
    """A titan8 run as the paper reports its experiments.

    ``experiment``: "6.1".."6.5" from the scenario name, None for other scenarios.
    ``actions``: ActionRuns in order; ``groups``: them run-length grouped; ``sequence``: the
    groups as text ("A1x5 A2 A1x4"); ``planned_cycles``: the sum of planned cycles (None when any
    is unknown); ``executed_cycles``: unit cycles the executor started in the run (its final
    counter). ``feet``: leg -> HeightTrace of the foot tip (world z, m). ``contacts``: every
    contact begin, classified. ``finished``: the controller logged "finished". ``run``: the
    generic metrics (final status, falls, ...) of ``analyze``.
    """

    log: str
    experiment: str | None
    actions: list
    groups: list
    sequence: str
    planned_cycles: int | None
    executed_cycles: int
    feet: dict
    contacts: list
    obstacle_tops_m: list
    finished: bool
    run: Analysis

    @property
    def pattern(self):
        """The sequence without A1 counts ("A1 A2 A1")."""
        return sequence_pattern(self.sequence) if self.sequence else ""

    def contacts_in(self, phase):
        """The ContactClasses of one phase: "swing", "support", "body" or "unknown"."""
        return [c for c in self.contacts if c.phase == phase]


def analyze_titan8(log_path):
    """Read the titan8 run at ``log_path``: its Titan8Analysis. UserError when the log has no
    /robot/pose (from ``analyze``)."""
    run = analyze(log_path)
    log = open_log(log_path)
    decisions, states, contacts, transforms = [], [], [], []
    topics = (channels.DECISIONS.topic, channels.STATE.topic, channels.CONTACTS.topic,
              channels.TF_STATIC.topic, channels.TF.topic)
    contact_links = set()
    for topic, t, payload in log.messages(topics):
        if topic == channels.DECISIONS.topic:
            decisions.append((t, payload))
        elif topic == channels.STATE.topic:
            states.append((t, _state_fields(payload)))
        elif topic == channels.CONTACTS.topic:
            contacts.append((t, payload))
            contact_links.add(payload.get("link"))
        else:
            transforms.append((topic, t, payload))
    heights = link_heights(transforms, set(FOOT_LINKS.values()) | contact_links)
    cycles = executed_cycles(states)
    actions = match_actions(decisions, cycles)
    groups = group_actions(actions)
    planned = [g.planned_cycles for g in groups]
    tops = obstacle_tops(run.obstacles)
    return Titan8Analysis(
        log=str(log_path), experiment=experiment_id(run.scenario), actions=actions, groups=groups,
        sequence=format_sequence([(g.action, g.count) for g in groups]),
        planned_cycles=None if not planned or any(p is None for p in planned) else sum(planned),
        executed_cycles=cycles[-1].number if cycles else 0, feet=foot_traces(heights),
        contacts=classify_contacts(contacts, states, heights, tops), obstacle_tops_m=tops,
        finished=any(d.get("kind") == "finished" for _, d in decisions), run=run)


_STATE_KEYS = ("cycle", "action", "action_cycle", "action_cycles", "phase", "swing_leg", "legs")


def _state_fields(state):
    """The parts of a /controller/state payload this module uses (a run has one per step)."""
    if not isinstance(state, dict):
        raise UserError(f"/controller/state: expected JSON objects, got {type(state).__name__}")
    return {key: state[key] for key in _STATE_KEYS if key in state}
