"""The ``cpg`` controller: AQuRo's Matsuoka CPG (paper eqs 1-7, Table 6) drives every leg.

Each control step the controller reads the foot forces, advances the CPG network
(legbot.locomotion.cpg_network) by as many of its own 0.01 s steps as the control period
holds, and turns each leg's PF spike into a swing: the foot leaves its current point, lifts
and lands ``step_length_m / 2`` ahead of its neutral point. Between spikes the leg is in
stance and its foot moves back at the speed that spreads one stride over the leg's last
measured cycle, which pushes the body forward. Feedback to the RG neurons is the measured normal
force of each foot (as a fraction of the robot's weight) and its swing phase (from the leg's
spike, its balance sway included, until its foot is measured on the ground again), the swing
through W_SR gated by G_STIM,A and through W_NS gated by G_STIM,B, an injured leg's afferents
cut by its nociceptor (eqs 3-5, read as in legbot.locomotion.cpg_network). A spike that
would leave fewer than two legs standing waits until another foot has landed (not in the paper:
this robot has no muscles to catch a fall on one leg). So two paws always stand and the mean
duty factor is at least 0.5: no amble (a four-beat gait with mean duty factor below 0.5,
legbot.analysis.gaits, which needs moments on one paw).

Not modelled: the PF neurons' muscle activation and the muscle-to-torque conversion (eqs 8-10).
The spike triggers a foot trajectory followed by position control through the leg's IK; the
lift profile is the bell-shaped PF activation of eq 8 over the swing's phase.

``injured``: from the CPG step ``at_step`` the leg's nociceptor fires (N = 1: its afferents no
longer reach the RG neurons) and the CPG sends it nothing more: its paw stays at the offset
from its neutral point where the CPG left it (in the air if the injury came mid-swing; torque
stays on, as in the paper), shifted only with every other paw by the body's balance sway; it
counts as support while it carries at least ``LOADED`` of the weight, but a healthy leg's spike
waits until two healthy legs stand.

Not in the paper (needed by this position-controlled robot, which has no body-sway muscles):
each swing starts with a ``sway_fraction`` in which every foot shifts so that the body's centre
moves over the support of the feet that stay down (``balance_margin_m`` inside a triangle, onto
the line of a pair: a trot's diagonal needs no shift, a pace's side pair a shift of half the
track), and ends with the shift undone; without it the robot rocks onto a diagonal pair at every
lift-off.

Perception (``perception_hz`` > 0): the tof clouds are merged into a DD-GNG map with attention
on the swinging legs' landing points (legbot.perception.tof_map); when an unsafe node standing
above the ground lies within ``redirect_clearance_m`` of a landing point and a raised node is
still there in the next map update, the landing point moves to the nearest clear safe node
within ``max_redirect_m`` that stands on the ground and the paw can reach (a ``swing_redirect`` decision); the
redirected foot then rises ``redirect_lift_m`` above the obstacle's highest node, moves over to
its new landing point and comes down, the rest of its swing slowed to at least
``redirect_swing_s`` of lift (not in the paper: without it the paw, already descending, brushes
the obstacle's side on its way); a paw measured on the ground before then lands where it is
(legbot.methods.cpg_redirect.touch_down). The predicted landing point of every swinging leg
(the paper's green ball, Fig. 13B) is logged in the controller state as ``landing``. With
``detect_rungs`` the map's ladder rungs are a ``ladder_rungs`` decision.

Goal (``stop_at_goal``, not in the paper, whose runs have no goal): once the body_pose sensor
puts the body within ``goal_stop_fraction`` of the goal tolerance, or past the goal along the
start heading (the CPG does not steer), no new swing starts; swings under way land, the stance
feet hold, and the command is ``finished`` once every paw is down (a ``cpg_stop`` decision).
"""

import dataclasses
import math

import numpy as np

