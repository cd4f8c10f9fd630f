#!/usr/bin/env python3
"""Figures of the fluid of a run folder (a case with a [fluid] table).

Reads fluid_series.csv and fluid_profiles.csv and writes fluid.png: the free stream U_inf beside the top
slab's velocity and the wall stress against time; velocity, concentration and eddy-viscosity profiles at
eight times of the last output period. Usage: python3 tools/plot_fluid.py RUN_DIR
"""
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from sheetflow_csv import read_csv, save_figure  # noqa: E402




def plot_fluid(run):
    series = read_csv(os.path.join(run, "fluid_series.csv"))
    prof = read_csv(os.path.join(run, "fluid_profiles.csv"))
    fig, ax = plt.subplots(2, 3, figsize=(12, 7))
    t = series["time_s"]
    a = ax[0, 0]
    a.plot(t, series["free_stream_m_per_s"], "k", label="free stream $U_\\infty$")
    a.plot(t, series["top_slab_velocity_m_per_s"], "tab:blue", ls="--", label="top slab")
    a.set_xlabel("time (s)")
    a.set_ylabel("velocity (m/s)")
    a.legend(frameon=False)
    a = ax[0, 1]
    a.plot(t, series["wall_stress_Pa"], "tab:red")
    a.set_xlabel("time (s)")
    a.set_ylabel("wall stress (Pa)")
    a = ax[0, 2]
    a.plot(t, series["fluid_force_on_fixed_bodies_N"], "tab:green")
    a.set_xlabel("time (s)")
    a.set_ylabel("fluid force on fixed bodies (N)")
    times = np.unique(prof["time_s"])
    picks = times[np.linspace(max(0, len(times) - 1 - (len(times) - 1) // 2), len(times) - 1, 8).astype(int)]
    colours = plt.cm.viridis(np.linspace(0, 1, len(picks)))
    for tp, col in zip(picks, colours):
        p = prof[prof["time_s"] == tp]
        z = 1e3 * p["z_m"]
        ax[1, 0].plot(p["velocity_m_per_s"], z, color=col, label=f"t = {tp:.2f} s")
        ax[1, 1].plot(p["concentration_uncapped"], z, color=col)
        ax[1, 2].semilogx(np.maximum(p["eddy_viscosity_m2_per_s"], 1e-9), 1e3 * p["top_face_z_m"], color=col)
    ax[1, 0].set_xlabel("slab velocity (m/s)")
    ax[1, 1].set_xlabel("solid concentration (CM rule, uncapped)")
    ax[1, 2].set_xlabel("eddy viscosity on the slab's top face (m$^2$/s)")
    for a in ax[1]:
        a.set_ylabel("z (mm)")
    ax[1, 0].legend(frameon=False, fontsize=7)
    for a in ax.flat:
        a.grid(alpha=0.3)
    return save_figure(fig, os.path.join(run, "fluid.png"), 130, title=os.path.basename(os.path.normpath(run)) + ": fluid")


def main():
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    print("plot:", plot_fluid(sys.argv[1]))


if __name__ == "__main__":
    main()
