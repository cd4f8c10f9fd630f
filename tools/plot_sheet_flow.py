#!/usr/bin/env python3
"""Figures of a sheet-flow run folder (`sheetflow sheet-flow`; docs/PLOTS.md).

flux.png      against the phase t/T of the wave within its period: (a) the transport rate q of every period
              (scored periods in colour, discarded spin-up and unfinished periods in grey) and their mean over
              the scored periods; (b) the free stream U_inf and the top slab's velocity; (c) the bed surface and
              the sheet layer (shaded between its bottom and top), averaged over the scored periods.
              Reads flux.csv and cycles.csv (which periods are scored).
profiles.png  against height, at the profile phases (averaged over the periods in profiles.csv): (a) fluid
              velocity over the whole column, (b) the grains' volume-weighted mean velocity and (c) the solid
              concentration in the bed region (the band shaded in (a)). Reads profiles.csv.

An unfinished run (NAME.partial files) is drawn from the rows written so far; if no scored period has ended
yet, the means are over the periods there are, and the titles say so.

Usage: python3 tools/plot_sheet_flow.py RUN_DIR [--only flux|profiles]
"""
import argparse
import os
import warnings

from sheetflow_csv import (BLACK, BLUE, GREEN, TWO_COLUMN, VERMILION, is_partial, label_panels, note, read_case,
                           read_csv,
                           result_path, run_title, save_figure, use_style)

use_style()
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

FIGURES = ("flux", "profiles")
GRID = (np.arange(200) + 0.5) / 200  # phase within a period, for means over periods


def period_status(run):
    """{period: True if scored, False if discarded} for every finished period of cycles.csv."""
    path = result_path(run, "cycles.csv")
    if not path:
        return {}
    cycles = read_csv(path, text_columns=True)
    return {int(c["period"]): bool(int(c["scored"])) for c in cycles if str(c["part"]) == "period"}


def periods_of(flux):
    """{period: boolean mask of its rows} for the forced part of the run (phase >= 0)."""
    forced = flux["phase"] >= 0
    index = np.floor(flux["phase"]).astype(int)
    return {int(p): forced & (index == p) for p in np.unique(index[forced])}


def on_grid(flux, mask, period, column):
    """The column over one period, interpolated onto GRID (NaN outside the phases the period has reached)."""
    ph = flux["phase"][mask] - period
    v = np.interp(GRID, ph, flux[column][mask])
    v[(GRID < ph.min()) | (GRID > ph.max())] = np.nan
    return v


def nanmean(rows):
    """Mean over periods at each phase, ignoring the phases a period lacks (NaN where none has it)."""
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RuntimeWarning)
        return np.nanmean(rows, axis=0)


def plot_flux(run):
    path = result_path(run, "flux.csv")
    if not path:
        note("flux.png skipped: no flux.csv")
        return None
    flux = read_csv(path, text_columns=True)
    periods = {p: m for p, m in periods_of(flux).items() if m.sum() > 2} if flux.size else {}
    if not periods:
        note(f"flux.png skipped: {path} has no rows of the forced part of the run yet (still settling)")
        return None
    status = period_status(run)
    used = [p for p in periods if status.get(p)]
    how = f"mean of {len(used)} scored periods" if len(used) > 1 else "1 scored period"
    if not used:
        # Nothing scored has ended: show what there is rather than nothing.
        used = [p for p in periods if p in status] or list(periods)
        how = "no scored period has ended yet; means over the periods so far"
    levels = read_case(run).get("sheet_flow", {})
    c_bed, c_sheet = levels.get("bed_concentration", 0.3), levels.get("sheet_concentration", 0.08)

    fig, ax = plt.subplots(3, 1, figsize=(TWO_COLUMN * 0.75, 7.0), sharex=True,
                           gridspec_kw={"height_ratios": [1.4, 1, 1]})
    colours = plt.cm.viridis(np.linspace(0.0, 0.85, max(1, sum(1 for p in periods if status.get(p)))))
    k = 0
    for p, m in periods.items():
        ph = flux["phase"][m] - p
        q = 1e4 * flux["transport_rate_m2_per_s"][m]
        if status.get(p):
            ax[0].plot(ph, q, color=colours[k], lw=0.7, alpha=0.8, label=f"period {p}")
            k += 1
        else:
            if p in status:
                ax[0].plot(ph, q, color="0.55", lw=0.8, ls="--", label=f"period {p} (discarded spin-up)")
            else:
                ax[0].plot(ph, q, color="0.35", lw=0.9, ls=":", label=f"period {p} (unfinished)")
    mean = {c: nanmean([on_grid(flux, periods[p], p, c) for p in used])
            for c in ("transport_rate_m2_per_s", "free_stream_m_per_s", "top_slab_velocity_m_per_s",
                      "bed_surface_m")}
    if len(used) > 1:
        ax[0].plot(GRID, 1e4 * mean["transport_rate_m2_per_s"], color=BLACK, lw=2, label="mean")
    ax[0].axhline(0, color="0.4", lw=0.5)
    ax[0].set_ylabel("transport rate q (cm$^2$/s)")
    ax[0].legend(loc="best", fontsize=7, ncol=2 if len(periods) > 4 else 1)

    ax[1].plot(GRID, mean["free_stream_m_per_s"], color=BLACK, label="free stream $U_\\infty$")
    ax[1].plot(GRID, mean["top_slab_velocity_m_per_s"], color=BLUE, ls="--", label="top slab")
    ax[1].axhline(0, color="0.4", lw=0.5)
    ax[1].set_ylabel("velocity (m/s)")
    ax[1].legend(loc="upper right")

    # Sheet-layer top and bottom mean something only while there is a sheet layer (thickness > 0).
    tops, bottoms = [], []
    for p in used:
        thick = on_grid(flux, periods[p], p, "sheet_thickness_m")
        top = on_grid(flux, periods[p], p, "sheet_top_m")
        bottom = on_grid(flux, periods[p], p, "sheet_bottom_m")
        top[~(thick > 0)] = np.nan
        bottom[~(thick > 0)] = np.nan
        tops.append(top)
        bottoms.append(bottom)
    top, bottom = nanmean(tops), nanmean(bottoms)
    ax[2].fill_between(GRID, 1e3 * bottom, 1e3 * top, color=VERMILION, alpha=0.25, lw=0, label="sheet layer")
    ax[2].plot(GRID, 1e3 * top, color=VERMILION, lw=0.9, label=f"sheet-layer top (c = {c_sheet:g})")
    ax[2].plot(GRID, 1e3 * bottom, color=GREEN, lw=0.9, ls="--", label="sheet-layer bottom (erosion depth)")
    ax[2].plot(GRID, 1e3 * mean["bed_surface_m"], color=BLACK, label=f"bed surface (c = {c_bed:g})")
    ax[2].set_ylabel("height z (mm)")
    ax[2].set_xlabel("phase t/T within the wave period")
    ax[2].set_xlim(0, 1)
    ax[2].legend(loc="upper left", fontsize=7, ncol=2)
    lo, hi = ax[2].get_ylim()
    ax[2].set_ylim(lo, hi + 0.35 * (hi - lo))  # room for the legend above the curves
    label_panels(ax)
    title = f"{run_title(run)}\ntransport and bed levels over the wave period: {how}"
    if is_partial(path):
        title += f"\nunfinished run: up to t = {flux['time_s'].max():.3g} s"
    return save_figure(fig, os.path.join(run, "flux.png"), title=title)


