"""titan8 analysis on known answers: sequence encoding, executed cycles per action, contact phases,
and the sec. 6 report from synthetic logs written with the Recorder."""

import math

import numpy as np

import pytest
from click.testing import CliRunner

from legbot.analysis import paper_values as paper
from legbot.analysis import titan8
from legbot.cli import cli
from legbot.recording import channels
from legbot.recording.writer import Recorder
from legbot.reports.titan8 import write_report

CYCLE_S = 1.0  # one unit cycle: four legs, each 0.15 s swing + 0.10 s transfer
SWING_S, SLOT_S = 0.15, 0.25
STATE_DT, TF_DT = 0.05, 1 / 30
ORDER = ("RH", "RF", "LH", "LF")
FOOT_R = 0.02  # m, foot sphere radius: z of a foot centre on flat ground
OBSTACLE = {"type": "box", "position": [1.0, 0.0, 0.05], "yaw": 0.0, "size": [0.2, 0.6, 0.1]}  # top 0.1 m


def expand(sequence, cycles):
    """Paper sequence and cycles per group -> [(action, planned, executed)] with one action per A1."""
    plan = []
    for (symbol, count), n in zip(titan8.parse_sequence(sequence), cycles):
        plan += [(symbol, 1, 1)] * count if symbol == "A1" else [(symbol, n, n)]
    return plan


def timeline(plan):
    """Unit cycles of ``plan`` [(action, planned, executed)]: [(start s, action, place, planned)]."""
    cycles, t = [], 0.0
    for action, planned, executed in plan:
        for k in range(executed):
            cycles.append((t, action, k + 1, planned))
            t += CYCLE_S
    return cycles


def swing_leg(cycles, t):
    """The leg in the air at ``t`` (s) and its swing fraction, or (None, None)."""
    for start, *_ in cycles:
        if start <= t < start + CYCLE_S:
            slot, into = divmod(t - start, SLOT_S)
            if into < SWING_S:
                return ORDER[int(slot)], into / SWING_S
    return None, None


def state_at(cycles, t):
    """The /controller/state payload at ``t`` (s), as the crawl executor reports it."""
    started = [c for c in cycles if c[0] <= t + 1e-9]
    current = started[-1] if started and t < started[-1][0] + CYCLE_S else None
    leg, _ = swing_leg(cycles, t)
    return {"cycle": len(started), "action": current[1] if current else None, "step": "walk",
            "action_cycle": current[2] if current else None, "action_cycles": current[3] if current else None,
            "phase": "swing" if leg else ("transfer" if current else "idle"), "swing_leg": leg,
            "legs": {name: "swing" if name == leg else "support" for name in ORDER},
            "body_plan_xyz": [0.2 * len(started), 0.0, 0.0], "ground_m": {name: 0.0 for name in ORDER}}


def foot_z(cycles, leg, t, raised):
    """Foot-centre z (m): on the ground, 50 mm higher at the top of a swing; ``raised``: leg ->
    (from t s, ground z m) once it stands on the obstacle."""
    ground = raised[leg][1] if leg in raised and t >= raised[leg][0] else 0.0
    swinging, s = swing_leg(cycles, t)
    bump = 0.05 * math.sin(math.pi * s) if swinging == leg else 0.0
    return FOOT_R + ground + bump


