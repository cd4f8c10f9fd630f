#!/usr/bin/env python3
"""snapshot.png of a run folder holding snapshots.h5 (docs/PLOTS.md): one frame of the bed seen from the side.

Left: every ball projected onto the x-z plane as a circle of its radius, coloured by its body's speed |v| (m/s;
colour bar below), fixed bodies grey; balls nearer the viewer (smaller y) are drawn over farther ones. Right, if
the file has a /fluid group: the fluid velocity u(z) (bottom axis) and the solid fraction (top axis) of that
frame, on the same z axis as the side view. The title gives the frame's time (and U_inf with a fluid).

Periodic box: x is wrapped into the box [lo, hi) given by /box/lo and /box/hi if the file has them, else by
length_x_m of the [domain] table of the case stored in the file (root attribute case_toml), from x = 0; ball
centres may be stored wrapped or not. A ball across a side is drawn on both sides. Without either, x is drawn
unwrapped. The z axis runs from 0 to a
little above the highest ball (the fluid panel shares it, so it shows the column only up to there).

Reads RUN_DIR/snapshots.h5, or, while the run is going or after it was killed, snapshots.h5.partial (opened in
HDF5's single-writer/multiple-reader mode, h5py swmr=True). A frame is used only if every dataset read has it
(a frame being written may have reached some datasets and not others).

Usage: python3 tools/plot_snapshot.py RUN_DIR [--frame K]   (K from 0; negative from the end; default -1, last)
"""
import argparse
import os
import sys
import textwrap

from sheetflow_csv import BLUE, VERMILION, use_style

use_style()
import h5py  # noqa: E402
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.collections import PatchCollection  # noqa: E402
from matplotlib.patches import Circle  # noqa: E402


def text(value):
    return value.decode() if isinstance(value, bytes) else str(value)


def open_snapshots(run):
    """The open file and its path: snapshots.h5, else snapshots.h5.partial (SWMR)."""
    path = os.path.join(run, "snapshots.h5")
    if os.path.isfile(path):
        return h5py.File(path, "r"), path
    partial = path + ".partial"
    if os.path.isfile(partial):
        try:
            return h5py.File(partial, "r", libver="latest", swmr=True), partial
        except OSError:
            return h5py.File(partial, "r"), partial  # not written in SWMR mode: read as it is
    sys.exit(f"plot_snapshot.py: {run} holds no snapshots.h5 (nor snapshots.h5.partial)")


