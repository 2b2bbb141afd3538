"""Gaits from foot contacts alone: footfalls, per-cycle duty factors and phase lags, gait labels.

Input: each leg's normal force over time from the first ``foot_contact`` sensor the scenario in
the log's metadata lists, turned into contact by a Schmitt trigger (on above ``ON_FRACTION``,
off below ``OFF_FRACTION`` of the foot's 90th-percentile force). Contact and no-contact spells
shorter than ``MIN_SPELL_S`` are removed (a paw chattering at touchdown, or a stance paw
unloaded for a moment while the body sways, is no step). When the log's /tf tree has the foot
links, a no-contact spell in which the foot never rises ``MIN_LIFT_M`` above where it was at the
spell's start and end is no step either (a stance paw unloaded while the body rocks or sways
onto the other feet, for however long) and counts as contact. A cycle runs from one footfall of the
reference leg (LH when present, as Hildebrand measures gaits, else the first leg) to the next.
Per cycle and leg: duty factor = fraction of the cycle in contact; phase lag = time by which the
leg's first footfall in the cycle follows the cycle's start, as a fraction of the cycle (0..1).
A leg with no footfall inside the cycle but one within ``IN_PHASE`` of a cycle of its start or
end is in phase with the reference (lag ~0.98 or ~0.02, as Hildebrand counts a footfall just
before the reference's), not missing: its previous footfall fell just before the cycle and its
next just after, because its stride was a little longer than the reference's. The
reference leg is LH unless it steps less than half as often as the leg stepping most (an
injured LH), which then takes its place.

Labelling rules (quadrupeds with LF, RF, LH, RH; lags relative to LH, "in phase" = within
``IN_PHASE`` of a cycle, circularly; "half" = within ``HALF`` of 0.5):
- exactly one leg without a footfall in the cycle (held up, or in contact throughout, as an
  injured leg): ``three-legged``; more than one: ``irregular``
- fore pair and hind pair each in phase: ``pronk`` if the pairs are also in phase, else ``bound``
- diagonals in phase (RF with LH, LF with RH) and the hind pair half a cycle apart: ``trot``
- ipsilateral pairs in phase (LF with LH, RF with RH), hind pair half apart: ``pace``
- hind pair half apart, fore pair half apart (four-beat symmetrical gaits): by the lag of LF
  after LH, Hildebrand's lateral sequence below 0.5 and diagonal sequence above; with mean duty
  factor >= 0.5 ``walk`` (lateral sequence) or ``diagonal walk``, below 0.5 ``amble``
- anything else (hind pair neither in phase nor half apart): ``gallop``
Hexapods (LF LM LH RF RM RH): ``tripod`` when LF, RM, LH are in phase, RF, LM, RH are in phase
and the two triples half apart; ``wave`` when no two legs are in phase and the mean duty factor
is >= 0.75; else ``irregular``. Other leg sets: ``irregular``.
Consecutive cycles with the same label form a segment.
"""

import dataclasses

import numpy as np

from legbot.analysis.frames import log_frame_positions
from legbot.recording import channels

MIN_SPELL_S = 0.1  # s: shorter swing (then contact) spells are unloading or chatter, not steps
MIN_LIFT_M = 0.01  # m: a foot that rises less in a no-contact spell was unloaded, not lifted
ON_FRACTION, OFF_FRACTION = 0.2, 0.05  # of a foot's 90th-percentile force: contact on / off
IN_PHASE = 0.1  # cycles
HALF = 0.15  # cycles


@dataclasses.dataclass(frozen=True)
class Cycle:
    """One gait cycle: ``start``/``end`` s, per leg ``duty`` (0..1) and ``lag`` (0..1 or None)."""

    start: float
    end: float
    duty: dict
    lag: dict
    gait: str


def clean_contacts(t, contact, min_spell_s=MIN_SPELL_S):
    """``contact`` (bool array over times ``t``) with spells shorter than ``min_spell_s`` flipped."""
    contact = np.asarray(contact, dtype=bool).copy()
    for kind in (False, True):  # short no-contact spells first, then short contacts
        edges = np.flatnonzero(np.diff(contact.astype(int))) + 1
        bounds = np.concatenate(([0], edges, [len(contact)]))
        for a, b in zip(bounds[:-1], bounds[1:]):
            if contact[a] == kind and 0 < a and b < len(contact) and t[b - 1] - t[a] < min_spell_s:
                contact[a:b] = not kind
    return contact


