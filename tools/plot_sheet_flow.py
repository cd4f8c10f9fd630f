#!/usr/bin/env python3
"""Figures of a sheet-flow run folder (sheetflow sheet-flow): flux.png, the transport rate q(t) against
the phase of the wave for every scored period with their mean, beside U_inf, the bed surface and the
sheet-layer thickness; profiles.png, fluid and grain velocity and concentration against height at the
profile phases (averaged over the scored periods). Usage: python3 tools/plot_sheet_flow.py RUN_DIR
"""
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from sheetflow_csv import read_csv, save_figure  # noqa: E402




def scored_periods(run):
    cycles = read_csv(text_columns=True, path=os.path.join(run, "cycles.csv"))
    return sorted({int(c["period"]) for c in cycles if int(c["scored"]) == 1 and c["part"] == "period"})


def phase_average(flux, periods, bins=100):
    """Mean q over the scored periods on a common phase grid (phase within the period in [0, 1))."""
    grid = (np.arange(bins) + 0.5) / bins
    curves = []
    for p in periods:
        m = (flux["phase"] >= p) & (flux["phase"] < p + 1)
        if m.sum() > 2:
            curves.append(np.interp(grid, flux["phase"][m] - p, flux["transport_rate_m2_per_s"][m]))
    return grid, np.array(curves)


def plot_flux(run):
    flux = read_csv(text_columns=True, path=os.path.join(run, "flux.csv"))
    periods = scored_periods(run)
    grid, curves = phase_average(flux, periods)
    fig, ax = plt.subplots(3, 1, figsize=(7, 8), sharex=True)
    for p, c in zip(periods, curves):
        ax[0].plot(grid, 1e4 * c, lw=0.7, alpha=0.6, label=f"period {p}")
    if len(curves):
        ax[0].plot(grid, 1e4 * curves.mean(axis=0), "k", lw=2, label="mean")
    ax[0].axhline(0, color="0.5", lw=0.5)
    ax[0].set_ylabel("q (cm$^2$/s)")
    ax[0].legend(frameon=False, fontsize=7)
    forced = flux["phase"] >= 0
    ph = np.mod(flux["phase"][forced], 1.0)
    ax[1].plot(ph, flux["free_stream_m_per_s"][forced], "k.", ms=1, label="$U_\\infty$")
    ax[1].plot(ph, flux["top_slab_velocity_m_per_s"][forced], ".", color="tab:blue", ms=1, label="top slab")
    ax[1].set_ylabel("velocity (m/s)")
    ax[1].legend(frameon=False, markerscale=8)
    ax[2].plot(ph, 1e3 * flux["bed_surface_m"][forced], ".", ms=1, label="bed surface (c = 0.3)")
    ax[2].plot(ph, 1e3 * flux["sheet_thickness_m"][forced], ".", ms=1, label="sheet-layer thickness")
    ax[2].set_ylabel("mm")
    ax[2].set_xlabel("phase t/T within the period")
    ax[2].legend(frameon=False, markerscale=8)
    for a in ax:
        a.grid(alpha=0.3)
    return save_figure(fig, os.path.join(run, "flux.png"), 140, title=os.path.basename(os.path.normpath(run)))


def plot_profiles(run):
    prof = read_csv(text_columns=True, path=os.path.join(run, "profiles.csv"))
    phases = np.unique(prof["phase"])
    fig, ax = plt.subplots(1, 3, figsize=(12, 5), sharey=True)
    colours = plt.cm.twilight(np.linspace(0, 1, len(phases), endpoint=False))
    for ph, col in zip(phases, colours):
        p = prof[prof["phase"] == ph]
        slabs = np.unique(p["slab"])
        z = np.array([p["z_m"][p["slab"] == k].mean() for k in slabs]) * 1e3
        mean = lambda name: np.array([p[name][p["slab"] == k].mean() for k in slabs])  # noqa: E731
        ax[0].plot(mean("fluid_velocity_m_per_s"), z, color=col, label=f"phase {ph:.3f}")
        ax[1].plot(mean("grain_velocity_m_per_s"), z, color=col)
        ax[2].plot(mean("concentration_uncapped"), z, color=col)
    ax[0].set_xlabel("fluid velocity (m/s)")
    ax[1].set_xlabel("grain velocity (m/s, volume-weighted per slab)")
    ax[2].set_xlabel("concentration (CM rule)")
    ax[0].set_ylabel("z (mm)")
    ax[0].legend(frameon=False, fontsize=7)
    for a in ax:
        a.grid(alpha=0.3)
    return save_figure(fig, os.path.join(run, "profiles.png"), 130, title=os.path.basename(os.path.normpath(run)) + ": profiles averaged over the scored periods")


def main():
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    for out in (plot_flux(sys.argv[1]), plot_profiles(sys.argv[1])):
        print("plot:", out)


if __name__ == "__main__":
    main()
