"""The "GRNN" longitudinal-error predictor of the tactile hexapod paper (PyTorch).

Section 2.6 and Fig. 8 of "Tactile sensing for obstacle overcoming" (the hexapod paper): at each
time step the robot's position and the planned position are the input; a ReLU layer embeds the
input into a 64-dimensional vector, a single LSTM cell of hidden size 64 carries the history,
and the network outputs the future longitudinal positional error. The paper trains it with
Adam, a starting learning rate of 0.001, for 50 epochs.

legbot predicts one longitudinal error for the body (legbot.learning.dataset defines the
inputs and the target), not one per leg as the paper states.
"""

from torch import nn

EMBEDDING = 64
HIDDEN = 64


class GRNN(nn.Module):
    """ReLU embedding Linear(n_inputs, embedding) + ReLU, LSTM(embedding, hidden), Linear(hidden, 1).

    ``forward(x)``: x (batch, time, n_inputs) of normalised features -> (batch, time)
    normalised predictions; causal, so the output at step k depends on steps <= k only.
    """

    def __init__(self, n_inputs, embedding=EMBEDDING, hidden=HIDDEN):
        super().__init__()
        self.n_inputs = n_inputs
        self.embedding = embedding
        self.hidden = hidden
        self.embed = nn.Sequential(nn.Linear(n_inputs, embedding), nn.ReLU())
        self.lstm = nn.LSTM(embedding, hidden, batch_first=True)
        self.head = nn.Linear(hidden, 1)

    def forward(self, x):
        """(batch, time, n_inputs) -> (batch, time)."""
        out, _ = self.lstm(self.embed(x))
        return self.head(out).squeeze(-1)

    def config(self):
        """The constructor arguments, for rebuilding the module before loading a state dict."""
        return {"n_inputs": self.n_inputs, "embedding": self.embedding, "hidden": self.hidden}