def write_titan8_run(path, scenario_name, plan, contacts=(), raised=None, status="finished", estimates=()):
    """A synthetic titan8 log executing ``plan``; ``contacts``: (t s, link) contact begins with
    obstacle 0, each ended 0.1 s later; ``estimates``: /perception/obstacle_estimates payloads."""
    raised = raised or {}
    cycles = timeline(plan)
    end = len(cycles) * CYCLE_S + 0.5
    metadata = {"scenario_name": scenario_name, "seed": "0",
                "scenario_yaml": f"name: {scenario_name}\ncontroller: {{name: titan8}}\n",
                "legbot_version": "0.1.0", "git_commit": "abc123"}
    events = sorted([(t, "begin", link) for t, link in contacts] + [(t + 0.1, "end", link) for t, link in contacts])
    decisions = []
    t_action = 0.0
    for action, planned, executed in plan:
        decisions.append((t_action, {"kind": "action", "action": action, "cycles": planned,
                                     "distance_m": 0.5 if action != "A1" else None, "width_m": 0.6,
                                     "height_m": 0.1, "depth_m": 0.2, "n_surfaces": 2, "reason": "test"}))
        t_action += executed * CYCLE_S
    with Recorder(path, metadata) as rec:
        rec.scene(0.0, [OBSTACLE], {"position": [3.0, 0.0], "tolerance_m": 0.1})
        rec.json(channels.RUN_STATUS.topic, 0.0, {"status": "running", "reason": ""})
        n_steps = int(round(end / STATE_DT))
        next_tf = 0.0
        for i in range(n_steps + 1):
            t = i * STATE_DT
            while next_tf <= t + 1e-9:
                rec.transforms(next_tf, [("world", f"{leg}_foot", (0.0, 0.0, foot_z(cycles, leg, next_tf, raised)),
                                          (0, 0, 0, 1)) for leg in ORDER])
                next_tf += TF_DT
            rec.pose(t, (0.2 * t, 0.0, 0.15), (0.0, 0.0, 0.0, 1.0))
            for _, decision in [d for d in decisions if abs(d[0] - t) < 1e-6]:
                rec.json(channels.DECISIONS.topic, t, {"t": t, **decision})
            rec.json(channels.STATE.topic, t, state_at(cycles, t))
            for _, event, link in [e for e in events if abs(e[0] - t) < 1e-6]:
                rec.json(channels.CONTACTS.topic, t, {"t": t, "event": event, "link": link, "obstacle": 0})
        for estimate in estimates:
            rec.json(channels.ESTIMATES.topic, estimate["t"], estimate)
        rec.json(channels.DECISIONS.topic, end, {"t": end, "kind": "finished", "reason": "done"})
        rec.json(channels.RUN_STATUS.topic, end, {"status": status, "reason": "all actions done", "t": end})


def test_sequence_run_length_encoding_round_trips():
    symbols = ["A1"] * 5 + ["A2"] + ["A1"] * 4
    groups = titan8.run_length(symbols)
    assert groups == [("A1", 5), ("A2", 1), ("A1", 4)]
    assert titan8.format_sequence(groups) == "A1x5 A2 A1x4"
    assert titan8.parse_sequence("A1x5 A2 A1x4") == groups
    assert titan8.sequence_pattern("A1x5 A2 A1x4") == titan8.sequence_pattern("A1x2 A2 A1") == "A1 A2 A1"
    assert titan8.sequence_pattern("A1 A2x2 A1") != titan8.sequence_pattern("A1 A2 A1")
    with pytest.raises(ValueError, match="not an action group"):
        titan8.parse_sequence("A1x5 stride")
    assert titan8.experiment_id("titan8-6.4-detour-stride") == "6.4"
    assert titan8.experiment_id("hexapod-wave") is None


@pytest.mark.parametrize("exp", sorted(paper.TITAN8_EXPERIMENTS))
def test_paper_cycles_add_up_to_the_paper_totals(exp):
    _, sequence, total = paper.TITAN8_EXPERIMENTS[exp]
    groups, cycles = titan8.parse_sequence(sequence), paper.TITAN8_CYCLES[exp]
    assert sum(cycles) == total and len(groups) == len(cycles)
    assert all(n == count for (symbol, count), n in zip(groups, cycles) if symbol == "A1")


