#!/usr/bin/env python3
"""fluid.png of a run folder with a fluid (a case with a [fluid] table; docs/PLOTS.md).

Top row against time (fluid_series.csv): the free stream U_inf beside the top slab's velocity; the wall shear
stress; the fluid force on the fixed bodies (or, for a column without fixed bodies, the driving pressure gradient
dU_inf/dt). Bottom row against height (fluid_profiles.csv), at eight times spread over the last wave period
(case.resolved.toml gives the period; without one, over the second half of the run): fluid velocity, solid
concentration (or, without grains, the shear stress) and eddy viscosity. Finished (NAME) or unfinished
(NAME.partial) files are read. Usage: python3 tools/plot_fluid.py RUN_DIR
"""
import os
import sys

from sheetflow_csv import (BLACK, BLUE, TWO_COLUMN, VERMILION, is_partial, label_panels, read_case, read_csv,
                           result_path, run_title, save_figure, use_style)

use_style()
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402


def wave_period(run):
    """The free stream's period (s) from case.resolved.toml, or None if the forcing is not periodic."""
    fs = read_case(run).get("fluid", {}).get("free_stream", {})
    return float(fs["period_s"]) if fs.get("kind") == "sine" and "period_s" in fs else None


def scaled(values, unit):
    """values rescaled to a readable SI prefix and the axis unit, e.g. (1e6 * F, 'µN')."""
    top = np.nanmax(np.abs(values)) if len(values) else 0.0
    for factor, prefix in ((1.0, ""), (1e3, "m"), (1e6, "µ"), (1e9, "n")):
        if top * factor >= 1.0 or factor == 1e9:
            return values * factor, prefix + unit
    return values, unit


def profile_times(times, period):
    """Eight output times spread over the last period (or the second half of the run)."""
    span = period if period and times[-1] - times[0] >= period else 0.5 * (times[-1] - times[0])
    targets = np.linspace(times[-1] - span, times[-1], 8 if span > 0 else 1)
    return np.unique([times[np.argmin(np.abs(times - x))] for x in targets])


def plot_fluid(run):
    series_path = result_path(run, "fluid_series.csv")
    prof_path = result_path(run, "fluid_profiles.csv")
    series = read_csv(series_path) if series_path else None
    prof = read_csv(prof_path) if prof_path else None
    # A colour bar shared by a row of axes needs the constrained layout (tight_layout cannot place it).
    fig, ax = plt.subplots(2, 3, figsize=(TWO_COLUMN, 5.4), gridspec_kw={"height_ratios": [1, 1.25]},
                           layout="constrained")
    if series is not None and series.size:
        t = series["time_s"]
        a = ax[0, 0]
        a.plot(t, series["free_stream_m_per_s"], color=BLACK, label="free stream $U_\\infty$")
        a.plot(t, series["top_slab_velocity_m_per_s"], color=BLUE, ls="--", label="top slab")
        a.set_ylabel("velocity (m/s)")
        a.legend(loc="lower left", bbox_to_anchor=(0.1, 1.0), ncol=2, fontsize=7, handlelength=1.5,
                 columnspacing=0.8)
        a = ax[0, 1]
        a.plot(t, series["wall_stress_Pa"], color=VERMILION)
        a.set_ylabel("wall shear stress $\\tau_0$ (Pa)")
        a = ax[0, 2]
        force = series["fluid_force_on_fixed_bodies_N"]
        if np.any(force != 0):
            values, unit = scaled(force, "N")
            a.plot(t, values, color=BLUE)
            a.set_ylabel(f"fluid force on fixed bodies ({unit})")
        else:
            a.plot(t, series["pressure_gradient_m_per_s2"], color=BLUE)
            a.set_ylabel("$dU_\\infty/dt$ (m/s$^2$)")
        for a in ax[0]:
            a.set_xlabel("time t (s)")
            a.set_xlim(t.min(), max(t.max(), t.min() + 1e-9))
    else:
        for a in ax[0]:
            a.text(0.5, 0.5, "no fluid_series.csv rows", ha="center", va="center", transform=a.transAxes)

    if prof is not None and prof.size:
        times = np.unique(prof["time_s"])
        picks = profile_times(times, wave_period(run))
        cmap = plt.cm.viridis
        norm = plt.Normalize(picks.min(), picks.max() if picks.max() > picks.min() else picks.min() + 1)
        grains = np.any(prof["concentration_uncapped"] > 0)
        for tp in picks:
            p = prof[prof["time_s"] == tp]
            col = cmap(0.9 * norm(tp))  # the palest yellow is hard to see on white
            ax[1, 0].plot(p["velocity_m_per_s"], 1e3 * p["z_m"], color=col)
            if grains:
                ax[1, 1].plot(p["concentration"], 1e3 * p["z_m"], color=col)
            else:
                ax[1, 1].plot(p["shear_stress_Pa"], 1e3 * p["top_face_z_m"], color=col)
            nu = p["eddy_viscosity_m2_per_s"]
            keep = nu > 0  # zero at the wall and below the bed, and at a stress-free top: not drawn on a log axis
            ax[1, 2].semilogx(nu[keep], 1e3 * p["top_face_z_m"][keep], color=col)
        ax[1, 0].set_xlabel("fluid velocity u (m/s)")
        if grains:
            ax[1, 1].set_xlabel("solid concentration c (–)")
            ax[1, 1].set_xlim(left=0)
        else:
            ax[1, 1].set_xlabel("shear stress $\\tau$ (Pa)")
        ax[1, 2].set_xlabel("eddy viscosity $\\nu_t$ (m$^2$/s)")
        for a in ax[1]:
            a.set_ylabel("height z (mm)")
            a.set_ylim(0, 1e3 * prof["top_face_z_m"].max())
        sm = plt.cm.ScalarMappable(cmap=plt.matplotlib.colors.ListedColormap(cmap(np.linspace(0, 0.9, 256))),
                                   norm=norm)
        fig.colorbar(sm, ax=list(ax[1]), label="profile time t (s)", fraction=0.03, pad=0.02)
    else:
        for a in ax[1]:
            a.text(0.5, 0.5, "no fluid_profiles.csv rows", ha="center", va="center", transform=a.transAxes)

    last = series["time_s"].max() if series is not None and series.size else None
    unfinished = is_partial(series_path) or is_partial(prof_path)
    title = run_title(run) + ": fluid column"
    if unfinished:
        title += f" (unfinished run: up to t = {last:.3g} s)" if last is not None else " (unfinished run)"
    label_panels(ax.flat)
    return save_figure(fig, os.path.join(run, "fluid.png"), title=title)


def main():
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    print("plot:", plot_fluid(sys.argv[1]))


if __name__ == "__main__":
    main()
