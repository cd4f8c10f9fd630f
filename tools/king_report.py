#!/usr/bin/env python3
"""The paper's figures 4 and 5 from sheet-flow run folders (sheetflow report, or by hand).

figure4: mean net transport Q of the scored first half cycles against bed slope tan(beta), for spheres and
composites, normalised by the composites' horizontal-bed value, with the energetics line 1 + tan(beta)/0.63
(Bailard & Inman 1981; paper eq. 4.1). figure5: the phase-averaged transport rate q over the first half
cycle on the horizontal bed, both shapes. Each figure has its table (CSV) beside it. empirical.csv: the
half-cycle transport and peak rate of the quasi-steady formulas of Ribberink (1998) and Nielsen (1992) for the
flat-bed runs' wave and grains (tools/empirical_transport.py), against the runs; drawn in figure 5. runs.csv: one
row per run: its scored half cycles' Q, the phase-averaged first-half peak rate, and over the scored periods the
top slab's extremes against U, the thickest sheet layer and the bed surface's range (docs/OUTPUTS.md).

Reads each run's summary.json, flux.csv and cycles.csv (docs/PLOTS.md). Prints "plot: PATH" per figure.
--partial: an unfinished run (no summary.json) enters with the scored half cycles of its cycles.csv.partial so
far (open markers in figure 4, finished = 0 in figure4.csv); without it such a run is an error.

Usage: python3 tools/king_report.py [-o OUT_DIR] [--partial] RUN_DIR...
"""
import json
import os
import sys
import tomllib

import empirical_transport
from sheetflow_csv import BLACK, ONE_COLUMN, SHAPE_COLOUR, read_csv, result_path, save_figure, use_style

use_style()
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

TAN_PHI = 0.63
MARKER = {"spheres": "o", "composites": "s"}

def shape_name(case):
    """As the sheet-flow command names a run's grains in summary.json: spheres, composites or both."""
    names = []
    for g in case.get("grains", []):
        n = "spheres" if g.get("shape") == "sphere" else "composites"
        if n not in names:
            names.append(n)
    return "+".join(names) or "none"


def summary_so_far(run, case):
    """The fields of summary.json that the report reads, from an unfinished run's scored cycles so far
    (cycles.csv.partial; --partial)."""
    path = result_path(run, "cycles.csv")
    rows = read_csv(text_columns=True, path=path) if path else []
    s = {"shape": shape_name(case), "bed_slope": case["domain"].get("bed_slope", 0.0),
         "amplitude_m_per_s": case["fluid"]["free_stream"]["amplitude_m_per_s"],
         "period_s": case["fluid"]["free_stream"]["period_s"]}
    for part in ("first_half", "second_half", "period"):
        q = [float(c["transport_m2"]) for c in rows if int(c["scored"]) == 1 and c["part"] == part]
        peak = [float(c["peak_rate_m2_per_s"]) for c in rows if int(c["scored"]) == 1 and c["part"] == part]
        s[part] = {"n": len(q), "mean_transport_m2": float(np.mean(q)) if q else float("nan"),
                   "sd_transport_m2": float(np.std(q, ddof=1)) if len(q) > 1 else None,
                   "mean_peak_rate_m2_per_s": float(np.mean(peak)) if peak else float("nan")}
    return s


def load(run, partial=False):
    with open(os.path.join(run, "case.resolved.toml"), "rb") as f:
        case = tomllib.load(f)
    summary = os.path.join(run, "summary.json")
    if os.path.isfile(summary):
        with open(summary) as f:
            s = json.load(f)
        s["finished"] = True
    elif partial:
        s = summary_so_far(run, case)
        s["finished"] = False
    else:
        sys.exit(f"{run}: an unfinished run (no summary.json): continue it with `sheetflow resume {run}`, or "
                 "pass --partial to report the scored half cycles it has so far")
    s["run"] = run
    s["case"] = case
    return s