def box_x(f):
    """(x_lo, length_x) of the periodic box: from /box if present, else from the case's [domain]; or None."""
    if "box/lo" in f and "box/hi" in f:
        lo, hi = float(f["box/lo"][0]), float(f["box/hi"][0])
        if hi > lo:
            return lo, hi - lo
    try:
        import tomllib

        return 0.0, float(tomllib.loads(text(f.attrs["case_toml"]))["domain"]["length_x_m"])
    except (KeyError, ValueError, ImportError):
        return None


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("run_dir")
    parser.add_argument("--frame", type=int, default=-1, help="frame index (negative: from the end; default last)")
    args = parser.parse_args()
    f, path = open_snapshots(args.run_dir)
    u_inf = None
    with f:
        fluid = "fluid" in f
        frame_sets = ["time", "balls/position", "bodies/velocity"]
        if fluid:
            frame_sets += ["fluid/velocity", "fluid/solid_fraction"]
        frames = min(f[name].shape[0] for name in frame_sets)
        if frames == 0:
            sys.exit(f"plot_snapshot.py: {path} holds no complete frame yet")
        k = args.frame + frames if args.frame < 0 else args.frame
        if not 0 <= k < frames:
            sys.exit(f"plot_snapshot.py: --frame {args.frame} is out of range: {path} holds {frames} frames "
                     f"(0 to {frames - 1}, or -1 to -{frames})")
        t = float(f["time"][k])
        centres = f["balls/position"][k]
        radius = f["balls/radius"][:]
        body = f["balls/body"][:]
        speed = np.linalg.norm(f["bodies/velocity"][k], axis=1)[body]
        fixed = f["bodies/fixed"][:].astype(bool)[body]
        box = box_x(f)
        title = text(f.attrs.get("title", os.path.basename(os.path.normpath(args.run_dir))))
        if fluid:
            z_fluid = f["fluid/z"][:]
            u = f["fluid/velocity"][k]
            c = f["fluid/solid_fraction"][k]
            if "free_stream_velocity" in f["fluid"] and f["fluid/free_stream_velocity"].shape[0] > k:
                u_inf = float(f["fluid/free_stream_velocity"][k])

    length_x = box[1] if box else None
    x = centres[:, 0] if box is None else box[0] + np.mod(centres[:, 0] - box[0], box[1])
    y, z = centres[:, 1], centres[:, 2]
    x_lo, x_hi = (box[0], box[0] + box[1]) if box else ((x - radius).min(), (x + radius).max())
    z_top = 1.15 * (z + radius).max() if len(z) else 1e-3
    span_x = x_hi - x_lo

    # Axes placed in inches (constrained layout misplaces an equal-aspect axes with a colour bar): the side view
    # at equal scale in x and z, at most 7 in tall; the fluid panel 1.9 in wide beside it.
    aspect = z_top / span_x
    side_w = 4.6 if fluid else 4.3
    side_h = side_w * aspect
    if side_h > 7.0:
        side_w, side_h = 7.0 / aspect, 7.0
    left, gap, fluid_w, right = 0.6, 0.15, (1.9 if fluid else 0.0), 0.2
    chars = int(13 * (left + side_w + gap + fluid_w + right))
    heading = "\n".join(textwrap.fill(line, max(30, chars)) for line in (title, when_text(t, k, frames, u_inf, path)))
    lines = heading.count("\n") + 1
    bottom, colour_bar, top = 1.15, 0.1, 0.25 + 0.19 * lines + (0.45 if fluid else 0.25)
    width = left + side_w + (gap + fluid_w if fluid else 0.0) + right
    height = bottom + side_h + top
    fig = plt.figure(figsize=(width, height))
    ax = fig.add_axes([left / width, bottom / height, side_w / width, side_h / height])
    order = np.argsort(-y)  # far (large y) first, near last
    moving, moving_speed, still = [], [], []
    for n in order:
        for shift in ((0.0,) if length_x is None else (-length_x, 0.0, length_x)):
            xs = x[n] + shift
            if xs + radius[n] <= x_lo or xs - radius[n] >= x_hi:
                continue
            disc = Circle((1e3 * xs, 1e3 * z[n]), 1e3 * radius[n])
            if fixed[n]:
                still.append(disc)
            else:
                moving.append(disc)
                moving_speed.append(speed[n])
    ax.add_collection(PatchCollection(still, facecolor="0.65", edgecolor="0.35", linewidth=0.2))
    if moving:
        pc = PatchCollection(moving, cmap="viridis", edgecolor="k", linewidth=0.15)
        pc.set_array(np.array(moving_speed))
        pc.set_clim(0, max(np.max(moving_speed), 1e-12))
        ax.add_collection(pc)
        cax = fig.add_axes([left / width, 0.42 / height, side_w / width, colour_bar / height])
        cax.grid(False)
        fig.colorbar(pc, cax=cax, orientation="horizontal", label="grain speed |v| (m/s)")
    ax.set_xlim(1e3 * x_lo, 1e3 * x_hi)
    ax.set_ylim(0, 1e3 * z_top)
    ax.set_aspect("equal")
    ax.grid(False)
    ax.set_xlabel("x (mm)" + ("" if length_x else ", unwrapped"))
    ax.set_ylabel("height z (mm)")
    ax.set_title("side view along y (every ball; grey: fixed)")

    if fluid:
        a = fig.add_axes([(left + side_w + gap) / width, bottom / height, fluid_w / width, side_h / height], sharey=ax)
        keep = 1e3 * z_fluid <= 1e3 * z_top
        a.plot(u[keep], 1e3 * z_fluid[keep], color=BLUE, marker=".", ms=3)
        a.axvline(0, color="0.5", lw=0.5)
        a.margins(x=0.1)
        a.set_xlabel("fluid velocity u (m/s)", color=BLUE)
        a.tick_params(axis="x", colors=BLUE)
        a.tick_params(top=False)
        a.tick_params(axis="y", labelleft=False)
        upper = a.twiny()
        upper.grid(False)
        upper.plot(c[keep], 1e3 * z_fluid[keep], color=VERMILION, ls="--", marker=".", ms=3)
        upper.set_xlim(0, max(0.75, 1.05 * c[keep].max()) if keep.any() else 1)
        upper.set_xlabel("solid fraction (–)", color=VERMILION)
        upper.tick_params(axis="x", colors=VERMILION)
        a.set_ylim(0, 1e3 * z_top)

    fig.suptitle(heading, y=1 - 0.12 / height, va="top")
    out = os.path.join(args.run_dir, "snapshot.png")
    fig.savefig(out)
    plt.close(fig)
    print("plot:", out)


def when_text(t, k, frames, u_inf, path):
    when = f"t = {t:.4g} s (frame {k}; frames 0 to {frames - 1})"
    if u_inf is not None:
        when += f", U∞ = {u_inf:.3g} m/s"
    if path.endswith(".partial"):
        when += "; unfinished run"
    return when


if __name__ == "__main__":
    main()
