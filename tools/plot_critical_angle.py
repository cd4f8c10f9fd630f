#!/usr/bin/env python3
"""figure3.png of a critical-angle run (`sheetflow critical-angle`; docs/PLOTS.md), in the manner of the
paper's figure 3: the critical angle of the tilted bed against the Corey shape factor c/sqrt(ab) of the grain,
each repeat as a small symbol, the mean ± 1 sample standard deviation over the repeats of a shape as a large
one (composites joined per R2/R1 series, spheres apart), the angle of repose likewise where it was measured,
the angle of the first slip (slip_angle_deg, the stricter criterion read from the same runs) where it differs
from the critical angle, and the paper's values for reference. Repeats in which the bed never failed are left out of the means
(as in summary.json) and counted in the legend.

Reads critical_angle.csv (one row per repeat) or, for a sweep that has not finished, the rows of the repeats
done so far (repeats/*.csv); in the folder of a `sheetflow sweep` of critical-angle cases, the rows of its
finished cases in sweep.csv. Usage: python3 tools/plot_critical_angle.py RUN_DIR
"""
import csv
import glob
import os
import sys

from sheetflow_csv import BLACK, CYCLE, ONE_COLUMN, note, read_csv, run_title, save_figure, use_style

use_style()
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

# Calantoni, Holland & Drake (2004), section 3a: spheres 26 deg, beach-sand composite (R2/R1 = 1/2,
# gamma2 = 5pi/8, Corey 0.881) 32.9 deg.
PAPER = [(1.0, 26.0), (0.8807, 32.9)]
# Its abstract: "nearly 39 deg" for the most elongated shapes, drawn (hollow, as approximate) at the most
# elongated grain of the R2/R1 = 1/2 series, gamma2 = pi (Corey 0.8165, `sheetflow shape --r1 1 --r2 0.5
# --gamma2 1pi`). Not in figure3.csv's paper_deg, which holds the two stated values only.
PAPER_ELONGATED = (0.8165, 39.0)
MARKERS = ["s", "^", "D", "v", "P"]


# The columns of critical_angle.csv this figure reads; SLIP only in files that have it (later versions).
COLUMNS = ["r2_over_r1", "gamma2_rad", "gamma2_over_pi", "critical_angle_deg", "repose_angle_deg", "failed", "corey"]
SLIP = "slip_angle_deg"


def number(text):
    return float(text) if text not in ("", None) else float("nan")


def with_slip(rows):
    """The rows with a slip column (NaN where the file had none)."""
    if rows.size == 0 or SLIP in rows.dtype.names:
        return rows
    return np.rec.fromarrays([rows[c] for c in rows.dtype.names] + [np.full(rows.size, np.nan)],
                             names=list(rows.dtype.names) + [SLIP])


def sweep_rows(path):
    """The rows of a sweep's finished critical-angle cases (sweep.csv), and whether every case is done."""
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    done = [r for r in rows if r["status"] == "done"]
    if not done:
        return np.zeros(0), False
    names = COLUMNS + [SLIP]
    columns = [np.array([number(r.get(c)) for r in done]) for c in names]
    return np.rec.fromarrays(columns, names=names), len(done) == len(rows)


def repeat_rows(run):
    """All repeats as a record array, and whether the sweep has finished (critical_angle.csv written)."""
    path = os.path.join(run, "critical_angle.csv")
    if os.path.isfile(path):
        return with_slip(read_csv(path)), True
    if os.path.isfile(os.path.join(run, "sweep.csv")):
        return sweep_rows(os.path.join(run, "sweep.csv"))
    parts = [read_csv(p) for p in sorted(glob.glob(os.path.join(run, "repeats", "*.csv")))
             if not p.endswith(".holds.csv")]
    parts = [with_slip(p)[COLUMNS + [SLIP]] for p in parts if p.size]
    return (np.concatenate(parts) if parts else np.zeros(0)), False


def stats(values):
    v = np.asarray([x for x in values if np.isfinite(x)])
    if v.size == 0:
        return None, None, 0
    return v.mean(), (v.std(ddof=1) if v.size > 1 else 0.0), v.size



def pi_fraction(gamma2_over_pi):
    """gamma2 / pi as a reduced fraction of pi with denominator 8 or less: "π/8", "π/4", "3π/8", "π"."""
    from fractions import Fraction
    f = Fraction(gamma2_over_pi).limit_denominator(8)
    num = "" if f.numerator == 1 else str(f.numerator)
    return f"{num}π" if f.denominator == 1 else f"{num}π/{f.denominator}"