def test_executed_cycles_per_action_follow_the_state_counter():
    """A2 planned 6 but cut after 4 (re-decided), then A2 again for 3, two A1 decided in one step."""
    plan = [("A1", 1, 1), ("A1", 1, 1), ("A2", 6, 4), ("A2", 3, 3), ("A1", 1, 1)]
    cycles = timeline(plan)
    states = [(i * STATE_DT, state_at(cycles, i * STATE_DT)) for i in range(int(len(cycles) / STATE_DT) + 20)]
    executed = titan8.executed_cycles(states)
    assert [c.number for c in executed] == list(range(1, 11))
    assert [len(run) for run in titan8.executed_actions(executed)] == [1, 1, 4, 3, 1]
    decisions = [(0.0, {"kind": "action", "action": "A1", "cycles": 1}),
                 (0.0, {"kind": "action", "action": "A1", "cycles": 1}),  # both A1 logged at t = 0
                 (2.0, {"kind": "action", "action": "A2", "cycles": 6}),
                 (6.0, {"kind": "action", "action": "A2", "cycles": 3}),
                 (9.0, {"kind": "action", "action": "A1", "cycles": 1}),
                 (9.5, {"kind": "action", "action": "A4", "cycles": 15}),  # cut off by the end of the run
                 (10.0, {"kind": "finished"})]
    actions = titan8.match_actions(decisions, executed)
    assert [(a.action, a.planned_cycles, a.executed_cycles) for a in actions] == [
        ("A1", 1, 1), ("A1", 1, 1), ("A2", 6, 4), ("A2", 3, 3), ("A1", 1, 1), ("A4", 15, 0)]
    groups = titan8.group_actions(actions)
    assert [(g.label, g.planned_cycles, g.executed_cycles) for g in groups] == [
        ("A1x2", 2, 2), ("A2x2", 9, 7), ("A1", 1, 1), ("A4", 15, 0)]
    assert groups[1].start_s == pytest.approx(2.0)


def test_a_contact_is_classified_by_the_phase_of_its_leg():
    cycles = timeline([("A3", 2, 2)])
    states = [(i * STATE_DT, state_at(cycles, i * STATE_DT)) for i in range(41)]
    # Cycle 1: RH swings 0-0.15 s, RF 0.25-0.40 s, LH 0.50-0.65 s, LF 0.75-0.90 s.
    contacts = [(0.80, {"t": 0.80, "event": "begin", "link": "LF_foot", "obstacle": 0}),
                (0.85, {"t": 0.85, "event": "end", "link": "LF_foot", "obstacle": 0}),
                (0.80, {"t": 0.80, "event": "begin", "link": "LH_tibia", "obstacle": 0}),
                (1.55, {"t": 1.55, "event": "begin", "link": "LH_foot", "obstacle": 0}),
                (1.60, {"t": 1.60, "event": "begin", "link": "base", "obstacle": 0})]
    heights = {"LH_foot": titan8.HeightTrace(t=np.array([0.0, 1.5]),
                                             z=np.array([0.02, 0.12]))}
    found = titan8.classify_contacts(contacts, states, heights, tops=[0.1])
    assert [(c.link, c.phase, c.tip) for c in found] == [
        ("LF_foot", "swing", True), ("LH_tibia", "support", False), ("LH_foot", "swing", True),
        ("base", "body", False)]
    assert found[2].on_top is True and found[2].link_z_m == pytest.approx(0.12)
    assert found[0].on_top is None  # no /tf for LF_foot given
    assert found[0].action == "A3"
    before = titan8.classify_contacts([(0.0, {"t": 0.0, "event": "begin", "link": "RF_foot", "obstacle": 0})],
                                      [], {}, [])
    assert before[0].phase == "unknown"


