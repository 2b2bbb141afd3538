"""The decision timeline of a run, from /controller/decisions: what the method chose and why.

A decision is ``{"t", "kind", ...}``; its label is the first of ``action``, ``primitive``,
``gait`` or ``leg`` it carries (the titan8 controller's actions A1-A4, a step planner's
primitives, a gait switch, a tactile leg's obstacle step), else none. Consecutive decisions of
the same kind and label are collapsed into one entry with a count, so a titan8 run reads
``A1x5 A2 A1x4``.
"""

import dataclasses

LABEL_KEYS = ("action", "primitive", "gait", "leg")


@dataclasses.dataclass(frozen=True)
class DecisionRun:
    """``count`` consecutive decisions of one ``kind`` and ``label`` from ``t`` to ``t_end`` (s);
    ``reason`` of the first one ("" when it gave none); ``reasons``: the distinct reasons."""

    t: float
    t_end: float
    kind: str
    label: str
    count: int
    reason: str
    reasons: tuple

    def to_json(self):
        """The JSON object of `legbot analyze --json`'s decisions.timeline."""
        return {"t": self.t, "t_end": self.t_end, "kind": self.kind, "label": self.label,
                "count": self.count, "reason": self.reason, "reasons": list(self.reasons)}


def label_of(decision):
    """The decision's label (see the module docstring), "" without one."""
    for key in LABEL_KEYS:
        value = decision.get(key)
        if value is not None:
            return str(value)
    return ""


def collapse(decisions):
    """DecisionRuns of ``decisions`` [(t s, dict)] in time order."""
    runs = []
    for t, decision in decisions:
        kind, label = str(decision.get("kind", "")), label_of(decision)
        reason = str(decision.get("reason") or "")
        last = runs[-1] if runs else None
        if last is not None and (last.kind, last.label) == (kind, label):
            reasons = last.reasons if not reason or reason in last.reasons else last.reasons + (reason,)
            runs[-1] = dataclasses.replace(last, t_end=t, count=last.count + 1, reasons=reasons)
        else:
            runs.append(DecisionRun(t, t, kind, label, 1, reason, (reason,) if reason else ()))
    return runs


def sequence(runs):
    """The run-length string of the labelled runs, e.g. "A1x5 A2 A1x4" ("" without labels)."""
    return " ".join(r.label if r.count == 1 else f"{r.label}x{r.count}" for r in runs if r.label)


def timeline_json(decisions):
    """{"count", "sequence", "timeline": [DecisionRun.to_json()]} of ``decisions`` [(t, dict)]."""
    runs = collapse(decisions)
    return {"count": len(decisions), "sequence": sequence(runs), "timeline": [r.to_json() for r in runs]}


def format_timeline(runs):
    """Lines "t s  kind  label xN  reason" of a timeline, one per DecisionRun."""
    lines = []
    for run in runs:
        span = f"{run.t:8.2f} s" if run.count == 1 else f"{run.t:8.2f}-{run.t_end:.2f} s"
        label = run.label + (f" x{run.count}" if run.count > 1 else "")
        why = "; ".join(run.reasons)
        lines.append(f"  {span:<20} {run.kind:<14} {label:<10} {why}".rstrip())
    return lines