def grounded_spells(t, contact, foot_t, foot_z, min_lift_m=MIN_LIFT_M):
    """``contact`` with the no-contact spells in which the foot (world heights ``foot_z`` at
    times ``foot_t``) stayed within ``min_lift_m`` of its height at the spell's ends set to contact."""
    contact = np.asarray(contact, dtype=bool).copy()
    foot_t, foot_z = np.asarray(foot_t, dtype=float), np.asarray(foot_z, dtype=float)
    if len(foot_t) < 2:
        return contact
    edges = np.flatnonzero(np.diff(contact.astype(int))) + 1
    bounds = np.concatenate(([0], edges, [len(contact)]))
    for a, b in zip(bounds[:-1], bounds[1:]):
        if contact[a] or a == 0 or b == len(contact):
            continue
        inside = (foot_t >= t[a]) & (foot_t <= t[b - 1])
        ends = np.interp([t[a], t[b - 1]], foot_t, foot_z)
        top = foot_z[inside].max() if inside.any() else ends.max()
        if top - ends.max() < min_lift_m:
            contact[a:b] = True
    return contact


def footfalls(t, contact):
    """Times (s) at which a foot touches down (no-contact -> contact) after a lift-off; the
    first contact of a robot dropped at the start is not a footfall."""
    contact = np.asarray(contact, dtype=bool)
    down = contact[1:] & ~contact[:-1]
    lifted = np.cumsum(~contact[1:] & contact[:-1]) > 0
    return np.asarray(t)[1:][down & lifted]


def _circular(a, b):
    """Circular distance between two phases (cycles)."""
    d = abs(a - b) % 1.0
    return min(d, 1.0 - d)


def label_quadruped(lag, duty):
    """Gait name from phase lags relative to LH and mean duty factor (rules in the module doc)."""
    missing = [leg for leg, v in lag.items() if v is None]
    if len(missing) == 1:
        return "three-legged"
    if missing:
        return "irregular"

    def inph(a, b):
        return _circular(lag[a], lag[b]) <= IN_PHASE

    def half(a, b):
        return abs(_circular(lag[a], lag[b]) - 0.5) <= HALF

    if inph("LF", "RF") and inph("LH", "RH"):
        return "pronk" if inph("LF", "LH") else "bound"
    if not half("LH", "RH"):
        return "gallop"
    if inph("RF", "LH") and inph("LF", "RH"):
        return "trot"
    if inph("LF", "LH") and inph("RF", "RH"):
        return "pace"
    if half("LF", "RF"):
        if duty < 0.5:
            return "amble"
        return "walk" if lag["LF"] < 0.5 else "diagonal walk"
    return "irregular"


def label_hexapod(lag, duty):
    """Gait name of a six-legged cycle (rules in the module doc)."""
    if any(v is None for v in lag.values()):
        return "irregular"
    names = list(lag)
    inph = {(a, b): _circular(lag[a], lag[b]) <= IN_PHASE for a in names for b in names}
    triples = (("LF", "RM", "LH"), ("RF", "LM", "RH"))
    if all(inph[(t[0], t[1])] and inph[(t[0], t[2])] for t in triples) and \
            abs(_circular(lag["LF"], lag["RF"]) - 0.5) <= HALF:
        return "tripod"
    if duty >= 0.75 and not any(inph[(a, b)] for a in names for b in names if a < b):
        return "wave"
    return "irregular"


def _labeller(legs):
    if set(legs) == {"LF", "RF", "LH", "RH"}:
        return label_quadruped
    if set(legs) == {"LF", "LM", "LH", "RF", "RM", "RH"}:
        return label_hexapod
    return lambda lag, duty: "irregular"


def stance_spells(t, contact):
    """[(touchdown s, lift-off s)] of a cleaned contact array over times ``t``."""
    contact = np.asarray(contact, dtype=bool)
    edges = np.flatnonzero(np.diff(contact.astype(int))) + 1
    bounds = np.concatenate(([0], edges, [len(contact)]))
    return [(float(t[a]), float(t[b - 1])) for a, b in zip(bounds[:-1], bounds[1:]) if contact[a]]


def _lag(times, t0, t1):
    """Phase lag (0..1) of the first of footfall ``times`` in the cycle t0..t1, else of one within
    IN_PHASE of a cycle of its ends (module docstring); None without either."""
    period = t1 - t0
    inside = times[(times >= t0) & (times < t1)]
    if len(inside):
        return float((inside[0] - t0) / period)
    near = times[(times >= t0 - IN_PHASE * period) & (times < t1 + IN_PHASE * period)]
    return float(((near[0] - t0) / period) % 1.0) if len(near) else None