def ratio_text(ratio):
    """R2/R1 as the fraction it was set as where it is one with a denominator of 8 or less ("1/2", "2/3")."""
    from fractions import Fraction
    f = Fraction(ratio).limit_denominator(8)
    return f"{f.numerator}/{f.denominator}" if f.denominator > 1 and abs(float(f) - ratio) < 1e-6 else f"{ratio:g}"


def paper_angle(ratio, gamma2_over_pi):
    """The paper's angle for this shape (section 3a), or NaN: spheres 26, the beach-sand grain 32.9 deg."""
    if gamma2_over_pi == 0.0:
        return PAPER[0][1]
    if ratio == 0.5 and abs(gamma2_over_pi - 0.625) < 1e-9:
        return PAPER[1][1]
    return float("nan")


def write_table(run, rows):
    """figure3.csv: per shape, the repeats behind each symbol of figure3.png: n, mean and sd of the critical,
    repose and slip angles, with the paper's angle where it gives one. Returns its path."""
    path = os.path.join(run, "figure3.csv")
    shapes = sorted({(float(r["r2_over_r1"]), float(r["gamma2_rad"])) for r in rows})
    with open(path + ".partial", "w") as f:
        f.write("r2_over_r1,gamma2_over_pi,corey,repeats,failed,critical_mean_deg,critical_sd_deg,repose_mean_deg,"
                "repose_sd_deg,repose_n,slip_mean_deg,slip_sd_deg,slip_n,paper_deg\n")
        for ratio, gamma in shapes:
            sel = rows[(rows["r2_over_r1"] == ratio) & (rows["gamma2_rad"] == gamma)]
            failed = sel["failed"] == 1
            crit, rep, slip = stats(sel["critical_angle_deg"][failed]), stats(sel["repose_angle_deg"]), stats(sel[SLIP])
            g = float(sel["gamma2_over_pi"][0])
            def mean_sd(st):
                return ["nan" if st[0] is None else st[0], "nan" if st[1] is None else st[1]]
            # The critical angles' n is `failed`: the repeats that never failed have none.
            cells = [ratio, g, float(sel["corey"][0]), sel.size, int(failed.sum()), *mean_sd(crit),
                     *mean_sd(rep), rep[2], *mean_sd(slip), slip[2], paper_angle(ratio, g)]
            f.write(",".join(str(c) for c in cells) + "\n")
    os.replace(path + ".partial", path)
    return path