from legbot.errors import UserError
from legbot.locomotion.cpg_network import LEG_ORDER, CpgConstants, CpgNetwork, gain_a, gain_b
from legbot.locomotion.support import balance_shift
from legbot.methods.base import CONTROLLERS, Command, Controller
from legbot.methods.cpg_params import CpgParams, stimulus
from legbot.methods.cpg_redirect import judge_landing, land_offset, over_obstacle, reachable, slow_swing, touch_down
from legbot.perception.ladder import detect_rungs
from legbot.perception.tof_map import TopologicalMap, crop, merge_tof
from legbot.readings import first_of_kind
from legbot.robots import UnreachableError

MAP_CHANNEL = "ddgng"  # the sensor name of the DD-GNG map it records with perception on
GRAVITY = 9.81
LOADED = 0.05  # fraction of the robot's weight on a paw that counts as support


def pf_lift(phase):
    """Lift profile over a swing's phase 0..1: eq 8's bell-shaped PF activation, 0 at both ends."""
    bell = math.exp(-abs(phase - 0.5) / 0.5 / 0.35)  # eq 8 with mu = 0.5, c1 = -1, delta_w = 0.35
    end = math.exp(-1.0 / 0.35)
    return max(0.0, (bell - end) / (1.0 - end))


@dataclasses.dataclass
class _Leg:
    """One leg's swing/stance state; offsets (m) from its neutral foot point."""

    dx: float = 0.0
    dy: float = 0.0
    dz: float = 0.0
    land_dx: float = 0.0
    land_dy: float = 0.0
    swing_from_dy: float = 0.0
    redirected: bool = False
    unsafe_seen: bool = False
    redirect_lift: float = 0.0  # lift phase at the redirect
    over_dz: float = 0.0  # height the redirected foot keeps until it is over its new landing point
    touch_dz: float | None = None  # a redirected paw's lift when it was measured down before its flight's end
    airborne: bool = False  # the paw was measured off the ground in this swing's lift
    swinging: bool = False
    unlanded: bool = False  # swung, its paw not yet measured back on the ground
    swing_start_t: float = 0.0
    swing_duration: float = 0.0
    swing_from_dx: float = 0.0
    last_spike_t: float | None = None
    cycle_s: float | None = None
    injured: bool = False
    pending: bool = False  # spiked, waiting for enough paws down to lift


