#!/usr/bin/env bash
# Cross-code benchmark: the same dense, settled, periodic beds in sheetflow, LAMMPS and LIGGGHTS, run one after
# the other on one core; prints a table of timed wall seconds and throughput plus a sanity check of the settled
# beds (bench/compare/RESULTS.md).
#
#   bench/compare.sh
#
# (a) 4000 frictional spheres, d = 1.1 mm; (b) 2000 beach-sand composites (r2/r1 = 0.5, gamma2 = 0.625 pi,
# d_n = 1.1 mm); quartz, linear spring-dashpot with Coulomb-capped tangential spring, floor wall z = 0, gravity.
# Per code and problem: build the bed, settle it (not timed), then REPEATS consecutive timed runs of
# TIMED_STEPS steps; the table gives the median.
#
# Environment: CORE (the core everything is pinned to, default 1), SETTLE_SPHERES (default 80000 steps = 0.135 s),
# SETTLE_COMPOSITES (default 150000 steps = 0.25 s), TIMED_STEPS (default 2000), REPEATS (default 3),
# TOLERANCE (sanity-check tolerance in per cent, default 5), PROBLEMS (default "spheres composites"),
# CODES (default "sheetflow sheetflow_2threads lammps liggghts"; sheetflow_2threads runs on cores 0 and 1),
# ROUNDS (default 1): the whole set of runs that many times, the codes in reverse order every other round, and
# the ratios taken within each round (runs minutes apart) with their median over the rounds: on a machine whose
# speed drifts over minutes, the measure to quote (ROUNDS=3 takes about three times as long).
#
# LAMMPS and LIGGGHTS are benchmark tools only: this script installs the Debian packages `lammps` and
# `liggghts` (apt-get, needs root or sudo) when `lmp` or `liggghts` is missing; nothing else in the project
# needs them. sheetflow is built in build-compare/ (Release, target sheetflow_compare_bed); inputs, logs and the
# table go to build-compare/compare/.
set -euo pipefail

here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
src="$(dirname "$here")"
build="$src/build-compare"
work="$build/compare"
core="${CORE:-1}"
settle_spheres="${SETTLE_SPHERES:-80000}"
settle_composites="${SETTLE_COMPOSITES:-150000}"
timed="${TIMED_STEPS:-2000}"
repeats="${REPEATS:-3}"
tolerance="${TOLERANCE:-5}"
problems="${PROBLEMS:-spheres composites}"
codes="${CODES:-sheetflow sheetflow_2threads lammps liggghts}"
rounds="${ROUNDS:-1}"
[[ $rounds =~ ^[1-9][0-9]*$ ]] || { echo "ROUNDS must be a positive whole number, not '$rounds'" >&2; exit 2; }
py=/usr/bin/python3
pin=(taskset -c "$core")

# ---- the peer codes (Debian packages) ----
if ! command -v lmp >/dev/null || ! command -v liggghts >/dev/null; then
  echo "installing the Debian packages lammps and liggghts (benchmark tools only) ..."
  if [[ $(id -u) -eq 0 ]]; then apt-get install -y lammps liggghts; else sudo apt-get install -y lammps liggghts; fi
fi

# ---- sheetflow's benchmark executable ----
if [[ ! -f "$build/CMakeCache.txt" ]]; then
  cmake -S "$src" -B "$build" -DCMAKE_BUILD_TYPE=Release
fi
"${pin[@]}" cmake --build "$build" -j1 --target sheetflow_compare_bed
exe="$build/bench/sheetflow_compare_bed"

# ---- inputs ----
mkdir -p "$work"
cp "$here"/compare/*.toml "$here"/compare/*.lmp "$here"/compare/*.liggghts "$work"/
"$exe" --shape "$work/composites_2000.toml" >"$work/shape.txt"
"$py" "$here/compare/make_inputs.py" "$work" "$work/shape.txt" 0 "$timed" "$repeats"
# settling steps differ per problem: patch them into the two parameter files
sed -i "s/^variable settle_steps equal .*/variable settle_steps equal $settle_spheres/" "$work/params_spheres.in"
sed -i "s/^variable settle_steps equal .*/variable settle_steps equal $settle_composites/" "$work/params_composites.in"