def test_analyze_titan8_reads_a_synthetic_stride_log(tmp_path):
    path = tmp_path / "stride.mcap"
    plan = expand("A1x5 A2 A1x4", (5, 6, 4))
    # LF swings at 0.75-0.90 s of each cycle; LH stands (support) at 7.3 s, on the obstacle's top.
    write_titan8_run(path, "titan8-6.1-stride", plan, contacts=[(5.80, "LF_foot"), (7.30, "LH_foot")],
                     raised={"LH": (6.7, 0.1)})
    run = titan8.analyze_titan8(path)
    assert run.experiment == "6.1" and run.finished
    assert run.sequence == "A1x5 A2 A1x4" and run.pattern == "A1 A2 A1"
    assert [g.executed_cycles for g in run.groups] == [5, 6, 4]
    assert run.planned_cycles == 15 and run.executed_cycles == 15
    assert set(run.feet) == {"LF", "RF", "LH", "RH"}
    lf = run.feet["LF"]
    assert lf.z.min() == pytest.approx(FOOT_R) and lf.z.max() == pytest.approx(FOOT_R + 0.05, abs=2e-3)
    assert len(lf.t) > 30 * 15
    swing, support = run.contacts_in("swing"), run.contacts_in("support")
    assert [(c.link, c.action) for c in swing] == [("LF_foot", "A2")]
    assert [(c.link, c.on_top) for c in support] == [("LH_foot", True)]
    assert swing[0].on_top is False
    assert run.run.status == "finished" and run.run.falls == 0


def test_report_puts_the_paper_beside_ours_and_draws_the_traces(tmp_path):
    logs = tmp_path / "logs"
    logs.mkdir()
    camera = [{"t": t, "source": "camera", "origin": [0.2 * t, 0.0, 0.2], "heading": 0.0, "width_m": None,
               "height_m": 0.1 + 0.01 * t, "depth_m": 0.2, "distance_m": 0.93 - 0.2 * t} for t in (0.5, 1.0, 2.0)]
    write_titan8_run(logs / "titan8-6.1-stride-0.mcap", "titan8-6.1-stride", expand("A1x5 A2 A1x4", (5, 6, 4)),
                     estimates=camera)
    write_titan8_run(logs / "titan8-6.2-climb-0.mcap", "titan8-6.2-climb", expand("A1x3 A3 A1x2", (3, 11, 2)),
                     contacts=[(6.3, "LH_foot")], raised={"LH": (5.7, 0.1)}, status="goal")
    write_titan8_run(logs / "other.mcap", "demo", [("A1", 1, 1)])
    report = write_report(logs, tmp_path / "report")
    text = report.read_text()
    rows = {}  # the first table's row of each experiment
    for line in text.splitlines():
        if line.startswith("| 6."):
            rows.setdefault(line.split("|")[1].strip(), line)
    stride = rows["6.1 stride"]
    assert stride.count("A1x5 A2 A1x4") == 2 and stride.count("5 + 6 + 4 = 15") == 3
    assert "| +0 | yes | yes | finished | 0 |" in stride
    climb = rows["6.2 climb over"]
    assert "A1x4 A3 A1x2 | 4 + 10 + 2 = 16 | A1x3 A3 A1x2 | 3 + 11 + 2 = 16" in climb
    assert "| +0 | yes | no | goal |" in climb
    assert "| 0 | 1 (1 on top): LH_foot 1 |" in climb  # no swing contact, one support contact on top
    for exp in ("6.3", "6.4", "6.5"):
        assert "| not run |" in next(line for line in text.splitlines() if line.startswith(f"| {exp} "))
    assert paper.TITAN8_CONTACT_REMARKS["6.2"] in text
    assert "| `other.mcap` | demo (0) | A1 | 1 = 1 |" in text  # a titan8 run of a non-paper scenario
    height = next(line for line in text.splitlines() if "| H (height) |" in line)
    assert height == "| 6.1 `titan8-6.1-stride-0` | H (height) | 3 | +0.012 | 0.012 | +0.020 | 0.500 |"
    assert "| 6.1 `titan8-6.1-stride-0` | L (distance) | 3 | +0.030 | 0.030 | +0.030 | 0.800 |" in text
    for name in ("titan8-6.1.png", "titan8-6.2.png"):
        png = tmp_path / "report" / name
        assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n" and f"]({name})" in text
    result = CliRunner().invoke(cli, ["report", "titan8", str(logs), "--out", str(tmp_path / "cli")])
    assert result.exit_code == 0, result.output
    assert (tmp_path / "cli" / "report.md").exists()
