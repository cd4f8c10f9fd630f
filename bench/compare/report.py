#!/usr/bin/python3
"""Reads the logs of bench/compare.sh and prints the comparison table and the sanity check.

    report.py WORKDIR TIMED_STEPS REPEATS TOLERANCE_PERCENT [ROUNDS]

Logs: WORKDIR/{sheetflow,sheetflow_2threads,lammps,liggghts}_{spheres,composites}.log (round 1) and, with
ROUNDS > 1, the same names with _r2, _r3, ... before .log; WORKDIR/params.txt, WORKDIR/load_*.txt. With one
round the table gives each code's median of its REPEATS timed runs; with several, the median over the rounds of
those medians, and a second table the ratios within each round and their median. The tables (markdown) are
also written to WORKDIR/table.md.
"""
import re
import statistics
import sys

work, timed, repeats, tol = sys.argv[1], int(sys.argv[2]), int(sys.argv[3]), float(sys.argv[4])
rounds = int(sys.argv[5]) if len(sys.argv) > 5 else 1
CODES = ["sheetflow", "sheetflow_2threads", "lammps", "liggghts"]
PROBLEMS = [("spheres", 1), ("composites", 2)]   # balls per body


def read(path):
    try:
        with open(path, errors="replace") as f:
            return f.read()
    except OSError:
        return None


def parse_sheetflow(text):
    kv = dict(re.findall(r"^(\w+)=(\S+)$", text, re.M))
    walls = [float(x) for x in re.findall(r"^timed repeat=\d+ steps=\d+ wall_s=(\S+)$", text, re.M)]
    return {"bodies": int(kv["bodies"]), "balls": int(kv["balls"]), "walls": walls,
            "cpb": float(kv["contacts_per_ball"]), "height": float(kv["bed_height_m"]),
            "wpb": float(kv["wall_contacts_per_ball"]), "ke": float(kv["ke_ratio"]),
            "settle_ke": float(kv["settle_ke_ratio"])}


def parse_md(text, balls_per_body):
    loops = re.findall(r"^Loop time of (\S+) on 1 procs for (\d+) steps with (\d+) atoms", text, re.M)
    final = re.search(r"^FINAL ke_ratio=(\S+) height=(\S+) cpb=(\S+) wall_per_ball=(\S+)", text, re.M)
    settled = re.search(r"^SETTLED ke_ratio=(\S+)", text, re.M)
    if not loops or not final:
        return None
    timed_loops = [l for l in loops[1:] if int(l[1]) == timed][-repeats:]
    atoms = int(loops[-1][2])
    return {"bodies": atoms // balls_per_body, "balls": atoms, "walls": [float(l[0]) for l in timed_loops],
            "cpb": float(final.group(3)), "height": float(final.group(2)), "wpb": float(final.group(4)),
            "ke": float(final.group(1)), "settle_ke": float(settled.group(1)) if settled else float("nan")}


def suffix(rnd):
    return "" if rnd == 1 else f"_r{rnd}"


def read_round(rnd):
    """Each code's result on each problem in round rnd (1-based), keyed by (code, problem)."""
    out = {}
    for prob, bpb in PROBLEMS:
        for code in CODES:
            path = f"{work}/{code}_{prob}{suffix(rnd)}.log"
            text = read(path)
            if text is None:
                continue
            try:
                r = parse_sheetflow(text) if code.startswith("sheetflow") else parse_md(text, bpb)
            except (KeyError, ValueError):
                r = None
            if r is None or len(r["walls"]) < 1:
                print(f"WARNING: no result in {path}")
                continue
            r["median"] = statistics.median(r["walls"])
            load = read(f"{work}/load_{code}_{prob}{suffix(rnd)}.txt")
            r["load"] = load.strip().split("load average:")[-1].strip() if load else "?"
            out[(code, prob)] = r
    return out


params = dict(l.strip().split("=", 1) for l in open(f"{work}/params.txt") if "=" in l)
by_round = [read_round(k) for k in range(1, rounds + 1)]
# The table's entry of a code: round 1's result, its time the median over the rounds of each round's median and
# its repeats those of every round (a single round: exactly that round's result).
results = {}
for key, first in by_round[0].items():
    r = dict(first)
    kept = [rr[key] for rr in by_round if key in rr]
    r["median"] = statistics.median(k["median"] for k in kept)
    r["walls"] = [w for k in kept for w in k["walls"]]
    r["load"] = ", ".join(k["load"] for k in kept) if len(kept) > 1 else first["load"]
    r["body_rate"] = r["bodies"] * timed / r["median"]
    r["ball_rate"] = r["balls"] * timed / r["median"]
    results[key] = r

lines = []
lines.append(f"Same law and numbers in every code: linear spring-dashpot, k_n = 8000 N/m, k_t = 2/7 k_n = 2285.7 N/m, "
             f"e = 0.8 (force-limited law, damping ratio beta = {float(params['beta']):.5f}: gamma_n = 2 beta sqrt(m* k_n); "
             f"per unit m*: {float(params['gn_pp']):.1f} 1/s grain-grain, {float(params['gn_pw']):.1f} 1/s grain-wall), "
             f"gamma_t = 0.5 gamma_n, mu = 0.5, dt = 1.69e-6 s, skin 0.22 mm, rho = 2650 kg/m3, one core; "
             f"timed: {repeats} consecutive runs of {timed} steps on the settled bed, median wall time.")
