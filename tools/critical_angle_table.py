#!/usr/bin/env python3
"""The numbers of a critical-angle run or sweep as Markdown (docs/VALIDATION.md §4i is written from it):

1. per shape: Corey CSF, repeats that failed / repeats, the critical angle's mean ± sample sd and its standard
   error, the angle of repose and the first-slip angle (mean ± sd), and the paper's angle where it gives one;
2. per shape, each seed's critical angle;
3. the rise of each shape over the spheres: the difference of the means (± the standard error of that
   difference) and the mean of the paired differences over the seeds both have (± its standard error);
4. for a sweep folder, the cases' wall time (sum, range) from cases/*/status.toml: the full sweep's cost.

Repeats in which the bed never failed are left out of the critical angle, as in summary.json. Reads
critical_angle.csv (a `sheetflow critical-angle` run folder) or the finished cases of sweep.csv (a `sheetflow
sweep` folder). Usage: python3 tools/critical_angle_table.py RUN_OR_SWEEP_DIR
"""
import csv
import glob
import math
import os
import statistics
import sys
import tomllib

from plot_critical_angle import PAPER_ELONGATED, number, paper_angle, pi_fraction

FIELDS = ["r2_over_r1", "gamma2_over_pi", "seed", "critical_angle_deg", "repose_angle_deg", "failed", "corey"]


def read_repeats(run):
    """One dict per finished repeat: the FIELDS and slip_angle_deg (NaN where absent), as numbers."""
    path = os.path.join(run, "critical_angle.csv")
    sweep = os.path.join(run, "sweep.csv")
    if not os.path.isfile(path):
        path = sweep
    if not os.path.isfile(path):
        sys.exit(f"critical_angle_table.py: {run} holds neither critical_angle.csv nor sweep.csv")
    with open(path, newline="") as f:
        rows = [r for r in csv.DictReader(f) if r.get("status", "done") == "done"]
    missing = [c for c in FIELDS if rows and c not in rows[0]]
    if missing:
        sys.exit(f"critical_angle_table.py: {path} has no column {', '.join(missing)}")
    return [{c: number(r.get(c)) for c in FIELDS + ["slip_angle_deg"]} for r in rows]


def mean_sd_se(values):
    """(mean, sample sd, standard error, n) of the finite values; None for none."""
    v = [x for x in values if math.isfinite(x)]
    if not v:
        return None
    sd = statistics.stdev(v) if len(v) > 1 else 0.0
    return statistics.mean(v), sd, sd / math.sqrt(len(v)), len(v)


def signed(x):
    """x with its sign, one decimal, and no "-0.0"."""
    return f"{round(x, 1) + 0.0:+.1f}"


def fmt(s):
    return "–" if s is None else f"{s[0]:.1f} ± {s[1]:.1f}"


def shape_name(ratio, g, ratios):
    name = "0 (spheres)" if g == 0.0 else pi_fraction(g)
    return name if len(ratios) == 1 or g == 0.0 else f"{ratio:g}, {name}"


def paper_text(ratio, g):
    p = paper_angle(ratio, g)
    if math.isfinite(p):
        return f"{p:g}"
    return f"≈ {PAPER_ELONGATED[1]:g}" if ratio == 0.5 and g == 1.0 else ""


def critical_by_seed(rows):
    return {int(r["seed"]): r["critical_angle_deg"] for r in rows if r["failed"] == 1}


def wall_times(run):
    """Wall seconds of the done cases of a sweep folder (empty for a run folder)."""
    seconds = []
    for path in sorted(glob.glob(os.path.join(run, "cases", "*", "status.toml"))):
        with open(path, "rb") as f:
            status = tomllib.load(f)
        if status.get("state") == "done":
            seconds.append(float(status["wall_seconds"]))
    return seconds


def main():
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    run = sys.argv[1]
    rows = read_repeats(run)
    if not rows:
        sys.exit(f"critical_angle_table.py: {run} has no finished repeat yet")
    ratios = sorted({r["r2_over_r1"] for r in rows if r["gamma2_over_pi"] != 0.0}) or [0.5]
    shapes = sorted({(r["r2_over_r1"], r["gamma2_over_pi"]) for r in rows},
                    key=lambda s: (s[1] != 0.0, s[0], s[1]))
    of = {s: [r for r in rows if (r["r2_over_r1"], r["gamma2_over_pi"]) == s] for s in shapes}

    print("| shape | Corey CSF | failed / repeats | critical angle (°, mean ± sd) | standard error (°) "
          "| angle of repose (°) | first slip (°) | paper (°) |")
    print("|---|---|---|---|---|---|---|---|")
    for s in shapes:
        sel = of[s]
        crit = mean_sd_se([r["critical_angle_deg"] for r in sel if r["failed"] == 1])
        print(f"| {shape_name(*s, ratios)} | {sel[0]['corey']:.3f} | {sum(r['failed'] == 1 for r in sel)} / "
              f"{len(sel)} | **{fmt(crit)}** | {'–' if crit is None else f'{crit[2]:.2f}'} "
              f"| {fmt(mean_sd_se([r['repose_angle_deg'] for r in sel]))} "
              f"| {fmt(mean_sd_se([r['slip_angle_deg'] for r in sel]))} | {paper_text(*s)} |")

    print("\nCritical angle of each seed (°):\n")
    for s in shapes:
        seeds = critical_by_seed(of[s])
        print(f"- {shape_name(*s, ratios)}: " + ", ".join(f"{k}: {a:.1f}" for k, a in sorted(seeds.items())))

    spheres = [s for s in shapes if s[1] == 0.0]
    if spheres:
        base = critical_by_seed(of[spheres[0]])
        b = mean_sd_se(list(base.values()))
        print("\nRise over the spheres (°): difference of the means ± its standard error; "
              "paired over common seeds:\n")
        for s in shapes:
            if s[1] == 0.0:
                continue
            mine = critical_by_seed(of[s])
            m = mean_sd_se(list(mine.values()))
            if m is None or b is None:
                continue
            common = sorted(set(mine) & set(base))
            paired = mean_sd_se([mine[k] - base[k] for k in common])
            text = "no common seed" if paired is None else (
                f"paired {signed(paired[0])} ± {paired[2]:.1f} over {paired[3]} seeds")
            print(f"- {shape_name(*s, ratios)}: {signed(m[0] - b[0])} ± {math.hypot(m[2], b[2]):.1f}; {text}")

    seconds = wall_times(run)
    if seconds:
        # status.toml holds the last attempt of a case: a case resumed from a checkpoint counts its last part only.
        print(f"\nWall time of the {len(seconds)} done cases (each case's last attempt): {sum(seconds) / 3600:.2f} h "
              f"of one worker in all ({min(seconds):.0f}–{max(seconds):.0f} s per case, "
              f"mean {statistics.mean(seconds):.0f} s)")


if __name__ == "__main__":
    main()
