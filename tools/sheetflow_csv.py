"""Reading sheetflow's CSV outputs in the plotting tools: one header row, '#' lines are metadata."""
import numpy as np


def read_csv(path, text_columns=False):
    """The file as a numpy record array (names from the header). text_columns: keep string columns."""
    with open(path) as f:
        lines = [line for line in f if not line.startswith("#")]
    if text_columns:
        return np.atleast_1d(np.genfromtxt(lines, delimiter=",", names=True, dtype=None, encoding=None))
    return np.atleast_1d(np.genfromtxt(lines, delimiter=",", names=True))
