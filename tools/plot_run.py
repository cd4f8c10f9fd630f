#!/usr/bin/env python3
"""Standard figures of a `sheetflow run` folder (docs/PLOTS.md).

timeseries.png  kinetic energy, contacts per mobile body and largest overlap against time (timeseries.csv);
bed.png         a vertical cut through the final bed at mid-span, grains coloured by speed (final_state.csv);
fluid.png       for a run with a fluid, by tools/plot_fluid.py (fluid_series.csv, fluid_profiles.csv).

Reads only the run's documented files, finished (NAME) or unfinished (NAME.partial: the rows written so far),
and writes the figures into the same folder; prints "plot: PATH" for each. A figure whose input is missing is
skipped with a note on stderr.

Usage: python3 tools/plot_run.py RUN_DIR [--only timeseries|bed|fluid]
"""
import argparse
import os

from sheetflow_csv import (BLACK, BLUE, ONE_COLUMN, TWO_COLUMN, VERMILION, is_partial, label_panels, note,
                           read_csv, read_metadata, result_path, run_title, save_figure, use_style)

use_style()
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.collections import PatchCollection  # noqa: E402
from matplotlib.patches import Circle  # noqa: E402

FIGURES = ("timeseries", "bed", "fluid")


def quat_rotate(q, v):
    w, x, y, z = q
    u = np.array([x, y, z])
    t = 2.0 * np.cross(u, v)
    return v + w * t + np.cross(u, t)


def balls_of(body):
    """Ball centres and radii of one body of final_state.csv (mirrors SPEC section 1 geometry)."""
    r1, r2, g2 = body["r1_m"], body["r2_m"], body["gamma2_rad"]
    centre = np.array([body["x_m"], body["y_m"], body["z_m"]])
    if g2 == 0.0:
        return [(centre, r1)]
    g1 = np.arcsin(r2 / r1 * np.sin(g2))
    c1, c2 = -r1 * np.cos(g1), -r2 * np.cos(g2)
    v1 = np.pi / 3 * r1**3 * (2 + 3 * np.cos(g1) - np.cos(g1) ** 3)
    v2 = np.pi / 3 * r2**3 * (2 - 3 * np.cos(g2) + np.cos(g2) ** 3)
    z1 = -np.pi * r1**4 / v1 * (0.25 + 2 / 3 * np.cos(g1) + 0.5 * np.cos(g1) ** 2 - np.cos(g1) ** 4 / 12)
    z2 = np.pi * r2**4 / v2 * (0.25 - 2 / 3 * np.cos(g2) + 0.5 * np.cos(g2) ** 2 - np.cos(g2) ** 4 / 12)
    zcm = (v1 * z1 + v2 * z2) / (v1 + v2)
    q = (body["qw"], body["qx"], body["qy"], body["qz"])
    return [(centre + quat_rotate(q, np.array([0, 0, c - zcm])), r) for c, r in ((c1, r1), (c2, r2))]


def plot_timeseries(run, path):
    ts = read_csv(path)
    if ts.size == 0:
        note(f"timeseries.png skipped: {path} holds no rows yet")
        return None
    t = ts["time_s"]
    if not np.any(ts["kinetic_translational_J"] + ts["kinetic_rotational_J"] > 0) and not np.any(ts["contacts"] > 0):
        note("timeseries.png skipped: no grain moves or touches another in this run (a fluid-only column?)")
        return None
    fig, ax = plt.subplots(3, 1, figsize=(ONE_COLUMN * 1.6, 6.0), sharex=True)
    kt, kr = ts["kinetic_translational_J"], ts["kinetic_rotational_J"]
    total = kt + kr
    ax[0].semilogy(t, total, color=BLACK, label="total")
    ax[0].semilogy(t, kt, color=BLUE, ls="--", label="translational")
    ax[0].semilogy(t, kr, color=VERMILION, ls=":", label="rotational")
    positive = total[total > 0]
    if positive.size:
        # Ten decades below the largest energy: a bed at rest (or t = 0) would otherwise stretch the axis to 1e-30.
        ax[0].set_ylim(max(positive.min(), positive.max() * 1e-10) / 2, positive.max() * 2)
    ax[0].set_ylabel("kinetic energy (J)")
    ax[0].legend(loc="best", ncol=3)
    ax[1].plot(t, ts["contacts_per_mobile_body"], color=BLUE)
    ax[1].set_ylabel("contacts per\nmobile body")
    ax[1].set_ylim(bottom=0)
    ax[2].plot(t, 100 * ts["max_overlap_over_d"], color=BLUE)
    ax[2].set_ylabel("largest overlap\n(% of diameter)")
    ax[2].set_ylim(bottom=0)
    ax[2].set_xlabel("time t (s)")
    ax[2].set_xlim(t.min(), t.max() if t.max() > t.min() else t.min() + 1)
    label_panels(ax)
    title = run_title(run) + (f"\n(unfinished run: up to t = {t.max():.3g} s)" if is_partial(path) else "")
    return save_figure(fig, os.path.join(run, "timeseries.png"), title=title)