def cycles(t, contacts, heights=None):
    """Cycles of a run from ``contacts``: leg -> bool array over times ``t`` (cleaned here);
    ``heights``: leg -> (times, world z) of its foot, when known (see grounded_spells)."""
    t = np.asarray(t, dtype=float)
    clean = {leg: clean_contacts(t, c) for leg, c in contacts.items()}
    for leg, (foot_t, foot_z) in (heights or {}).items():
        if leg in clean:
            clean[leg] = grounded_spells(t, clean[leg], foot_t, foot_z)
    falls = {leg: footfalls(t, c) for leg, c in clean.items()}
    most = max(len(f) for f in falls.values())
    reference = "LH" if "LH" in clean and 2 * len(falls["LH"]) >= most else max(falls, key=lambda leg: len(falls[leg]))
    label = _labeller(list(clean))
    out = []
    starts = falls[reference]
    for t0, t1 in zip(starts[:-1], starts[1:]):
        inside = (t >= t0) & (t < t1)
        duty = {leg: float(c[inside].mean()) for leg, c in clean.items()}
        lag = {leg: _lag(times, t0, t1) for leg, times in falls.items()}
        out.append(Cycle(float(t0), float(t1), duty, lag, label(lag, float(np.mean(list(duty.values()))))))
    return reference, out


def _mean_lag(values):
    """Circular mean of phases (cycles) in 0..1, or None."""
    values = [v for v in values if v is not None]
    if not values:
        return None
    angle = np.angle(np.mean(np.exp(2j * np.pi * np.array(values))))
    return float((angle / (2 * np.pi)) % 1.0)


def segments(run_cycles):
    """Consecutive cycles with one gait merged: dicts {gait, start, end, n_cycles, duty_factor,
    duty_factors {leg}, phase_lags {leg}}."""
    out, group = [], []
    for cycle in list(run_cycles) + [None]:
        if group and (cycle is None or cycle.gait != group[-1].gait):
            legs = list(group[0].duty)
            duties = {leg: float(np.mean([c.duty[leg] for c in group])) for leg in legs}
            out.append({"gait": group[0].gait, "start": group[0].start, "end": group[-1].end,
                        "n_cycles": len(group), "duty_factor": float(np.mean(list(duties.values()))),
                        "duty_factors": duties,
                        "phase_lags": {leg: _mean_lag([c.lag[leg] for c in group]) for leg in legs}})
            group = []
        if cycle is not None:
            group.append(cycle)
    return out


def hysteresis_contact(force, on_fraction=ON_FRACTION, off_fraction=OFF_FRACTION):
    """Contact from a foot's normal force (N) with a Schmitt trigger: on above ``on_fraction``
    of its 90th-percentile force, off below ``off_fraction`` of it (a lightly loaded foot whose
    force hovers at the sensor's own threshold does not flicker)."""
    force = np.asarray(force, dtype=float)
    loaded = float(np.percentile(force, 90)) if len(force) else 0.0
    on, off = on_fraction * loaded, off_fraction * loaded
    contact = np.zeros(len(force), dtype=bool)
    state = False
    for i, f in enumerate(force):
        state = f > on if not state else f > off
        contact[i] = state
    return contact


def foot_heights(log, links):
    """leg -> (times s, world z m) of each foot link in ``links`` (leg -> link) that the log's
    /tf_static + /tf tree resolves."""
    found = log_frame_positions(log, sorted(links.values()))
    return {leg: (found[link][0], found[link][1][:, 2]) for leg, link in links.items() if link in found}


def contact_series(log):
    """(t, leg -> bool array, leg -> foot link) from the first foot_contact sensor of the log's
    scenario (its forces through hysteresis_contact); None without one."""
    scenario = log.scenario()
    names = [s.get("name") for s in scenario.get("sensors", []) if s.get("type") == "foot_contact"]
    if not names:
        return None
    topic = channels.SENSOR_VALUES.topic_for(names[0])
    times, forces = [], []
    for _, t, payload in log.messages([topic]):
        times.append(t)
        forces.append(payload["force"])
    if len(times) < 2:
        return None
    links = list(forces[0])
    legs = {link: link[:-len("_foot")] if link.endswith("_foot") else link for link in links}
    return (np.array(times), {legs[link]: hysteresis_contact([f[link] for f in forces]) for link in links},
            {legs[link]: link for link in links})


def analyze_gaits(log):
    """The ``gaits`` key of `legbot analyze --json`: {reference_leg, rules, segments, cycles,
    stance (leg -> [[touchdown, lift-off] s])}, or None when the log has no foot contacts."""
    series = contact_series(log)
    if series is None:
        return None
    t, contacts, links = series
    heights = foot_heights(log, links)
    reference, run_cycles = cycles(t, contacts, heights)
    return {"reference_leg": reference, "rules": "legbot.analysis.gaits (module docstring)",
            "segments": segments(run_cycles), "cycles": [dataclasses.asdict(c) for c in run_cycles],
            "stance": {leg: stance_spells(t, _cleaned(t, c, heights.get(leg))) for leg, c in contacts.items()}}


def _cleaned(t, contact, height):
    """One leg's contact as cycles() cleans it."""
    clean = clean_contacts(t, contact)
    return grounded_spells(t, clean, *height) if height is not None else clean
