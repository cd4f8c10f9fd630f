#!/usr/bin/python3
"""Reads the logs of bench/compare.sh and prints the comparison table and the sanity check.

    report.py WORKDIR TIMED_STEPS REPEATS TOLERANCE_PERCENT

Logs: WORKDIR/{sheetflow,lammps,liggghts}_{spheres,composites}.log, WORKDIR/params.txt, WORKDIR/load_*.txt.
The table (markdown) is also written to WORKDIR/table.md.
"""
import re
import statistics
import sys

work, timed, repeats, tol = sys.argv[1], int(sys.argv[2]), int(sys.argv[3]), float(sys.argv[4])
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


params = dict(l.strip().split("=", 1) for l in open(f"{work}/params.txt") if "=" in l)
results = {}
for prob, bpb in PROBLEMS:
    for code in CODES:
        text = read(f"{work}/{code}_{prob}.log")
        if text is None:
            continue
        try:
            r = parse_sheetflow(text) if code.startswith("sheetflow") else parse_md(text, bpb)
        except (KeyError, ValueError):
            r = None
        if r is None or len(r["walls"]) < 1:
            print(f"WARNING: no result in {work}/{code}_{prob}.log")
            continue
        r["median"] = statistics.median(r["walls"])
        r["body_rate"] = r["bodies"] * timed / r["median"]
        r["ball_rate"] = r["balls"] * timed / r["median"]
        load = read(f"{work}/load_{code}_{prob}.txt")
        r["load"] = load.strip().split("load average:")[-1].strip() if load else "?"
        results[(code, prob)] = r

lines = []
lines.append(f"Same law and numbers in every code: linear spring-dashpot, k_n = 8000 N/m, k_t = 2/7 k_n = 2285.7 N/m, "
             f"e = 0.8 (force-limited law, damping ratio beta = {float(params['beta']):.5f}: gamma_n = 2 beta sqrt(m* k_n); "
             f"per unit m*: {float(params['gn_pp']):.1f} 1/s grain-grain, {float(params['gn_pw']):.1f} 1/s grain-wall), "
             f"gamma_t = 0.5 gamma_n, mu = 0.5, dt = 1.69e-6 s, skin 0.22 mm, rho = 2650 kg/m3, one core; "
             f"timed: {repeats} consecutive runs of {timed} steps on the settled bed, median wall time.")
lines.append("")
lines.append("| code | problem | bodies | balls | contacts/ball | steps | wall s (median of %d) | all repeats, s | body-steps/s | ball-steps/s | sheetflow ÷ this code (body-steps/s; > 1: sheetflow faster) | load avg at start |" % repeats)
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
lines.append("")
lines.append(f"Sanity check (final state of the timed runs; flagged when more than {tol:g} % from sheetflow):")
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
