#!/usr/bin/env python3
"""Scored-cycle numbers of King sheet-flow runs, finished or still running (their .partial files).

Per run: mean and sd of Q over the scored first/second half cycles and periods (cycles.csv), the top slab's
extremes and lead over U (fraction of T) and the phase window where q > 5 % of its peak, per scored period, and the
phase-averaged first-half q (50 bins); for two runs, the ratios of the second to the first. Assumes the King
forcing (T = 4.64 s after 1.5 s of settling, the first period not scored). docs/VALIDATION.md section 7.

Usage: python3 tools/king_progress.py RUN_DIR [RUN_DIR]
"""
import csv, sys, os, numpy as np
from sheetflow_csv import result_path
def rd(path):
    """Rows of RUN/NAME (or its .partial), and whether it is the .partial; a torn last row is dropped."""
    p = result_path(os.path.dirname(path), os.path.basename(path))
    with open(p) as f:
        r = [row for row in csv.DictReader(f) if None not in row.values()]
    return r, p.endswith(".partial")
for run in sys.argv[1:]:
    cyc, part = rd(os.path.join(run, "cycles.csv"))
    flux, _ = rd(os.path.join(run, "flux.csv"))
    print(f"== {run} ({'partial' if part else 'finished'})")
    sc = [c for c in cyc if c["scored"] == "1"]
    for kind in ("first_half", "second_half", "period"):
        v = np.array([float(c["transport_m2"]) for c in sc if c["part"] == kind])
        pk = np.array([float(c["peak_rate_m2_per_s"]) for c in sc if c["part"] == kind])
        if len(v):
            print(f"  {kind}: n={len(v)} Q mean {v.mean():.3e} sd {v.std(ddof=1) if len(v)>1 else 0:.2e}  values {' '.join(f'{x:.3e}' for x in v)}  peak mean {pk.mean():.3e}")
    t = np.array([float(r["time_s"]) for r in flux]); U = np.array([float(r["free_stream_m_per_s"]) for r in flux])
    q = np.array([float(r["transport_rate_m2_per_s"]) for r in flux]); top = np.array([float(r["top_slab_velocity_m_per_s"]) for r in flux])
    th = np.array([float(r["sheet_thickness_m"]) for r in flux]); bed = np.array([float(r["bed_surface_m"]) for r in flux])
    m = t >= 6.14
    if m.any():
        print(f"  scored part t {t[m][0]:.2f}-{t[m][-1]:.2f}: top slab max {top[m].max():.3f} min {top[m].min():.3f}; sheet thickness max {th[m].max()*1e3:.2f} mm; bed surface {bed[m].min()*1e3:.2f}-{bed[m].max()*1e3:.2f} mm; q max {q[m].max():.3e} min {q[m].min():.3e}")

# Phase-averaged q over the scored periods (first half cycle), and the top slab's lead over U.
T = 4.64; t0 = 1.5; first_scored = t0 + T
avg = {}
for run in sys.argv[1:]:
    flux, _ = rd(os.path.join(run, "flux.csv"))
    t = np.array([float(r["time_s"]) for r in flux]); q = np.array([float(r["transport_rate_m2_per_s"]) for r in flux])
    U = np.array([float(r["free_stream_m_per_s"]) for r in flux]); top = np.array([float(r["top_slab_velocity_m_per_s"]) for r in flux])
    nper = int((t[-1] - first_scored) // T)
    if nper < 1:
        continue
    bins = np.linspace(0, 1, 51)
    acc = np.zeros(50); cnt = np.zeros(50)
    leads = []
    for k in range(nper):
        a = first_scored + k * T
        m = (t >= a) & (t < a + T)
        ph = (t[m] - a) / T
        idx = np.minimum((ph * 50).astype(int), 49)
        np.add.at(acc, idx, q[m]); np.add.at(cnt, idx, 1)
        # lead of the top slab's max over U's max (fraction of T)
        leads.append(((t[m][np.argmax(U[m])] - t[m][np.argmax(top[m])]) / T, (t[m][np.argmin(U[m])] - t[m][np.argmin(top[m])]) / T,
                      top[m].max(), top[m].min()))
        # fraction of period with q > 5% of the half cycle's peak
        h = m & (t < a + T / 2)
        pk = q[h].max(); above = (t[h][q[h] > 0.05 * pk] - a) / T
        print(f"  {run} period {k}: top max {top[m].max():.3f} min {top[m].min():.3f} lead at max {leads[-1][0]:.3f} T at min {leads[-1][1]:.3f} T; q>5% of peak phase {above.min():.3f}-{above.max():.3f}")
    mean = acc / np.maximum(cnt, 1)
    avg[run] = mean
    first = mean[:25]
    print(f"  {run}: {nper} scored periods; phase-averaged q peak (first half) {first.max():.3e} at phase {(np.argmax(first)+0.5)/50:.2f}; mean q over first half x T/2 = {first.mean()*T/2:.3e} m2")
if len(avg) == 2:
    (ra, a), (rb, b) = list(avg.items())
    print(f"  peak ratio {rb} / {ra}: {b[:25].max()/a[:25].max():.3f}; half-cycle ratio {b[:25].mean()/a[:25].mean():.3f}")