lines.append("")
median_of = f"median of {repeats}" if rounds == 1 else f"median over {rounds} rounds of the medians of {repeats}"
lines.append(f"| code | problem | bodies | balls | contacts/ball | steps | wall s ({median_of}) | all repeats, s | body-steps/s | ball-steps/s | sheetflow ÷ this code (body-steps/s; > 1: sheetflow faster) | load avg at start |")
lines.append("|---|---|---|---|---|---|---|---|---|---|---|---|")
for prob, _ in PROBLEMS:
    sf = results.get(("sheetflow", prob))
    for code in CODES:
        r = results.get((code, prob))
        if r is None:
            lines.append(f"| {code} | {prob} | — | — | — | — | not run / failed | | | | | |")
            continue
        if code == "sheetflow":
            ratio = "1 (reference)"
        elif code == "sheetflow_2threads":  # the other way round: the speed-up of two threads over one
            ratio = f"2 threads ÷ 1 thread: {r['body_rate'] / sf['body_rate']:.2f}" if sf else "—"
        else:
            ratio = f"{sf['body_rate'] / r['body_rate']:.2f}" if sf else "—"
        lines.append(f"| {code} | {prob} | {r['bodies']} | {r['balls']} | {r['cpb']:.3f} | {timed} | {r['median']:.3f} | "
                     f"{', '.join(f'{w:.3f}' for w in r['walls'])} | {r['body_rate'] / 1e6:.2f} M | {r['ball_rate'] / 1e6:.2f} M | "
                     f"{ratio} | {r['load']} |")
if rounds > 1:
    # Ratios within each round: the codes of one round ran minutes apart, those of different rounds up to an
    # hour apart, so a drift of the machine's speed cancels better in these than in the ratio of the medians.
    lines.append("")
    lines.append(f"Ratios within each round (the codes in reverse order every other round) and their median over the {rounds} rounds:")
    lines.append("")
    lines.append("| problem | ratio | " + " | ".join(f"round {k}" for k in range(1, rounds + 1)) + " | median |")
    lines.append("|---|---|" + "---|" * rounds + "---|")
    for prob, _ in PROBLEMS:
        for code in CODES[1:]:
            label = ("sheetflow 2 threads ÷ 1 thread" if code == "sheetflow_2threads"
                     else f"sheetflow ÷ {code}")
            ratios = []
            for rr in by_round:
                sf, other = rr.get(("sheetflow", prob)), rr.get((code, prob))
                if sf is None or other is None:
                    ratios.append(None)
                    continue
                # body-steps/s of the numerator over the denominator's: a ratio of wall times, the other way round
                ratios.append(sf["median"] / other["median"] if code == "sheetflow_2threads"
                              else other["median"] / sf["median"])
            known = [x for x in ratios if x is not None]
            if not known:
                continue
            cells = " | ".join("—" if x is None else f"{x:.2f}" for x in ratios)
            lines.append(f"| {prob} | {label} | {cells} | **{statistics.median(known):.2f}** |")
lines.append("")
lines.append(f"Sanity check (final state of the timed runs of round 1; flagged when more than {tol:g} % from sheetflow):")
lines.append("")
lines.append("| code | problem | bed height 2<z_cm>, mm | vs sheetflow | contacts/ball | vs sheetflow | wall contacts/ball | KE/(N m g d) after settling | at the end | check |")
lines.append("|---|---|---|---|---|---|---|---|---|---|")
flags = 0
for prob, _ in PROBLEMS:
    sf = results.get(("sheetflow", prob))
    for code in CODES:
        r = results.get((code, prob))
        if r is None:
            continue
        if sf and code != "sheetflow":
            dh = 100.0 * (r["height"] / sf["height"] - 1.0) if sf["height"] > 0 else float("nan")
            dc = 100.0 * (r["cpb"] / sf["cpb"] - 1.0) if sf["cpb"] > 0 else float("nan")
            ok = abs(dh) <= tol and abs(dc) <= tol  # False for nan
            flags += not ok
            dhs, dcs, chk = f"{dh:+.1f} %", f"{dc:+.1f} %", "ok" if ok else "**FLAG**"
        else:
            dhs = dcs = "—"
            chk = "reference"
        lines.append(f"| {code} | {prob} | {1e3 * r['height']:.3f} | {dhs} | {r['cpb']:.3f} | {dcs} | {r['wpb']:.4f} | "
                     f"{r['settle_ke']:.2g} | {r['ke']:.2g} | {chk} |")
text = "\n".join(lines)
print(text)
with open(f"{work}/table.md", "w") as f:
    f.write(text + "\n")
if flags:
    print(f"\nSANITY FLAG: {flags} bed(s) differ from sheetflow by more than {tol:g} % in height or contacts per ball")