def empirical(runs, out):
    """The formulas for the wave and grains of the first flat-bed run (median diameter of its first grain
    set), with each flat-bed shape's measured first-half transport beside; [] without a flat-bed run."""
    flat = [s for s in runs if s["bed_slope"] == 0.0]
    if not flat:
        return []
    c = flat[0]["case"]
    rho = c["fluid"]["density_kg_per_m3"]
    wave = dict(amplitude=flat[0]["amplitude_m_per_s"], period=flat[0]["period_s"],
                d50=c["grains"][0]["diameter_m"], s=c["material"]["density_kg_per_m3"] / rho,
                g=-c["domain"]["gravity_m_per_s2"][2], nu=c["fluid"]["kinematic_viscosity_m2_per_s"])
    cases = empirical_transport.king_cases(**wave)
    measured = {s["shape"]: s["first_half"] for s in flat}
    with open(os.path.join(out, "empirical.csv"), "w") as f:
        f.write("formula,roughness_over_d50,friction_factor,theta_max,theta_c,peak_rate_m2_per_s,transport_m2,"
                + ",".join(f"{k}_transport_over_formula" for k in sorted(measured)) + "\n")
        for r in cases:
            ratios = [measured[k]["mean_transport_m2"] / r["transport_m2"] for k in sorted(measured)]
            f.write(f"{r['formula']},{r['roughness_over_d50']},{r['friction_factor']},{r['theta_max']},"
                    f"{r['theta_c']},{r['peak_rate_m2_per_s']},{r['transport_m2']},"
                    + ",".join(str(x) for x in ratios) + "\n")
    return cases


def formula_label(r):
    name = {"ribberink1998": "Ribberink 1998", "nielsen1992": "Nielsen 1992"}[r["formula"]]
    return f"{name}, $k_s$ = {r['roughness_over_d50']:g} $d_{{50}}$"



def figure4(runs, out):
    rows = []
    for s in runs:
        h = s["first_half"]
        if h["n"] == 0:
            continue  # an unfinished run without a scored first half cycle yet
        rows.append((s["shape"], s["bed_slope"], h["mean_transport_m2"], h["sd_transport_m2"], h["n"], s["run"],
                     s["finished"]))
    flat = [r[2] for r in rows if r[0] == "composites" and r[1] == 0.0]
    ref = flat[0] if flat else None
    with open(os.path.join(out, "figure4.csv"), "w") as f:
        f.write("shape,bed_slope,mean_transport_m2,sd_transport_m2,n,normalised_by_composite_flat_bed,energetics,run,"
                "finished\n")
        for shape, slope, q, sd, n, run, done in sorted(rows):
            norm = q / ref if ref else float("nan")
            f.write(f"{shape},{slope},{q},{sd if sd is not None else 'nan'},{n},{norm},{1 + slope / TAN_PHI},{run},"
                    f"{int(done)}\n")
    fig, ax = plt.subplots(figsize=(ONE_COLUMN * 1.4, 3.6))
    slopes = [r[1] for r in rows]
    xs = np.linspace(min(slopes + [-0.12]) - 0.01, max(slopes + [0.18]) + 0.01, 50)
    ax.plot(xs, 1 + xs / TAN_PHI, color=BLACK, ls="--", lw=1,
            label="energetics: 1 + tan β / tan φ, tan φ = 0.63")
    for shape in ("spheres", "composites"):
        pts = sorted((r[1], r[2], r[3], r[4], r[6]) for r in rows if r[0] == shape)
        if not pts or not ref:
            continue
        for done in (True, False):  # unfinished runs (--partial) open
            sel = [p for p in pts if p[4] == done]
            if not sel:
                continue
            ns = sorted({p[3] for p in sel})
            n = f"{ns[0]} half cycle{'s' if ns[0] != 1 else ''}" if len(ns) == 1 else f"{ns[0]}–{ns[-1]} half cycles"
            x = np.array([p[0] for p in sel])
            y = np.array([p[1] for p in sel]) / ref
            e = np.array([p[2] if p[2] is not None else 0.0 for p in sel]) / abs(ref)
            colour = SHAPE_COLOUR.get(shape)
            ax.errorbar(x, y, yerr=e, fmt=MARKER.get(shape, "D"), color=colour, ms=5, capsize=3,
                        mfc=colour if done else "none",
                        label=f"{shape} ({n} per slope)" if done else f"{shape}, unfinished runs ({n} so far)")
    if not ref:
        ax.text(0.5, 0.5, "no composites run on the flat bed (tan β = 0):\nnothing to normalise by",
                ha="center", va="center", transform=ax.transAxes)
    ax.axhline(1, color="0.5", lw=0.5)
    ax.axvline(0, color="0.5", lw=0.5)
    ax.set_xlabel("bed slope tan β (–; > 0: down-slope towards +x)")
    ax.set_ylabel("$Q\\,/\\,Q_{\\mathrm{composites}}(\\tan\\beta = 0)$")
    ax.legend(loc="upper left", fontsize=7)
    return save_figure(fig, os.path.join(out, "figure4.png"),
                       title="Net transport of the first half cycle against bed slope (mean ± 1 sd; cf. paper "
                             "figure 4)")


