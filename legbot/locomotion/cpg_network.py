"""The AQuRo CPG: four Matsuoka rhythm-generator (RG) neurons with force, swing and
nociceptor-gated feedback (paper eqs 1-5) and the PF spike that starts each leg's swing (eqs 6-7).

Pure numpy, no physics: ``CpgNetwork.step(s_stim, force, swing, injured)`` advances the network
by its own time step (Table 6: 0.01 s) and returns which legs spiked.

Readings of the OCR'd text (aquro-cat-cpg-ddgng.txt), where it is ambiguous:
- Eq 1 prints "(v_i - x_i - sum w y_j + alpha_i - b v_i)". The leading v_i is read as an OCR
  duplicate: this is Matsuoka's oscillator, tau dx/dt = -x - sum w y + alpha - b v, whose
  oscillation conditions 1 + tau/T < w < 1 + b hold for Table 6's w = 2.431, b = 1.5, tau/T = 1/12.
- Eq 3 prints every afferent term with the factor N_j: "w_FR,ij F_i N_j", "G_STIM,A (S_i)
  (w_SR,ij N_j)", "G_STIM,B (S_i) w_NS,ij N_j". Were N_j 0 for a sound leg (1 only when
  injured), a healthy robot would get no feedback at all, against the text ("feeding
  proprioceptive signals representing the leg's force exertion and swing phase back to the RG
  ... This feedback is reduced by the second feedback mechanism, when legs are injured"). So
  N_j is read as the nociceptor's gate on leg j's afferents: 1 for a sound leg, 0 once it is
  injured ("a nociceptor neuron in the injured leg sends a signal to modify the effects of that
  same leg's other sensory signals"), and the three terms all act on a healthy robot.
  Table 5 makes the afferents the SENDING leg's ("the force afferent (F_i) and the swing-phase
  afferent (S_i) of the ith leg to the jth RG neuron"), so RG i receives from each sound leg j
  w_FR,ij F_j + G_STIM,A w_SR,ij S_j + G_STIM,B w_NS,ij S_j: the swing afferent reaches the RG
  through two weight matrices, W_SR gated by G_STIM,A (eq 4, a sigmoid that switches on near
  S_STIM 1.9) and W_NS gated by G_STIM,B (eq 5, a bell around S_STIM 2, half at 1.5 and 2.5).
  F_j is leg j's measured normal force as a fraction of the robot's weight; S_j is 1 while leg
  j's foot is off the ground.
- Eq 3, signs: the printed nesting "- sum(G_A ... - sum(G_B ...))" gives the W_SR term a minus
  and the W_NS term a plus. We read BOTH as excitatory (+): each gated swing term then pulls
  the receiving leg into phase with the sending one. With the printed minus on W_SR the
  diagonals never pair and the idealised network walks again at S_STIM 3 instead of trotting
  (tests/test_cpg_network.py): the paper's trot would not emerge.
- W_RG row 4 prints (2.431, 1.23, 2.431, 0.00); the other three rows have 1.32 in that place,
  so 1.32 is used (DIGEST: "probably 1.32 by symmetry").
- Eq 7 prints h(t) = (gamma h(t-1) - R) / (gamma h(t-1)) if P(t-1) = 1: read as the spike's
  refractory reference h(t) = gamma h(t-1) - R after a spike and gamma h(t-1) otherwise.
- Legs 1-4 of the matrices: the paper does not name its order. We read them as LF, LH, RH, RF
  (round the body), the order in which the printed weights give the paper's sequence along its
  ramp (walk, amble, pace, symmetrical walk, trot): W_NS's two large weights make legs 1-2 and
  4-3 (the ipsilateral pairs) follow each other's swing, so while G_STIM,B is high and
  G_STIM,A still low (S_STIM ~1.2-1.9) the legs pace; W_SR's two large weights pair legs 3-1 and
  2-4 (the diagonals), so once G_STIM,A is up (S_STIM > ~2.2) they trot; between the two, and
  below S_STIM ~1.2 where both gains are small, the network steps a four-beat diagonal-sequence
  walk. (Read as LF, RH, LH, RF the same weights give walk, trot, pace:
  the paper's gaits in another order.)

What S_STIM changes (measured with an idealised body, tests/test_cpg_network.py): the rhythm
(eqs 1-2 scale time by tau_f S_STIM, the period ~9.5 s / S_STIM without feedback; the excitatory
swing feedback holds it at ~2-2.5 s from S_STIM 2 on) and the phases (walk, pace, walk, trot as
above). The duty factor does not fall below 0.5 (no amble): each spike starts one swing whose
length the controller sets (legbot/methods/cpg.py).
"""

import dataclasses
import math

import numpy as np