# ---- versions and machine ----
{
  echo "date: $(date -u '+%Y-%m-%d %H:%M:%S UTC')"
  echo "machine: $(lscpu | sed -n 's/^Model name: *//p' | head -n 1), $(nproc) CPUs; pinned to core $core"
  echo "sheetflow: $(git -C "$src" rev-parse --short HEAD 2>/dev/null || echo '?')$(git -C "$src" diff --quiet -- src 2>/dev/null || echo ' + uncommitted changes in src/'), $(sed -n 's/^CMAKE_CXX_COMPILER:[A-Z]*=//p' "$build/CMakeCache.txt" | xargs -I{} sh -c '{} --version | head -n 1'), Release"
  echo "lammps: $(dpkg-query -W -f='${Version}' lammps 2>/dev/null) ($(lmp -h | sed -n 's/^Large-scale Atomic\/Molecular Massively Parallel Simulator - //p' | head -n 1))"
  echo "liggghts: $(dpkg-query -W -f='${Version}' liggghts 2>/dev/null) ($(echo 'quit' | liggghts -log none 2>/dev/null | head -n 1))"
} | tee "$work/versions.txt"

case_of() { [[ $1 == spheres ]] && echo spheres_4000.toml || echo composites_2000.toml; }
settle_of() { [[ $1 == spheres ]] && echo "$settle_spheres" || echo "$settle_composites"; }

# Round r's files carry the suffix _rR from the second round on (round 1: the names of a one-round run).
suffix_of() { [[ $1 -eq 1 ]] && echo "" || echo "_r$1"; }
reversed() { local out=""; for w in $1; do out="$w $out"; done; echo "$out"; }

cd "$work"
# Every code's logs of an earlier run: the table then holds only what this run measured (with PROBLEMS or CODES
# narrowed, the other rows are left out rather than read from old logs).
rm -f "$work"/{sheetflow,sheetflow_2threads,lammps,liggghts}_{spheres,composites}*.log "$work"/load_*.txt
for r in $(seq 1 "$rounds"); do
  order="$codes"
  [[ $((r % 2)) -eq 0 ]] && order="$(reversed "$codes")"
  sfx="$(suffix_of "$r")"
  [[ $rounds -gt 1 ]] && echo "== round $r of $rounds: $order"
  for p in $problems; do
    for c in $order; do
      log="$work/${c}_${p}${sfx}.log"
      uptime >"$work/load_${c}_${p}${sfx}.txt"
      echo "[$(date -u +%H:%M:%S)] $c $p (settle $(settle_of "$p") steps, then $repeats x $timed timed steps; load $(sed 's/.*load average: //' "$work/load_${c}_${p}${sfx}.txt")) -> $log"
      case $c in
        sheetflow) "${pin[@]}" "$exe" "$(case_of "$p")" "$(settle_of "$p")" "$timed" "$repeats" 0.00022 >"$log" 2>&1 ;;
        sheetflow_2threads)   # the same run on both cores: the OpenMP speed-up, threads spinning while they wait
          OMP_WAIT_POLICY="${OMP_WAIT_POLICY:-active}" SHEETFLOW_THREADS=2 taskset -c 0,1 "$exe" "$(case_of "$p")" "$(settle_of "$p")" "$timed" "$repeats" 0.00022 >"$log" 2>&1 ;;
        lammps)
          "${pin[@]}" lmp -in "$p.lmp" -log none -echo none -var rigid_file composites.rigid20 >"$log" 2>&1 || true
          if grep -q "Incorrect rigid body format" "$log"; then   # LAMMPS before 2021: 11-column infile
            "${pin[@]}" lmp -in "$p.lmp" -log none -echo none -var rigid_file composites.rigid11 >"$log" 2>&1 || true
          fi ;;
        liggghts) "${pin[@]}" liggghts -in "$p.liggghts" -log none -echo none >"$log" 2>&1 || true ;;
      esac
      grep -q -E "^ERROR" "$log" && { echo "  $c $p failed:"; grep -E "^ERROR" "$log" | head -n 3; }
    done
  done
done

echo
cat "$work/versions.txt"
echo
"$py" "$here/compare/report.py" "$work" "$timed" "$repeats" "$tolerance" "$rounds"
