#!/usr/bin/env python3
"""Compares the critical angles of two critical-angle run folders seed by seed (e.g. the plain protocol
against a faster one), using each folder's finished repeats (repeats/*.csv), and prints a Markdown table:
per shape and seed both angles and their difference, then per shape n, mean and sd of each, of the paired
differences and how many pairs agree within 0.2°, and the holds of
each climb (every hold up to the failure, the angle of repose left out) with their ratio: the speed-up of B.
A folder may be a run folder or a sweep folder (its cases/*/repeats/*.csv).

Usage: python3 tools/compare_critical_angle.py RUN_A RUN_B [RUN_A2 RUN_B2 ...]
"""
import csv
import glob
import os
import statistics
import sys


def climb_holds(path):
    """Holds of the repeat's climb (bracket and refine) from its holds log; None without one."""
    holds = path[:-len(".csv")] + ".holds.csv"
    if not os.path.exists(holds):
        return None
    with open(holds) as f:
        return sum(1 for r in csv.DictReader(f) if r["phase"] != "repose")


def repeats(run):
    rows, climbs = {}, {}
    paths = (glob.glob(os.path.join(run, "repeats", "*.csv"))
             + glob.glob(os.path.join(run, "cases", "*", "repeats", "*.csv")))
    for path in paths:
        if path.endswith(".holds.csv"):
            continue
        with open(path) as f:
            for r in csv.DictReader(f):
                key = (float(r["r2_over_r1"]), float(r["gamma2_over_pi"]), int(r["seed"]))
                rows[key] = float(r["critical_angle_deg"])
                climbs[key] = climb_holds(path)
    return rows, climbs


def fmt(x, sign=""):
    """mean ± sd of x (the value alone for one, – for none), one decimal."""
    if not x:
        return "–"
    return f"{statistics.mean(x):{sign}.1f} ± {statistics.stdev(x):.1f}" if len(x) > 1 else f"{x[0]:{sign}.1f}"


def main():
    args = sys.argv[1:]
    if len(args) < 2 or len(args) % 2:
        sys.exit(__doc__)
    print("| shape (R2/R1, γ2/π) | seed | A (°) | B (°) | B − A (°) |")
    print("|---|---|---|---|---|")
    per_shape = {}
    holds_a = holds_b = 0
    for a_dir, b_dir in zip(args[0::2], args[1::2]):
        (a, ca), (b, cb) = repeats(a_dir), repeats(b_dir)
        for key in sorted(set(a) | set(b)):
            if key in a and key in b and ca[key] is not None and cb[key] is not None:
                holds_a += ca[key]
                holds_b += cb[key]
            ra, rb = a.get(key), b.get(key)
            d = f"{rb - ra:+.1f}" if ra is not None and rb is not None else "–"
            fa = f"{ra:.1f}" if ra is not None else "–"
            fb = f"{rb:.1f}" if rb is not None else "–"
            print(f"| {key[0]:g}, {key[1]:g} | {key[2]} | {fa} | {fb} | {d} |")
            s = per_shape.setdefault(key[:2], ([], [], []))
            if ra is not None:
                s[0].append(ra)
            if rb is not None:
                s[1].append(rb)
            if ra is not None and rb is not None:
                s[2].append(rb - ra)
    print()
    print("| shape (R2/R1, γ2/π) | n A | mean ± sd A (°) | n B | mean ± sd B (°) | pairs "
          "| B − A, mean ± sd (°) | pairs within 0.2° |")
    print("|---|---|---|---|---|---|---|---|")
    for key, (xa, xb, d) in sorted(per_shape.items()):
        within = sum(1 for x in d if abs(x) <= 0.2 + 1e-9)
        print(f"| {key[0]:g}, {key[1]:g} | {len(xa)} | {fmt(xa)} | {len(xb)} | {fmt(xb)} | {len(d)} | {fmt(d, '+')} "
              f"| {within if d else '–'} |")
    if holds_b:
        print()
        print(f"Climb holds over the repeats in both: A {holds_a}, B {holds_b}: B is {holds_a / holds_b:.2f}x faster")


if __name__ == "__main__":
    main()
