#!/usr/bin/env python3
"""The paper's figures 4 and 5 from sheet-flow run folders (sheetflow report, or by hand).

figure4: mean net transport Q of the scored first half cycles against bed slope tan(beta), for spheres and
composites, normalised by the composites' horizontal-bed value, with the energetics line 1 + tan(beta)/0.63
(Bailard & Inman 1981; paper eq. 4.1). figure5: the phase-averaged transport rate q over the first half
cycle on the horizontal bed, both shapes. Each figure has its table (CSV) beside it.

Usage: python3 tools/king_report.py [-o OUT_DIR] RUN_DIR...
"""
import json
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from sheetflow_csv import read_csv, save_figure  # noqa: E402

TAN_PHI = 0.63




def load(run):
    with open(os.path.join(run, "summary.json")) as f:
        s = json.load(f)
    s["run"] = run
    return s


def figure4(runs, out):
    rows = []
    for s in runs:
        h = s["first_half"]
        rows.append((s["shape"], s["bed_slope"], h["mean_transport_m2"], h["sd_transport_m2"], h["n"], s["run"]))
    flat = [r[2] for r in rows if r[0] == "composites" and r[1] == 0.0]
    ref = flat[0] if flat else None
    with open(os.path.join(out, "figure4.csv"), "w") as f:
        f.write("shape,bed_slope,mean_transport_m2,sd_transport_m2,n,normalised_by_composite_flat_bed,energetics,run\n")
        for shape, slope, q, sd, n, run in sorted(rows):
            norm = q / ref if ref else float("nan")
            f.write(f"{shape},{slope},{q},{sd if sd is not None else 'nan'},{n},{norm},{1 + slope / TAN_PHI},{run}\n")
    fig, ax = plt.subplots(figsize=(6, 4.5))
    for shape, marker in (("spheres", "o"), ("composites", "s")):
        pts = sorted((r[1], r[2], r[3]) for r in rows if r[0] == shape)
        if not pts or not ref:
            continue
        x = np.array([p[0] for p in pts])
        y = np.array([p[1] for p in pts]) / ref
        e = np.array([p[2] if p[2] is not None else 0.0 for p in pts]) / abs(ref)
        ax.errorbar(x, y, yerr=e, fmt=marker, capsize=3, label=shape)
    xs = np.linspace(-0.12, 0.18, 50)
    ax.plot(xs, 1 + xs / TAN_PHI, "k--", lw=1, label="1 + tan β / 0.63")
    ax.set_xlabel("bed slope tan β")
    ax.set_ylabel("Q / Q(composites, flat bed)")
    ax.grid(alpha=0.3)
    ax.legend(frameon=False)
    ax.set_title("net transport per half cycle against bed slope (paper figure 4)")
    save_figure(fig, os.path.join(out, "figure4.png"))


def figure5(runs, out, bins=50):
    grid = (np.arange(bins) + 0.5) / bins * 0.5
    curves = {}
    for s in runs:
        if s["bed_slope"] != 0.0:
            continue
        flux = read_csv(text_columns=True, path=os.path.join(s["run"], "flux.csv"))
        cycles = read_csv(text_columns=True, path=os.path.join(s["run"], "cycles.csv"))
        periods = sorted({int(c["period"]) for c in cycles if int(c["scored"]) == 1 and c["part"] == "period"})
        per = []
        for p in periods:
            m = (flux["phase"] >= p) & (flux["phase"] < p + 0.5)
            if m.sum() > 2:
                per.append(np.interp(grid, flux["phase"][m] - p, flux["transport_rate_m2_per_s"][m]))
        if per:
            curves[s["shape"]] = np.mean(per, axis=0)
    with open(os.path.join(out, "figure5.csv"), "w") as f:
        names = sorted(curves)
        f.write("phase," + ",".join(f"{n}_transport_rate_m2_per_s" for n in names) + "\n")
        for i, ph in enumerate(grid):
            f.write(f"{ph}," + ",".join(str(curves[n][i]) for n in names) + "\n")
    fig, ax = plt.subplots(figsize=(6, 4.5))
    for name, c in sorted(curves.items()):
        ax.plot(grid, 1e4 * c, label=name)
    ax.set_xlabel("phase t/T")
    ax.set_ylabel("q (cm²/s)")
    ax.grid(alpha=0.3)
    ax.legend(frameon=False)
    ax.set_title("phase-averaged transport rate, flat bed (paper figure 5)")
    save_figure(fig, os.path.join(out, "figure5.png"))


def main():
    argv = sys.argv[1:]
    out = "."
    if len(argv) >= 2 and argv[0] == "-o":
        out, argv = argv[1], argv[2:]
    if not argv:
        sys.exit(__doc__)
    os.makedirs(out, exist_ok=True)
    runs = [load(r) for r in argv]
    figure4(runs, out)
    figure5(runs, out)
    print("plot:", os.path.join(out, "figure4.png"), os.path.join(out, "figure5.png"))


if __name__ == "__main__":
    main()