def plot_profiles(run):
    path = result_path(run, "profiles.csv")
    if not path:
        note("profiles.png skipped: no profiles.csv")
        return None
    prof = read_csv(path, text_columns=True)
    if prof.size == 0:
        note(f"profiles.png skipped: {path} holds no rows yet")
        return None
    phases = np.unique(prof["phase"])
    n_periods = len(np.unique(prof["period"]))
    fig, ax = plt.subplots(1, 3, figsize=(TWO_COLUMN, 3.6), layout="constrained")
    cmap = plt.cm.viridis
    bed_top = 0.0
    for ph in phases:
        p = prof[prof["phase"] == ph]
        slabs = np.unique(p["slab"])
        mean = lambda name: np.array([p[name][p["slab"] == k].mean() for k in slabs])  # noqa: E731
        z = 1e3 * mean("z_m")
        c = mean("concentration")
        u_grain = mean("grain_velocity_m_per_s")
        u_grain[~(c > 0)] = np.nan  # no grains in the slab: no grain velocity
        col = cmap(0.9 * ph)
        ls = "-" if ph < 0.5 else "--"  # first half: U_inf >= 0; second half: U_inf <= 0
        ax[0].plot(mean("fluid_velocity_m_per_s"), z, color=col, ls=ls, lw=0.9)
        ax[1].plot(u_grain, z, color=col, ls=ls, lw=0.9)
        ax[2].plot(c, z, color=col, ls=ls, lw=0.9)
        if np.any(c > 0):
            bed_top = max(bed_top, z[c > 0].max())
    centres = np.unique(prof["z_m"])
    slab_half = 0.5e3 * (centres[1] - centres[0]) if len(centres) > 1 else 0.5
    column_top = 1e3 * prof["z_m"].max() + slab_half
    zoom = min(column_top, bed_top + slab_half + 3.0) if bed_top > 0 else column_top
    ax[0].set_ylim(0, column_top)
    if zoom < column_top:
        ax[0].axhspan(0, zoom, color="0.92", zorder=0, lw=0)
    for a in ax[1:]:
        a.set_ylim(0, zoom)
    ax[0].set_xlabel("fluid velocity u (m/s)")
    ax[1].set_xlabel("grain velocity $u_s$ (m/s)")
    ax[2].set_xlabel("solid concentration c (–)")
    ax[2].set_xlim(left=0)
    for a in ax:
        a.axvline(0, color="0.4", lw=0.5)
        a.set_ylabel("height z (mm)")
    label_panels(ax)
    sm = plt.cm.ScalarMappable(cmap=plt.matplotlib.colors.ListedColormap(cmap(np.linspace(0, 0.9, 256))),
                               norm=plt.Normalize(0, 1))
    fig.colorbar(sm, ax=list(ax), label="phase t/T", fraction=0.03, pad=0.02)
    what = (f"averaged over {n_periods} period{'s' if n_periods != 1 else ''}; solid: first half cycle "
            "(U∞ ≥ 0), dashed: second")
    if is_partial(path):
        what += f"; unfinished run: up to t = {prof['time_s'].max():.3g} s"
    return save_figure(fig, os.path.join(run, "profiles.png"),
                       title=f"{run_title(run)}\nprofiles at {len(phases)} phases of the wave ({what})")


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("run_dir")
    parser.add_argument("--only", choices=FIGURES, help="draw one figure")
    args = parser.parse_args()
    wanted = (args.only,) if args.only else FIGURES
    outs = []
    if "flux" in wanted:
        outs.append(plot_flux(args.run_dir))
    if "profiles" in wanted:
        outs.append(plot_profiles(args.run_dir))
    for out in outs:
        if out:
            print("plot:", out)


if __name__ == "__main__":
    main()