def main():
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    run = sys.argv[1]
    rows, finished = repeat_rows(run)
    if rows.size == 0:
        sys.exit(f"plot_critical_angle.py: {run} holds no critical_angle.csv and no finished repeat in repeats/ "
                 "or sweep.csv")
    shapes = sorted({(float(r["r2_over_r1"]), float(r["gamma2_rad"])) for r in rows})
    # The legend gets an axes of its own below the plot, sized by its entries once they are known.
    fig, (ax, key) = plt.subplots(2, 1, figsize=(ONE_COLUMN * 1.55, 5.1))
    series, spheres, unfailed = {}, None, 0
    for ratio, gamma in shapes:
        sel = rows[(rows["r2_over_r1"] == ratio) & (rows["gamma2_rad"] == gamma)]
        failed = sel["failed"] == 1
        unfailed += int((~failed).sum())
        crit, repose, slip = sel["critical_angle_deg"][failed], sel["repose_angle_deg"], sel[SLIP]
        entry = (float(sel["corey"][0]), stats(crit), stats(repose), crit, repose, float(sel["gamma2_over_pi"][0]),
                 stats(slip))
        if gamma == 0.0:
            spheres = entry
        else:
            series.setdefault(ratio, []).append(entry)

    dodge = 0.004  # repose symbols sit this far right of the critical ones (the axis is inverted) not to hide them
    # The slip angles are drawn only where they differ from the critical angles (a looser failure criterion).
    differs = rows[SLIP] != rows["critical_angle_deg"]
    show_slip = bool(np.any(np.isfinite(rows[SLIP]) & differs))

    def count(ns):
        return f"n = {ns[0]}" if min(ns) == max(ns) else f"n = {min(ns)}–{max(ns)}"

    def draw(points, colour, marker, label, joined):
        x = np.array([p[0] for p in points])
        for xi, p in zip(x, points):
            ax.plot(np.full(len(p[3]), xi), p[3], marker, color=colour, ms=3, mfc="none", mew=0.6, alpha=0.7)
        ok = [(xi, p[1]) for xi, p in zip(x, points) if p[1][0] is not None]
        if ok:
            ax.errorbar([o[0] for o in ok], [o[1][0] for o in ok], yerr=[o[1][1] for o in ok],
                        fmt=marker + ("-" if joined else ""), color=colour, ms=6, capsize=3, lw=0.9,
                        label=f"{label}: critical angle ({count([o[1][2] for o in ok])})", zorder=3)
        rp = [(xi - dodge, p[2]) for xi, p in zip(x, points) if p[2][0] is not None]
        if rp:
            ax.errorbar([o[0] for o in rp], [o[1][0] for o in rp], yerr=[o[1][1] for o in rp],
                        fmt=marker + ("--" if joined else ""), color=colour, mfc="white", ms=5, capsize=2, lw=0.8,
                        label=f"{label}: angle of repose ({count([o[1][2] for o in rp])})", zorder=3)
        sp = [(xi + dodge, p[6]) for xi, p in zip(x, points) if p[6][0] is not None]
        if show_slip and sp:
            ax.errorbar([o[0] for o in sp], [o[1][0] for o in sp], yerr=[o[1][1] for o in sp],
                        fmt="x" + (":" if joined else ""), color=colour, ms=5, capsize=2, lw=0.8,
                        label=f"{label}: first slip, slip_angle_deg ({count([o[1][2] for o in sp])})", zorder=3)

    for i, (ratio, pts) in enumerate(sorted(series.items())):
        pts.sort()
        draw(pts, CYCLE[(i + 1) % len(CYCLE)], MARKERS[i % len(MARKERS)],
             f"composites, $R_2/R_1$ = {ratio_text(ratio)}", True)
    if spheres:
        draw([spheres], CYCLE[0], "o", "spheres", False)
    ax.plot([p[0] for p in PAPER], [p[1] for p in PAPER], "*", color=BLACK, ms=9,
            label="Calantoni et al. (2004): spheres 26°, beach-sand grain 32.9°", zorder=2)
    ax.plot(*PAPER_ELONGATED, "*", color=BLACK, mfc="none", ms=9, mew=0.8,
            label="Calantoni et al. (2004): ≈ 39° for the most elongated", zorder=2)
    ax.set_xlabel("Corey shape factor $c/\\sqrt{ab}$ (–)")
    ax.set_ylabel("angle (°)")
    lo, hi = ax.get_xlim()
    ax.set_xlim(max(hi, 1.0) + 0.01, min(lo, PAPER_ELONGATED[0]) - 0.01)  # inverted: spheres (1) on the left
    ylo, yhi = ax.get_ylim()
    ax.set_ylim(ylo - 0.05 * (yhi - ylo), yhi + 0.05 * (yhi - ylo))
    # Below the axes, where it hides no point: the plot keeps 2.6 in, the key one line per entry.
    handles, labels = ax.get_legend_handles_labels()
    key_height = 0.15 * len(labels) + 0.15
    fig.set_size_inches(ONE_COLUMN * 1.55, 2.6 + 1.3 + key_height)
    ax.get_gridspec().set_height_ratios([2.6, key_height])
    key.axis("off")
    key.legend(handles, labels, loc="center", fontsize=7, ncol=1, frameon=False)
    # The shapes' gamma2 on a top axis (one R2/R1 series; with several, the legend tells them apart).
    if len(series) == 1:
        pts = next(iter(series.values()))
        top = ax.secondary_xaxis("top")
        top.set_xticks([p[0] for p in pts], [pi_fraction(p[5]) for p in pts])
        top.tick_params(direction="in", labelsize=7)
        top.set_xlabel(f"$\\gamma_2$ of the composites ($R_2/R_1$ = {ratio_text(next(iter(series)))})", fontsize=8)
        ax.tick_params(top=False)
    what = "large symbols: mean ± 1 sd over the repeats; small: each repeat"
    if unfailed:
        what += f"; {unfailed} repeat{'s' if unfailed > 1 else ''} that never failed left out"
    repose = np.any(np.isfinite(rows["repose_angle_deg"]))
    measured = "Critical angle and angle of repose" if repose else "Critical angle"
    title = f"{run_title(run)}\n{measured} of a tilted bed against grain shape\n({what})"
    if not finished:
        title += f"\nUnfinished sweep: {rows.size} repeat{'s' if rows.size != 1 else ''} done so far"
        where = "sweep.csv" if os.path.isfile(os.path.join(run, "sweep.csv")) else "repeats/"
        note(f"{run}: no critical_angle.csv yet; drawing the {rows.size} finished repeats in {where}")
    out = save_figure(fig, os.path.join(run, "figure3.png"), title=title)
    print("plot:", out)
    print("table:", write_table(run, rows))


if __name__ == "__main__":
    main()