def scored_flux(run):
    """flux.csv of a run, the numbers of its scored periods (from cycles.csv: a period's first half counts once it
    is in the table), and which rows of flux.csv fall in those periods."""
    flux = read_csv(text_columns=True, path=result_path(run, "flux.csv"))
    cycles = read_csv(text_columns=True, path=result_path(run, "cycles.csv"))
    periods = sorted({int(c["period"]) for c in cycles if int(c["scored"]) == 1 and c["part"] == "first_half"})
    rows = np.isin(np.floor(flux["phase"]), periods) if periods else np.zeros(len(flux["phase"]), bool)
    return flux, periods, rows


def first_half_curves(flux, periods, grid):
    """q and U over the first half cycle of each scored period, interpolated to the phases `grid` (0-0.5)."""
    per, free_stream = [], None
    for p in periods:
        m = (flux["phase"] >= p) & (flux["phase"] < p + 0.5)
        if m.sum() > 2:
            per.append(np.interp(grid, flux["phase"][m] - p, flux["transport_rate_m2_per_s"][m]))
            if free_stream is None:
                free_stream = np.interp(grid, flux["phase"][m] - p, flux["free_stream_m_per_s"][m])
    return per, free_stream


def half_cycle_grid(bins):
    return (np.arange(bins) + 0.5) / bins * 0.5


def run_table(runs, out, bins=50):
    """runs.csv: one row per run."""
    flat = [s["first_half"]["mean_transport_m2"] for s in runs if s["shape"] == "composites" and s["bed_slope"] == 0.0]
    ref = flat[0] if flat else float("nan")
    grid = half_cycle_grid(bins)
    columns = ["shape", "bed_slope", "finished", "scored_periods"]
    for part in ("first_half", "second_half", "period"):
        columns += [f"{part}_mean_transport_m2", f"{part}_sd_transport_m2", f"{part}_n"]
    columns += ["first_half_over_composite_flat_bed", "phase_averaged_first_half_peak_m2_per_s",
                "phase_of_peak", "top_slab_max_m_per_s", "top_slab_min_m_per_s", "top_slab_max_over_amplitude",
                "top_slab_min_over_amplitude", "sheet_thickness_max_m", "bed_surface_min_m", "bed_surface_max_m",
                "steps", "wall_seconds_last_invocation", "run"]
    with open(os.path.join(out, "runs.csv"), "w") as f:
        f.write(",".join(columns) + "\n")
        for s in sorted(runs, key=lambda s: (s["shape"], s["bed_slope"])):
            flux, periods, m = scored_flux(s["run"])
            per, _ = first_half_curves(flux, periods, grid)
            mean = np.mean(per, axis=0) if per else None
            cells = [s["shape"], s["bed_slope"], int(s["finished"]), len(periods)]
            for part in ("first_half", "second_half", "period"):
                h = s[part]
                cells += [h["mean_transport_m2"], h["sd_transport_m2"] if h["sd_transport_m2"] is not None else "nan",
                          h["n"]]
            cells.append(s["first_half"]["mean_transport_m2"] / ref)
            cells += [mean.max(), grid[np.argmax(mean)]] if mean is not None else ["nan", "nan"]
            if m.any():
                top, u = flux["top_slab_velocity_m_per_s"][m], s["amplitude_m_per_s"]
                cells += [top.max(), top.min(), top.max() / u, -top.min() / u, flux["sheet_thickness_m"][m].max(),
                          flux["bed_surface_m"][m].min(), flux["bed_surface_m"][m].max()]
            else:
                cells += ["nan"] * 7
            cells += [s.get("steps", ""), s.get("wall_seconds", ""), s["run"]]
            f.write(",".join(str(c) for c in cells) + "\n")
    return os.path.join(out, "runs.csv")


