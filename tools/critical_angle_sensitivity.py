#!/usr/bin/env python3
"""The critical angle's sensitivity to each setting of a sensitivity sweep, against the reference sweep's cases of
the same shape and seed (e.g. examples/critical_angle_sensitivity_bracket.sweep.toml against
examples/critical_angle_protocol.sweep.toml). Reads both folders' sweep.csv (finished cases only) and prints a
Markdown table, one row per setting and shape: how many seeds have both runs, the setting's angle and the
reference's over those seeds (mean ± sd), and the paired difference with its standard error and t = mean / SE
(|t| > 2.8 is p < 0.05 for 4 degrees of freedom, two-sided; none when every seed differs alike, e.g. a setting
that changed nothing: "0, every seed equal").

Usage: python3 tools/critical_angle_sensitivity.py REFERENCE_SWEEP SENSITIVITY_SWEEP [COLUMN]
COLUMN is the sensitivity sweep's column naming the setting ("setting" unless given).
"""
import csv
import math
import os
import statistics
import sys

from compare_critical_angle import fmt as spread  # mean ± sd, one decimal


def finished(sweep):
    """The rows of the sweep's sweep.csv whose case is done and has a critical angle."""
    with open(os.path.join(sweep, "sweep.csv")) as f:
        rows = [r for r in csv.DictReader(f) if r["status"] == "done"]
    return [r for r in rows if r["critical_angle_deg"] not in ("", "nan")]


def shape_and_seed(row):
    return float(row["r2_over_r1"]), float(row["gamma2_over_pi"]), int(row["seed"])


def sensitivities(reference_rows, rows, column="setting"):
    """Per setting and shape, in the order of first appearance: (setting, shape, pairs [(angle, reference angle)])."""
    reference = {shape_and_seed(r): float(r["critical_angle_deg"]) for r in reference_rows}
    out = {}
    for r in rows:
        if column not in r:
            sys.exit(f"the sweep has no column {column!r}; its columns: {', '.join(r)}")
        key = shape_and_seed(r)
        pairs = out.setdefault((r[column], key[:2]), [])
        if key in reference:
            pairs.append((float(r["critical_angle_deg"]), reference[key]))
    return [(name, shape, pairs) for (name, shape), pairs in out.items()]


def paired(pairs):
    """(mean, standard error, t) of the differences setting - reference; None for SE and t below two pairs."""
    d = [a - b for a, b in pairs]
    mean = statistics.mean(d)
    if len(d) < 2:
        return mean, None, None
    se = statistics.stdev(d) / math.sqrt(len(d))
    return mean, se, (mean / se if se > 0 else None)  # no t for differences that are all equal


def main():
    args = sys.argv[1:]
    if len(args) not in (2, 3):
        sys.exit(__doc__)
    column = args[2] if len(args) == 3 else "setting"
    print("| setting | shape (R2/R1, γ2/π) | seeds | angle (°) | reference, same seeds (°) | difference (°) "
          "| SE (°) | t |")
    print("|---|---|---|---|---|---|---|---|")
    for name, (ratio, gamma), pairs in sensitivities(finished(args[0]), finished(args[1]), column):
        if not pairs:
            print(f"| {name} | {ratio:g}, {gamma:g} | 0 | – | – | – | – | – |")
            continue
        mean, se, t = paired(pairs)
        se_text = "–" if se is None else f"{se:.1f}"
        t_text = "–" if t is None else f"{t:+.1f}"
        if all(a == b for a, b in pairs):
            mean_text = "0, every seed equal"
        else:
            mean_text = f"{mean:+.1f}"
        print(f"| {name} | {ratio:g}, {gamma:g} | {len(pairs)} | {spread([a for a, _ in pairs])} | "
              f"{spread([b for _, b in pairs])} | {mean_text} | {se_text} | {t_text} |")


if __name__ == "__main__":
    main()
