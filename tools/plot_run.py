#!/usr/bin/env python3
"""Standard figures of a run folder: energies, contacts and overlap against time; side view of the bed; and,
for a run with a fluid, fluid.png (tools/plot_fluid.py).

Reads only the run's documented files (timeseries.csv, final_state.csv, fluid_*.csv) and writes timeseries.png,
bed.png and fluid.png into the same folder. Usage: python3 tools/plot_run.py RUN_DIR
"""
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from sheetflow_csv import read_csv, save_figure  # noqa: E402
from matplotlib.collections import PatchCollection  # noqa: E402
from matplotlib.patches import Circle  # noqa: E402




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


def plot_timeseries(run, ts):
    t = ts["time_s"]
    fig, ax = plt.subplots(3, 1, figsize=(6.5, 7.5), sharex=True)
    ke = ts["kinetic_translational_J"] + ts["kinetic_rotational_J"]
    ax[0].semilogy(t, np.maximum(ts["kinetic_translational_J"], 1e-30), label="translational")
    ax[0].semilogy(t, np.maximum(ts["kinetic_rotational_J"], 1e-30), label="rotational")
    ax[0].semilogy(t, np.maximum(ke, 1e-30), "k", lw=0.8, label="total")
    ax[0].set_ylabel("kinetic energy (J)")
    ax[0].legend(frameon=False)
    ax[1].plot(t, ts["contacts_per_mobile_body"])
    ax[1].set_ylabel("contacts per mobile body")
    ax[2].plot(t, 100 * ts["max_overlap_over_d"])
    ax[2].set_ylabel("largest overlap (% of d)")
    ax[2].set_xlabel("time (s)")
    for a in ax:
        a.grid(alpha=0.3)
    return save_figure(fig, os.path.join(run, "timeseries.png"), 150, title=os.path.basename(os.path.normpath(run)))


def plot_bed(run, state):
    fig, ax = plt.subplots(figsize=(6.5, 5))
    mobile, fixed = [], []
    # A vertical cut through the middle of the span: each ball shows its cross-section in the plane y = y_mid.
    y_mid = 0.5 * (state["y_m"].min() + state["y_m"].max())
    for body in state:
        for c, r in balls_of(body):
            dy = abs(c[1] - y_mid)
            if dy < r:
                disc = Circle((1e3 * c[0], 1e3 * c[2]), 1e3 * np.sqrt(r * r - dy * dy))
                (fixed if body["frozen"] else mobile).append(disc)
    ax.add_collection(PatchCollection(fixed, facecolor="0.45", edgecolor="none"))
    ax.add_collection(PatchCollection(mobile, facecolor="tab:orange", edgecolor="k", linewidth=0.3))
    zs = [p.center[1] + p.radius for p in mobile + fixed]
    ax.set_xlim(0, 1e3 * state["x_m"].max() * 1.02)
    ax.set_ylim(0, max(zs) * 1.05 if zs else 1)
    ax.set_aspect("equal")
    ax.set_xlabel("x (mm)")
    ax.set_ylabel("z (mm)")
    ax.set_title("final state: vertical cut at mid-span (grey: fixed balls)")
    return save_figure(fig, os.path.join(run, "bed.png"), 150)


def main():
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    run = sys.argv[1]
    outs = [plot_timeseries(run, read_csv(os.path.join(run, "timeseries.csv")))]
    state = read_csv(os.path.join(run, "final_state.csv"))
    if state.size and "x_m" in (state.dtype.names or ()):
        outs.append(plot_bed(run, state))
    if os.path.exists(os.path.join(run, "fluid_series.csv")):
        from plot_fluid import plot_fluid

        outs.append(plot_fluid(run))
    for out in outs:
        print("plot:", out)


if __name__ == "__main__":
    main()