def plot_bed(run, path):
    state = read_csv(path)
    if state.size == 0 or "x_m" not in (state.dtype.names or ()):
        note(f"bed.png skipped: {path} holds no bodies")
        return None
    meta = read_metadata(path)
    if "box_lo_m" in meta and "box_hi_m" in meta:
        lo = np.array([float(v) for v in meta["box_lo_m"]])
        hi = np.array([float(v) for v in meta["box_hi_m"]])
    else:
        lo = np.array([state["x_m"].min(), state["y_m"].min(), 0.0])
        hi = np.array([state["x_m"].max(), state["y_m"].max(), state["z_m"].max()])
    length_x = hi[0] - lo[0]
    # A vertical cut near mid-span: each ball shows its cross-section with the plane y = y_mid (periodic in y).
    # The plane goes through the centres of the row of fixed balls nearest mid-span, so that the base shows whole
    # (a plane between two rows would miss them).
    y_mid = 0.5 * (lo[1] + hi[1])
    if np.any(state["frozen"] == 1):
        fixed_y = state["y_m"][state["frozen"] == 1]
        y_mid = fixed_y[np.argmin(np.abs(fixed_y - y_mid))]
    length_y = hi[1] - lo[1]
    speed = np.sqrt(state["vx_m_per_s"] ** 2 + state["vy_m_per_s"] ** 2 + state["vz_m_per_s"] ** 2)
    fixed, mobile, mobile_speed, top = [], [], [], 0.0
    for body, s in zip(state, speed):
        for c, r in balls_of(body):
            dy = (c[1] - y_mid + 0.5 * length_y) % length_y - 0.5 * length_y if length_y > 0 else c[1] - y_mid
            if abs(dy) >= r:
                continue
            rc = np.sqrt(r * r - dy * dy)
            x = lo[0] + (c[0] - lo[0]) % length_x if length_x > 0 else c[0]
            # A ball across a periodic side is drawn on both sides.
            for shift in (-length_x, 0.0, length_x):
                if lo[0] - rc < x + shift < hi[0] + rc:
                    disc = Circle((1e3 * (x + shift), 1e3 * c[2]), 1e3 * rc)
                    if body["frozen"]:
                        fixed.append(disc)
                    else:
                        mobile.append(disc)
                        mobile_speed.append(s)
            top = max(top, c[2] + rc)
    width = TWO_COLUMN * 0.8
    aspect = (1.05 * top - lo[2]) / length_x if length_x > 0 else 1.0
    fig, ax = plt.subplots(figsize=(width, min(8.0, max(2.4, 0.85 * width * aspect + 0.9))))
    ax.add_collection(PatchCollection(fixed, facecolor="0.6", edgecolor="0.35", linewidth=0.3))
    if mobile:
        pc = PatchCollection(mobile, cmap="viridis", edgecolor="k", linewidth=0.25)
        pc.set_array(np.array(mobile_speed))
        pc.set_clim(0, max(max(mobile_speed), 1e-12))
        ax.add_collection(pc)
        from mpl_toolkits.axes_grid1 import make_axes_locatable

        cax = make_axes_locatable(ax).append_axes("right", size="2.5%", pad=0.08)
        cax.grid(False)
        fig.colorbar(pc, cax=cax, label="grain speed |v| (m/s)")
    ax.set_xlim(1e3 * lo[0], 1e3 * hi[0])
    ax.set_ylim(1e3 * lo[2], 1e3 * max(1.05 * top, lo[2] + 1e-4))
    ax.set_aspect("equal")
    ax.grid(False)
    ax.set_xlabel("x (mm)")
    ax.set_ylabel("height z (mm)")
    meta_t = meta.get("time_s", [None])[0]
    when = f"t = {float(meta_t):.3g} s" if meta_t is not None else "final state"
    ax.set_title(f"{run_title(run)}\nbed at {when}, cut by the plane y = {1e3 * y_mid:.3g} mm (grey: fixed balls)")
    return save_figure(fig, os.path.join(run, "bed.png"))


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("run_dir")
    parser.add_argument("--only", choices=FIGURES, help="draw one figure")
    args = parser.parse_args()
    run = args.run_dir
    wanted = (args.only,) if args.only else FIGURES
    outs = []
    if "timeseries" in wanted:
        path = result_path(run, "timeseries.csv")
        if path:
            outs.append(plot_timeseries(run, path))
        else:
            note("timeseries.png skipped: no timeseries.csv")
    if "bed" in wanted:
        path = result_path(run, "final_state.csv")
        if path:
            outs.append(plot_bed(run, path))
        else:
            note("bed.png skipped: no final_state.csv (the run has not finished)")
    if "fluid" in wanted and (result_path(run, "fluid_series.csv") or result_path(run, "fluid_profiles.csv")):
        from plot_fluid import plot_fluid

        outs.append(plot_fluid(run))
    for out in outs:
        if out:
            print("plot:", out)


if __name__ == "__main__":
    main()
