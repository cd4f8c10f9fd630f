"""Helpers of the plotting tools: reading sheetflow's CSV outputs (one header row, '#' lines are metadata) and
saving figures."""
import numpy as np


def read_csv(path, text_columns=False):
    """The file as a numpy record array (names from the header). text_columns: keep string columns."""
    with open(path) as f:
        lines = [line for line in f if not line.startswith("#")]
    if text_columns:
        return np.atleast_1d(np.genfromtxt(lines, delimiter=",", names=True, dtype=None, encoding=None))
    return np.atleast_1d(np.genfromtxt(lines, delimiter=",", names=True))


def save_figure(fig, path, dpi=150, title=None):
    """Titles (optionally), lays out, writes and closes a figure; returns its path."""
    import matplotlib.pyplot as plt

    if title:
        fig.suptitle(title)
    fig.tight_layout()
    fig.savefig(path, dpi=dpi)
    plt.close(fig)
    return path
