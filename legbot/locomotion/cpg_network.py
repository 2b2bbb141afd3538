"""The AQuRo CPG: four Matsuoka rhythm-generator (RG) neurons with force, swing and
nociceptor feedback (paper eqs 1-5) and the PF spike that starts each leg's swing (eqs 6-7).

Pure numpy, no physics: ``CpgNetwork.step(s_stim, force, swing, injured)`` advances the network
by its own time step (Table 6: 0.01 s) and returns which legs spiked. Legs 1-4 of the paper's
matrices are taken as LF, RH, LH, RF. The paper does not name its order; this is the order in
which the printed weights produce the gait it reports at low speed, a lateral-sequence walk
(LH, LF, RH, RF a quarter cycle apart): the network alone steps its legs in the order 1, 2, 4, 3.
(Read as LF, RF, LH, RH the same network would step LH, LF, RF, RH, which is no symmetrical
gait.) With this order the nociceptor weights couple the diagonal pairs.

Readings of the OCR'd text (aquro-cat-cpg-ddgng.txt), where it is ambiguous:
- Eq 1 prints "(v_i - x_i - sum w y_j + alpha_i - b v_i)". The leading v_i is read as an OCR
  duplicate: this is Matsuoka's oscillator, tau dx/dt = -x - sum w y + alpha - b v, whose
  oscillation conditions 1 + tau/T < w < 1 + b hold for Table 6's w = 2.431, b = 1.5, tau/T = 1/12.
- Eq 3: the afferents of a healthy leg j reach RG i as w_FR,ij F_j (1 - N_j) and
  G_A w_SR,ij S_j (1 - N_j); an injured leg (nociceptor N_j = 1) sends + G_B S_i w_NS,ij
  instead: the nociceptor term is read as printed, "G_STIM,B(S_i) w_NS,ij N_j", i.e. gated by
  the RECEIVING leg i's swing S_i, so that it shapes the swing bursts of the legs that still
  step. (A tonic G_B w_NS,ij N_j, S_i dropped, holds LH on when RF is injured and stops RH for
  1.5 <= S_STIM <= 2.5; gated, all three legs step at every S_STIM, tests/test_cpg_network.py.)
  The printed "w_FR,ij F_i N_j" is read as F_j gated by leg j's (healthy) state, because the
  text says the nociceptor "modif[ies] the effects of that same leg's other sensory signals".
  F_j is leg j's measured normal force as a fraction of the robot's weight; S_j is 1 while
  leg j's foot is off the ground.
- Eq 3, signs: the printed nesting "- sum(G_A w_SR N_j - sum(G_B w_NS N_j))" gives the swing
  term a minus and the nociceptor term a plus. We read BOTH as excitatory (+). With the printed
  minus the swing afferent only slows the ring and the network walks the same lateral sequence
  at every S_STIM (checked with an idealised body, tests/test_cpg_network.py): S_STIM could then
  change nothing but the frequency, against the paper's central claim that one stimulus yields
  walk, amble, pace and trot. With a plus, the swing of LH excites LF and that of RH excites RF
  (the two large w_SR), so once G_STIM,A switches on (eq 4, S_STIM ~ 1.6-2) each fore leg is
  pulled into phase with its ipsilateral hind leg: the lateral-sequence walk turns into a pace
  without any other change. (With a minus on the nociceptor, injuring leg 1 or 4 stops the whole
  network for 1.5 <= S_STIM <= 2.5.)
- W_RG row 4 prints (2.431, 1.23, 2.431, 0.00); the other three rows have 1.32 in that place,
  so 1.32 is used (DIGEST: "probably 1.32 by symmetry").
- Eq 7 prints h(t) = (gamma h(t-1) - R) / (gamma h(t-1)) if P(t-1) = 1: read as the spike's
  refractory reference h(t) = gamma h(t-1) - R after a spike and gamma h(t-1) otherwise.

What S_STIM can change in healthy legs (measured with an idealised body, tests/test_cpg_network.py):
- the rhythm: eqs 1-2 scale time by tau_f S_STIM, so without feedback the period is ~9.5 s / S_STIM;
  once G_STIM,A switches on (S_STIM ~ 1.9) the excitatory swing term (up to 3 x 2.059 on alpha)
  drives the bursts to y ~ 6, and the period stops following 1 / S_STIM: 1.8-2.8 s for
  S_STIM 2-4, longer the longer the swing (at S_STIM 3: 1.8 s with 0.4 s swings, 2.5 s with 1.0 s);
- the phases: W_SR's large weights pair legs 1-3 and 2-4 and W_RG's strongest inhibition pairs
  1-4 and 2-3, so the feedback can form one two-beat gait only. With our order it is a pace;
  read as LH, LF, RF, RH the same network walks in lateral sequence and then trots. No order of
  the legs gives both a pace and a trot on one ramp; the paper's fourth gait is not in eqs 1-5 as
  printed for healthy legs (G_STIM,B only acts through the nociceptor of an injured leg).
"""

import dataclasses
import math

import numpy as np

LEG_ORDER = ("LF", "RH", "LH", "RF")  # the paper's legs 1-4 (our reading, see above)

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
    swing_sign: float = 1.0  # eq 3's swing term: +1 our reading, -1 as printed (module docstring)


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
        """Sensory input alpha_i of each RG neuron (eq 3, signs read as in the module docstring)."""
        healthy = 1.0 - injured
        swing_term = self.c.swing_sign * gain_a(s_stim) * (W_SR @ (swing * healthy))
        return self.c.alpha0 + W_FR @ (force * healthy) + swing_term + gain_b(s_stim) * swing * (W_NS @ injured)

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