LEG_ORDER = ("LF", "LH", "RH", "RF")  # the paper's legs 1-4 (our reading, see above)

# Table 6 weight matrices, row i = receiving RG neuron, column j = sending leg.
W_RG = np.array([[0.00, 2.431, 1.32, 2.431],
                 [1.32, 0.00, 2.431, 2.431],
                 [2.431, 2.431, 0.00, 1.32],
                 [2.431, 1.32, 2.431, 0.00]])  # row 4 col 2: printed 1.23, read 1.32 (see above)
W_FR = np.array([[0.00, 1.002, 0.960, 1.023],
                 [0.960, 0.00, 1.023, 1.002],
                 [1.002, 1.023, 0.00, 0.960],
                 [1.023, 0.960, 1.002, 0.00]])
W_SR = np.array([[0.00, 0.00, 2.059, 0.00],
                 [0.02, 0.00, 0.00, 0.00],
                 [0.00, 0.00, 0.00, 0.02],
                 [0.00, 1.987, 0.00, 0.00]])
W_NS = np.array([[0.00, 0.001, 0.00, 0.01],
                 [1.875, 0.00, 0.00, 0.00],
                 [0.00, 0.00, 0.00, 1.94],
                 [0.00, 0.00, 0.001, 0.00]])


@dataclasses.dataclass(frozen=True)
class CpgConstants:
    """Table 6: tau, T, b, tau_f, the time step (s), alpha_i0, gamma_ref, q and R; the sign of
    eq 3's swing afferent."""

    tau: float = 1.0
    T: float = 12.0
    b: float = 1.5
    tau_f: float = 3.0
    dt: float = 0.01
    alpha0: float = 1.0
    gamma_ref: float = 0.98
    q: float = 0.5
    R: float = 30.0
    swing_sign: float = 1.0  # eq 3's W_SR swing term: +1 our reading, -1 as printed (module docstring)


def gain_a(s_stim):
    """G_STIM,A, the swing-feedback gain (eq 4)."""
    return 3.0 / (1.0 + math.exp(-8.0 * s_stim + 15.0))


def gain_b(s_stim):
    """G_STIM,B, the nociceptor-feedback gain (eq 5)."""
    return 2.0 * math.exp(math.log(0.5) * (2.0 * s_stim - 4.0) ** 2)


class CpgNetwork:
    """Four RG neurons (eqs 1-3) and their PF spike generators (eqs 6-7).

    ``x``, ``v``: inner states and self-adaptation; ``h``: the spike reference h_ref of eq 7.
    The initial state is seeded from ``seed`` (a small asymmetry starts the rhythm).
    """

    def __init__(self, constants=CpgConstants(), seed=0):
        self.c = constants
        rng = np.random.default_rng(seed)
        self.x = rng.uniform(0.0, 0.1, 4)
        self.v = np.zeros(4)
        self.h = np.zeros(4)
        self.spiking = np.zeros(4, dtype=bool)

    @property
    def y(self):
        """RG outputs y_i = max(x_i, 0) (Table 5)."""
        return np.maximum(self.x, 0.0)

    def alpha(self, s_stim, force, swing, injured):
        """Sensory input alpha_i of each RG neuron (eq 3, read as in the module docstring): the
        force and swing afferents of every sound leg j, the swing through W_SR and W_NS."""
        sound = 1.0 - injured  # eq 3's nociceptor gate N_j on leg j's afferents
        swing_a = self.c.swing_sign * gain_a(s_stim) * (W_SR @ (swing * sound))  # eq 4 gain
        return self.c.alpha0 + W_FR @ (force * sound) + swing_a + gain_b(s_stim) * (W_NS @ (swing * sound))  # eq 5

    def step(self, s_stim, force, swing, injured):
        """Advance one CPG time step; returns a bool array: legs whose PF spike starts now.

        ``force``: (4,) normal force per leg / robot weight; ``swing``: (4,) 1 where the leg is
        in its swing phase; ``injured``: (4,) nociceptor N_j, 1 for an injured leg.
        """
        c = self.c
        force, swing, injured = (np.asarray(a, dtype=float) for a in (force, swing, injured))
        rate = c.tau_f * s_stim * c.dt
        y = self.y
        dx = (-self.x - W_RG @ y + self.alpha(s_stim, force, swing, injured) - c.b * self.v) * rate / c.tau  # eq 1
        dv = (y - self.v) * rate / c.T  # eq 2
        self.x = self.x + dx
        self.v = self.v + dv
        self.h = c.gamma_ref * self.h - np.where(self.spiking, c.R, 0.0)  # eq 7
        spikes = (self.y + self.h) > c.q  # eq 6
        self.spiking = spikes
        return spikes