@CONTROLLERS.register("cpg")
class Cpg(Controller):
    """AQuRo's CPG locomotion on any four-legged card with legs LF, RF, LH, RH."""

    Params = CpgParams
    required_sensors = ("foot_contact",)
    read_sensors = ("foot_contact", "body_pose", "tof")

    @classmethod
    def derived_channels(cls, params, robot):
        """The DD-GNG map, with perception on."""
        return (MAP_CHANNEL,) if params.perception_hz > 0 else ()

    @classmethod
    def check(cls, scenario, robot):
        """Also: a non-empty ``params.contact_sensor`` names a foot_contact sensor of the scenario
        (another name left the CPG without feedback or stopped the run at its first step)."""
        problems = super().check(scenario, robot)
        name = scenario.controller.params.contact_sensor
        feet = [s for s in scenario.sensors if s.type == "foot_contact"]
        if name and not any(s.name == name for s in feet):
            problems.append(f"{scenario.source}: controller.params.contact_sensor: expected the name of a "
                            f"foot_contact sensor ({', '.join(s.name for s in feet) or 'there is none'}) or \"\" "
                            f"for the first, found {name!r}")
        sensor = next((s for s in feet if s.name == name or not name), None)
        if sensor is not None:  # a foot it does not sense read as swinging with no force for the whole run
            sensed = sensor.params.links or [leg.foot_link for leg in robot.legs
                                             if leg.foot_link.endswith(sensor.params.suffix)]
            unsensed = [leg.foot_link for leg in robot.legs if leg.name in LEG_ORDER and leg.foot_link not in sensed]
            if unsensed:
                problems.append(f"{scenario.source}: sensors.{sensor.name}.links: expected the foot links of every "
                                f"leg the cpg controller steps ({', '.join(unsensed)} missing), found "
                                f"{list(sensor.params.links) or 'the links ending with ' + repr(sensor.params.suffix)}")
        return problems

    def __init__(self, params, robot, context):
        super().__init__(params, robot, context)
        missing = [n for n in LEG_ORDER if n not in robot.leg_names]
        if missing or len(robot.legs) != 4:
            raise UserError(f"controller.params: the cpg controller needs a robot with legs "
                            f"{', '.join(LEG_ORDER)}; robot {robot.name!r} has {', '.join(robot.leg_names)}")
        for i, injury in enumerate(params.injured):
            if injury.leg not in LEG_ORDER:
                raise UserError(f"controller.params.injured.{i}.leg: expected one of {', '.join(LEG_ORDER)}, "
                                f"found {injury.leg!r}")
            if injury.leg in [earlier.leg for earlier in params.injured[:i]]:
                raise UserError(f"controller.params.injured.{i}.leg: expected each leg once, found {injury.leg!r} "
                                f"again")
        self.legs = [robot.leg(n) for n in LEG_ORDER]
        self._check_reach()
        self.constants = CpgConstants()
        self.network = CpgNetwork(self.constants, seed=context.seed)
        self.state = {n: _Leg() for n in LEG_ORDER}
        self.cpg_step = 0
        self.targets = {}
        self.weight_n = robot.mass_kg * GRAVITY
        self.map = TopologicalMap(seed=context.seed) if params.perception_hz > 0 else None
        self.next_map_t = 0.0
        self.n_rungs = 0
        self.shift = np.zeros(2)  # the feet's balance shift now (m, base x-y)
        self.grounded = {}  # leg -> paw measured on the ground at the last step
        self.stopping = False  # at the goal: no new swings
        # centre of mass over the centroid of the neutral feet (how the cards place the feet)
        self.com_xy = np.mean([leg.neutral_foot_xyz[:2] for leg in self.legs], axis=0)

    def _check_reach(self):
        half, lift = self.params.step_length_m / 2, self.params.step_height_m
        for leg in self.legs:
            sway = self.params.sway_m
            for dx, dy, dz in ((half, 0, 0), (-half, 0, 0), (0, 0, lift), (half, 0, lift), (-half, 0, lift),
                               (half, sway, lift), (-half, -sway, lift), (-half, sway, 0), (half, -sway, 0)):
                try:
                    leg.ik(np.array(leg.neutral_foot_xyz) + [dx, dy, dz])
                except UnreachableError as exc:
                    raise UserError(f"controller.params: step_length_m {self.params.step_length_m} m with "
                                    f"step_height_m {lift} m and sway_m {sway} m is beyond the reach of robot "
                                    f"{self.robot.name!r}: {exc}") from None

    def _feedback(self, readings):
        """(force fraction of body weight, swing 0/1) per leg in LEG_ORDER from the foot sensor."""
        name = self.params.contact_sensor
        reading = readings.get(name) if name else first_of_kind(readings, "foot_contact")
        if reading is None:
            return np.zeros(4), np.zeros(4)
        force = np.array([reading.values["force"].get(leg.foot_link, 0.0) for leg in self.legs]) / self.weight_n
        swing = np.array([0.0 if reading.values["in_contact"].get(leg.foot_link, False) else 1.0
                          for leg in self.legs])
        return force, swing

    def _injuries(self, decisions, t):
        for injury in self.params.injured:
            leg = self.state[injury.leg]
            if not leg.injured and self.cpg_step >= injury.at_step:
                # a swing under way ends where it is: the CPG sends the leg nothing more, and a
                # leg left "swinging" kept the balance shift and the stepping rules waiting on
                # it (RH injured at step 1600, LF at 1200: a deadlocked or fallen robot)
                leg.injured, leg.swinging, leg.pending = True, False, False
                decisions.append({"kind": "leg_injured", "leg": injury.leg, "cpg_step": self.cpg_step,
                                  "s_stim": stimulus(self.params.stimulus, self.cpg_step)})

    def _standing(self, name):
        """Whether leg ``name``'s paw supports the body: not swinging, and an injured leg only
        with its paw measured on the ground (it may hang where its last swing left it)."""
        leg = self.state[name]
        return not leg.swinging and (not leg.injured or self.grounded.get(name, False))

    def _legs_down(self, name):
        """Healthy legs other than ``name`` that stand (an injured paw, which cannot step to
        catch the body, does not count)."""
        return sum(1 for n in LEG_ORDER if n != name and not self.state[n].swinging and not self.state[n].injured)

    def _start_swing(self, name, t, s_stim, decisions):
        leg = self.state[name]
        if leg.last_spike_t is not None:
            leg.cycle_s = t - leg.last_spike_t
        leg.last_spike_t = t
        limit = self.params.swing_fraction * leg.cycle_s if leg.cycle_s else self.params.swing_s
        leg.swinging, leg.unlanded, leg.swing_start_t = True, True, t
        leg.swing_duration = min(self.params.swing_s, limit)
        leg.swing_from_dx, leg.swing_from_dy = leg.dx, leg.dy
        leg.land_dx, leg.land_dy, leg.redirected, leg.unsafe_seen = self.params.step_length_m / 2, 0.0, False, False
        leg.touch_dz, leg.airborne = None, False
        lead = self.params.sway_fraction * leg.swing_duration
        # the paw's planned flight (s): the lift phase between the sways (a redirect may stretch it)
        decisions.append({"kind": "swing_start", "leg": name, "cpg_step": self.cpg_step, "s_stim": s_stim,
                          "flight_s": [t + lead, t + leg.swing_duration - lead]})

    def _swing_phases(self, leg, t):
        """(sway 0..1, lift phase 0..1 or None) of a swinging leg at time ``t``."""
        phase = min(1.0, (t - leg.swing_start_t) / leg.swing_duration)
        lead = self.params.sway_fraction
        sway = min(1.0, phase / lead, (1.0 - phase) / lead) if lead > 0 else 0.0
        lift = min(1.0, max(0.0, (phase - lead) / (1.0 - 2 * lead)))
        return max(0.0, sway), lift, phase

    def _move(self, name, t, dt):
        """Advance one leg's foot offset to time ``t``; ``dt`` (s) since the last control step."""
        leg, half = self.state[name], self.params.step_length_m / 2
        if leg.swinging:
            _, lift, phase = self._swing_phases(leg, t)
            blend = (1 - math.cos(math.pi * lift)) / 2
            leg.dz = self.params.step_height_m * pf_lift(lift)
            if leg.redirected:
                blend, leg.dz = over_obstacle(leg, lift, leg.dz)
                touch_down(leg, lift, phase, self.grounded.get(name, False), self.params.sway_fraction)
            leg.dx = leg.swing_from_dx + (leg.land_dx - leg.swing_from_dx) * blend
            leg.dy = leg.swing_from_dy + (leg.land_dy - leg.swing_from_dy) * blend
            if phase >= 1.0:
                leg.swinging, leg.dz = False, 0.0
        else:
            # before this leg's first full cycle, the cycle another leg has measured
            cycle = leg.cycle_s or next((o.cycle_s for o in self.state.values() if o.cycle_s), None)
            if cycle:
                stance_s = max(cycle - leg.swing_duration, dt)
                leg.dx = max(-half, leg.dx - self.params.step_length_m * dt / stance_s)

    def _sway(self, t, dt):
        """Shift (m, base x and y) of every foot that moves the body over the support of the feet
        that stay down (legbot.locomotion.support), faded in and out with the swings' sways and
        low-passed over ``sway_tau_s``; at most ``sway_m``."""
        swinging = [leg for leg in self.legs if self.state[leg.name].swinging]
        target = np.zeros(2)
        if swinging:
            # neutral points, but an injured paw where the CPG left it
            feet = {leg.name: np.array(leg.neutral_foot_xyz[:2]) + ([self.state[leg.name].dx, self.state[leg.name].dy]
                                                                     if self.state[leg.name].injured else 0.0)
                    for leg in self.legs}
            stance = [feet[leg.name] for leg in self.legs if self._standing(leg.name)]
            lifted = [feet[leg.name] for leg in self.legs if not self._standing(leg.name)]
            fade = max(self._swing_phases(self.state[leg.name], t)[0] for leg in swinging)
            target = -fade * balance_shift(stance, self.com_xy, self.params.balance_margin_m, lifted)
            norm = float(np.linalg.norm(target))
            if norm > self.params.sway_m:
                target *= self.params.sway_m / norm
        self.shift += (target - self.shift) * min(1.0, dt / self.params.sway_tau_s)
        return self.shift

    def _to_world(self, pose, offset):
        """World point of a base-frame point (roll and pitch neglected: the body stays level)."""
        yaw = pose.values["yaw"]
        c, s = math.cos(yaw), math.sin(yaw)
        x, y, z = pose.values["position"]
        return np.array([x + c * offset[0] - s * offset[1], y + s * offset[0] + c * offset[1], z + offset[2]])

    def _landing(self, pose, leg):
        """World point where a swinging leg's foot is to land (the paper's predicted foothold, the
        green ball of Fig. 13B), from its landing offset and the feet's balance shift (every foot
        target carries it, and a paw lands while its sway is full: without it the prediction
        missed seed 0's fore paws by up to 7 cm sideways, the body swayed 10 cm; with it 0.2-2.7 cm)."""
        state = self.state[leg.name]
        return self._to_world(pose, np.array(leg.neutral_foot_xyz) + [state.land_dx + self.shift[0],
                                                                      state.land_dy + self.shift[1], 0.0])

    def _perceive(self, t, readings, decisions):
        """A DD-GNG update from the merged ToF clouds when due, then swing redirects; the map Readings."""
        if t + 1e-9 < self.next_map_t:
            return []
        self.next_map_t = t + 1.0 / self.params.perception_hz
        pose = first_of_kind(readings, "body_pose")
        if pose is None or first_of_kind(readings, "tof") is None:
            raise UserError("controller.params.perception_hz: the cpg controller's perception needs "
                            "body_pose and tof sensors; add them or set perception_hz: 0")
        points = crop(merge_tof(readings), pose.values["position"][:2], pose.values["yaw"])
        lifting = [leg for leg in self.legs if self.state[leg.name].swinging]
        self.map.update(points, {leg.name: self._landing(pose, leg) for leg in lifting})
        for leg in lifting:
            self._redirect(leg, pose, t, decisions)
        if self.params.detect_rungs:
            rungs = detect_rungs(self.map.gng.nodes)
            if len(rungs) != self.n_rungs:
                self.n_rungs = len(rungs)
                decisions.append({"kind": "ladder_rungs", "rungs": rungs})
        return [self.map.reading(MAP_CHANNEL, t)]

    def _redirect(self, leg, pose, t, decisions):
        """Move a swing's landing point to a safe node when the map shows an obstacle there
        (legbot.methods.cpg_redirect.judge_landing), and re-plan the rest of the swing over it."""
        state = self.state[leg.name]
        if state.redirected:
            return
        target = self._landing(pose, leg)
        state.unsafe_seen, choice, obstacle_m = judge_landing(self.map.gng.nodes, self.map.labels, target, self.params,
                                                              state.unsafe_seen, lambda xy: reachable(leg, pose, xy, self.shift))
        if choice is None:
            return
        land = land_offset(leg, pose, choice[:2], self.shift)
        state.land_dx, state.land_dy, state.redirected = land[0], land[1], True
        _, lift, phase = self._swing_phases(state, t)
        slow_swing(state, t, lift, phase, obstacle_m, self.params)
        decisions.append({"kind": "swing_redirect", "leg": leg.name, "from_xy": [float(v) for v in target[:2]],
                          "to_xy": [float(choice[0]), float(choice[1])]})

    def _goal_stop(self, readings):
        """Why stepping should stop now (inside the goal's stop radius, or past the goal along
        the start heading), or None; None without a body_pose reading."""
        pose = first_of_kind(readings, "body_pose")
        if pose is None:
            return None
        x, y = pose.values["position"][:2]
        (sx, sy), (gx, gy) = self.context.start_xy, self.context.goal_xy
        if math.hypot(gx - x, gy - y) < self.params.goal_stop_fraction * self.context.goal_tolerance_m:
            return "inside the goal tolerance"
        heading = (math.cos(self.context.start_yaw), math.sin(self.context.start_yaw))
        if (x - sx) * heading[0] + (y - sy) * heading[1] >= (gx - sx) * heading[0] + (gy - sy) * heading[1]:
            return "past the goal along the start heading"
        return None

    def step(self, t, readings):
        """Joint targets from the CPG; see the module docstring."""
        decisions = []
        if self.params.stop_at_goal and not self.stopping:
            why = self._goal_stop(readings)
            if why:
                self.stopping = True
                for state in self.state.values():
                    state.pending = False
                decisions.append({"kind": "cpg_stop", "reason": why, "cpg_step": self.cpg_step})
        if not self.targets:
            decisions.append({"kind": "cpg_start", "stimulus": dataclasses.asdict(self.params.stimulus),
                              "step_length_m": self.params.step_length_m, "dt": self.constants.dt})
        force, swing = self._feedback(readings)
        for name, off in zip(LEG_ORDER, swing):
            state = self.state[name]
            state.unlanded = state.unlanded and (state.swinging or bool(off))
        self.grounded = {n: bool(f >= LOADED) for n, f in zip(LEG_ORDER, force)}
        # the CPG runs at its own dt: as many steps as have elapsed by time t
        while self.cpg_step * self.constants.dt <= t:
            self._injuries(decisions, t)
            injured = np.array([1.0 if self.state[n].injured else 0.0 for n in LEG_ORDER])
            s_stim = stimulus(self.params.stimulus, self.cpg_step)
            # S_j of eq 3: leg j's swing phase, from its PF spike (the sway before lift-off
            # included) until its paw is measured back on the ground; a stance paw the body's
            # tilt lifts is not swinging (it was counted, and with LF injured at step 1200 a
            # dangling RH's afferent held LF's RG up through W_SR, silencing the other three)
            in_swing = np.array([1.0 if self.state[n].unlanded else 0.0 for n in LEG_ORDER])
            spikes = self.network.step(s_stim, force, in_swing * (1 - injured), injured)
            for i, name in enumerate(LEG_ORDER):
                if spikes[i] and not self.stopping and not self.state[name].injured and not self.state[name].swinging:
                    self.state[name].pending = True
            for name in LEG_ORDER:
                if self.state[name].pending and self._legs_down(name) >= 2:
                    self.state[name].pending = False
                    self._start_swing(name, self.cpg_step * self.constants.dt, s_stim, decisions)
            self.cpg_step += 1
        perception = self._perceive(t, readings, decisions) if self.map is not None else []
        held = self.stopping and not any(state.swinging for state in self.state.values())
        for leg in self.legs:
            if not held and (not self.state[leg.name].injured or not self.targets):
                self._move(leg.name, t, self.context.control_dt)
        sway = self.shift if held else self._sway(t, self.context.control_dt)
        for leg in self.legs:
            state = self.state[leg.name]  # an injured leg's offsets stay where the CPG left them
            target = np.array(leg.neutral_foot_xyz) + [state.dx + sway[0], state.dy + sway[1], state.dz]
            try:
                self.targets.update(zip(leg.joints, leg.ik(target)))
            except UnreachableError:
                if not state.redirected:
                    raise
                # a redirected landing point checked reachable moved out of reach with the balance
                # shift (seed 1, RF: haa 0.001 rad past its limit): the joints hold their last targets
        s_now = stimulus(self.params.stimulus, self.cpg_step)
        cpg_state = {"s_stim": s_now, "g_a": gain_a(s_now), "g_b": gain_b(s_now),
                     "y": {n: float(v) for n, v in zip(LEG_ORDER, self.network.y)},
                     "swing": {n: self.state[n].swinging for n in LEG_ORDER},
                     "force": {n: float(f) for n, f in zip(LEG_ORDER, force)}}
        pose = first_of_kind(readings, "body_pose")
        if pose is not None:
            cpg_state["landing"] = {leg.name: [float(v) for v in self._landing(pose, leg)[:2]]
                                    for leg in self.legs if self.state[leg.name].swinging}
        return Command(joint_positions=dict(self.targets), decisions=decisions, state=cpg_state,
                       perception=perception, finished=held)
