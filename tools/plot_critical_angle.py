#!/usr/bin/env python3
"""figure3.png of a critical-angle run: critical angle (mean +- sd) against Corey shape factor.

Reads RUN_DIR/summary.json (written by `sheetflow critical-angle`), in the style of the paper's figure 3:
composites as filled symbols per R2/R1 series, spheres marked separately, the paper's values for
reference. Usage: python3 tools/plot_critical_angle.py RUN_DIR
"""
import json
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

# Calantoni, Holland & Drake (2004), section 3a: spheres 26 deg, beach-sand composite (R2/R1 = 1/2,
# gamma2 = 5pi/8, Corey 0.881) 32.9 deg.
PAPER = [(1.0, 26.0, "paper: spheres"), (0.8807, 32.9, "paper: beach-sand composite")]


def main():
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    run = sys.argv[1]
    with open(os.path.join(run, "summary.json")) as f:
        shapes = json.load(f)["shapes"]
    fig, ax = plt.subplots(figsize=(6.0, 4.5))
    series = {}
    for s in shapes:
        c = s["critical_angle_deg"]
        if c["mean"] is None:
            continue
        sd = c["sd"] if c["sd"] is not None else 0.0
        if s["sphere"]:
            ax.errorbar([s["corey"]], [c["mean"]], yerr=[sd], fmt="o", mfc="white", mec="k", ecolor="k",
                        ms=8, capsize=3, label=f"spheres (n = {c['n']})", zorder=3)
        else:
            series.setdefault(s["r2_over_r1"], []).append((s["corey"], c["mean"], sd, s["gamma2_over_pi"]))
    markers = ["s", "^", "D", "v"]
    for i, (ratio, pts) in enumerate(sorted(series.items())):
        pts.sort()
        ax.errorbar([p[0] for p in pts], [p[1] for p in pts], yerr=[p[2] for p in pts], fmt=markers[i % 4] + "-",
                    ms=6, capsize=3, lw=0.8, label=f"composites, R2/R1 = {ratio:g}")
        for x, y, _, g in pts:
            ax.annotate(f"{8 * g:.0f}π/8", (x, y), textcoords="offset points", xytext=(4, 4), fontsize=7)
    for x, y, label in PAPER:
        ax.plot([x], [y], "x", color="tab:red", ms=8, mew=1.5, label=label)
    ax.set_xlabel("Corey shape factor c/√(ab)")
    ax.set_ylabel("critical angle (°)")
    ax.invert_xaxis()
    ax.grid(alpha=0.3)
    ax.legend(frameon=False, fontsize=8)
    ax.set_title("Critical angle of a tilted bed against grain shape (mean ± 1 sd)", fontsize=10)
    fig.tight_layout()
    out = os.path.join(run, "figure3.png")
    fig.savefig(out, dpi=150)
    print("plot:", out)


if __name__ == "__main__":
    main()
