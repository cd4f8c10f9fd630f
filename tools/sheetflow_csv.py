"""Helpers of the plotting tools: finding and reading sheetflow's CSV outputs (one header row, '#' lines are
metadata), finished (NAME) or still growing (NAME.partial), and one figure style for every script.

A run that is still going, or was killed, leaves NAME.partial instead of NAME; its last line may be torn (cut
mid-row). read_csv keeps only whole rows: a last line without its newline, or any row whose number of fields is
not the header's, is dropped.
"""
import os
import sys

import numpy as np

# Okabe & Ito (2008) colour-blind-safe palette; black first for reference curves.
BLACK, ORANGE, SKY_BLUE, GREEN, YELLOW, BLUE, VERMILION, PURPLE = (
    "#000000", "#E69F00", "#56B4E9", "#009E73", "#F0E442", "#0072B2", "#D55E00", "#CC79A7")
CYCLE = [BLUE, VERMILION, GREEN, ORANGE, PURPLE, SKY_BLUE, YELLOW]
# One colour per grain shape, the same in every figure.
SHAPE_COLOUR = {"spheres": BLUE, "composites": VERMILION}

# Figure widths (inches) of a two-column journal page: one column, and the full width.
ONE_COLUMN, TWO_COLUMN = 3.5, 7.2


def use_style():
    """Sets matplotlib up for print: Agg backend, 8-9 pt text at the figure's printed size, the colour-blind-safe
    cycle, light grids, 300 dpi files."""
    import matplotlib

    matplotlib.use("Agg")
    matplotlib.rcParams.update({
        "font.size": 9, "axes.titlesize": 9, "axes.labelsize": 9, "xtick.labelsize": 8, "ytick.labelsize": 8,
        "legend.fontsize": 8, "figure.titlesize": 10, "legend.frameon": False,
        "axes.prop_cycle": matplotlib.cycler(color=CYCLE), "lines.linewidth": 1.2, "lines.markersize": 4,
        "axes.grid": True, "grid.alpha": 0.3, "grid.linewidth": 0.5, "axes.linewidth": 0.6,
        "xtick.direction": "in", "ytick.direction": "in", "xtick.top": True, "ytick.right": True,
        "savefig.dpi": 300, "figure.dpi": 100, "mathtext.fontset": "dejavusans",
        "axes.formatter.useoffset": False, "axes.formatter.limits": (-4, 5),
    })


def result_path(run, name):
    """RUN/NAME if the run finished writing it, else RUN/NAME.partial if that exists, else None."""
    path = os.path.join(run, name)
    if os.path.isfile(path):
        return path
    if os.path.isfile(path + ".partial"):
        return path + ".partial"
    return None


def is_partial(path):
    return path is not None and path.endswith(".partial")


def note(message):
    """A remark for the user (stderr; stdout carries only the 'plot: PATH' lines)."""
    print(f"{os.path.basename(sys.argv[0])}: {message}", file=sys.stderr)


def read_metadata(path):
    """The '# key,value,...' lines of a file as {key: [values]} (e.g. box_lo_m of final_state.csv)."""
    meta = {}
    with open(path) as f:
        for line in f:
            if not line.startswith("#"):
                break
            cells = line[1:].strip().split(",")
            if len(cells) > 1:
                meta[cells[0]] = cells[1:]
    return meta


def read_csv(path, text_columns=False):
    """The file's whole rows as a numpy record array (names from the header; possibly empty).
    text_columns: keep string columns (else every column is float)."""
    with open(path) as f:
        text = f.read()
    lines = [line for line in text.split("\n") if line and not line.startswith("#")]
    if not text.endswith("\n") and lines:
        lines.pop()  # torn last row of a file still being written
    if not lines:
        raise ValueError(f"{path}: no header row")
    header, rows = lines[0], lines[1:]
    names = header.split(",")
    rows = [r for r in rows if r.count(",") == len(names) - 1]
    if not rows:
        return np.zeros(0, dtype=[(n, float) for n in names]).view(np.recarray)
    data = np.genfromtxt([header] + rows, delimiter=",", names=True, dtype=None if text_columns else float,
                         encoding=None)
    return np.atleast_1d(data)


def read_case(run):
    """The run's case.resolved.toml as a dict ({} if it is missing or unreadable)."""
    try:
        import tomllib

        with open(os.path.join(run, "case.resolved.toml"), "rb") as f:
            return tomllib.load(f)
    except (OSError, ValueError, ImportError):
        return {}


def run_title(run):
    """The case's title (case.resolved.toml), else the folder's name."""
    return read_case(run).get("title") or os.path.basename(os.path.normpath(run))


def label_panels(axes):
    """Letters (a), (b), ... above the top-left corner of each axes, for captions to refer to."""
    for letter, ax in zip("abcdefghijklmnopqrstuvwxyz", axes):
        ax.text(0.0, 1.02, f"({letter})", transform=ax.transAxes, ha="left", va="bottom", fontweight="bold")


def set_title(fig, title):
    """The figure's title, each line wrapped to the figure's width (about 14 characters per inch at 10 pt)."""
    import textwrap

    width = max(30, int(14 * fig.get_figwidth()))
    fig.suptitle("\n".join(textwrap.fill(line, width) for line in title.split("\n")))


def save_figure(fig, path, dpi=300, title=None):
    """Titles (optionally), lays out, writes and closes a figure; returns its path. A figure made with
    layout="constrained" keeps it (tight_layout cannot place colour bars shared by several axes)."""
    import matplotlib.pyplot as plt

    if title:
        set_title(fig, title)
    if fig.get_layout_engine() is None:
        fig.tight_layout()
    fig.savefig(path, dpi=dpi)
    plt.close(fig)
    return path
