"""The gait diagram of a run (AQuRo paper Fig. 12 style): one bar row per leg, dark while the
foot is on the ground, with the labelled gait segments along the top."""

GAIT_COLOURS = {"walk": "tab:blue", "diagonal walk": "tab:cyan", "amble": "tab:green", "pace": "tab:orange",
                "trot": "tab:red", "bound": "tab:purple", "pronk": "tab:pink", "gallop": "tab:brown",
                "tripod": "tab:olive", "wave": "tab:gray", "irregular": "lightgrey"}


def draw_gait_diagram(ax, gaits):
    """Draw ``gaits`` (the analyze ``gaits`` dict) on matplotlib axes ``ax``."""
    legs = list(gaits["stance"])
    for row, leg in enumerate(legs):
        spells = [(a, b - a) for a, b in gaits["stance"][leg]]
        ax.broken_barh(spells, (row - 0.35, 0.7), facecolors="black")
    for seg in gaits["segments"]:
        colour = GAIT_COLOURS.get(seg["gait"], "lightgrey")
        ax.axvspan(seg["start"], seg["end"], ymin=0.92, ymax=1.0, color=colour, alpha=0.8)
        if seg["n_cycles"] >= 2 or seg["end"] - seg["start"] > 2.0:
            ax.text((seg["start"] + seg["end"]) / 2, -0.45, seg["gait"], ha="center", va="bottom",
                    fontsize="small")
    ax.set_yticks(range(len(legs)), legs)
    ax.set_ylim(-0.9, len(legs) - 0.4)
    ax.invert_yaxis()
    ax.set_xlabel("simulation time (s)")
    ax.set_title("gait diagram: stance (black) per leg; gait segments on top")