def figure5(runs, out, bins=50, formulas=()):
    grid = half_cycle_grid(bins)
    curves, spread, free_stream = {}, {}, None
    for s in runs:
        if s["bed_slope"] != 0.0:
            continue
        flux, periods, _ = scored_flux(s["run"])
        per, u = first_half_curves(flux, periods, grid)
        if free_stream is None:
            free_stream = u
        if per:
            curves[s["shape"]] = np.mean(per, axis=0)
            spread[s["shape"]] = per
    with open(os.path.join(out, "figure5.csv"), "w") as f:
        names = sorted(curves)
        f.write("phase," + ",".join(f"{n}_transport_rate_m2_per_s" for n in names) + "\n")
        for i, ph in enumerate(grid):
            f.write(f"{ph}," + ",".join(str(curves[n][i]) for n in names) + "\n")
    fig, ax = plt.subplots(figsize=(ONE_COLUMN * 1.4, 3.4))
    right = ax.twinx()
    right.grid(False)
    if free_stream is not None:
        right.plot(grid, free_stream, color="0.6", lw=0.8, ls=":", label="free stream $U_\\infty$ (right axis)")
    right.set_ylabel("$U_\\infty$ (m/s)", color="0.4")
    right.tick_params(axis="y", colors="0.4")
    for name, c in sorted(curves.items()):
        colour = SHAPE_COLOUR.get(name)
        k = len(spread[name])
        ax.plot(grid, 1e4 * c, color=colour, label=f"{name} ({f'mean of {k} periods' if k > 1 else '1 period'})")
        if len(spread[name]) > 1:
            sd = np.std(spread[name], axis=0, ddof=1)
            ax.fill_between(grid, 1e4 * (c - sd), 1e4 * (c + sd), color=colour, alpha=0.2, lw=0)
    for i, r in enumerate(formulas):
        ax.plot(r["t_s"] / r["t_s"][-1] * 0.5, 1e4 * r["rate_m2_per_s"], color="0.45", lw=0.8,
                ls=["--", "-.", (0, (1, 1))][i % 3], label=f"{formula_label(r)} (quasi-steady)")
    ax.axhline(0, color="0.5", lw=0.5)
    ax.set_xlim(0, 0.5)
    ax.set_xlabel("phase t/T (first half cycle, $U_\\infty \\geq 0$)")
    ax.set_ylabel("transport rate q (cm$^2$/s)")
    lo, hi = ax.get_ylim()
    hi += (0.3 + 0.08 * len(formulas)) * (hi - lo)  # room for the legend
    ax.set_ylim(lo, hi)
    if free_stream is not None and hi > 0:
        top = 1.05 * max(free_stream.max(), 1e-9)
        right.set_ylim(top * lo / hi, top)  # the zeros of both axes at the same height
    ax.tick_params(right=False)
    ax.set_zorder(right.get_zorder() + 1)
    ax.patch.set_visible(False)
    handles = ax.get_legend_handles_labels()
    extra = right.get_legend_handles_labels()
    ax.legend(handles[0] + extra[0], handles[1] + extra[1], loc="upper left", fontsize=7)
    if not curves:
        ax.text(0.5, 0.5, "no flat-bed run (tan β = 0) with a scored period", ha="center", va="center",
                transform=ax.transAxes)
    return save_figure(fig, os.path.join(out, "figure5.png"),
                       title="Phase-averaged transport rate over the first half cycle, flat bed (shading: ± 1 sd "
                             "over periods; cf. paper figure 5)")


def main():
    argv = sys.argv[1:]
    out, partial = ".", False
    while argv and argv[0] in ("-o", "--partial"):
        if argv[0] == "--partial":
            partial, argv = True, argv[1:]
        elif len(argv) >= 2:
            out, argv = argv[1], argv[2:]
        else:
            break
    if not argv:
        sys.exit(__doc__)
    os.makedirs(out, exist_ok=True)
    runs = [load(r, partial) for r in argv]
    formulas = empirical(runs, out)
    for figure in (figure4(runs, out), figure5(runs, out, formulas=formulas)):
        print("plot:", figure)
    print("table:", run_table(runs, out))
    if formulas:
        print("table:", os.path.join(out, "empirical.csv"))


if __name__ == "__main__":
    main()
