#!/usr/bin/env bash
# Where the time of one step goes on the settled beds (docs/PERFORMANCE.md, "Profile").
#
#   bench/profile.sh                      # beds spheres_2000 and composites_1000
#   bench/profile.sh spheres_500 ...      # other beds of bench/dense_bed_bench.cpp
#
# Profiles the Release benchmark binary of build-bench/ as built by bench/run.sh (run that first, so that
# the settled beds are cached): perf time samples of SettledBed/<bed> (5 s of steps), then a callgrind
# instruction count of exactly 100 steps (collection switched on only inside Simulation::step). Outputs go
# to build-bench/profile/. Needs linux-perf and valgrind (apt-get install -y linux-perf valgrind).
set -euo pipefail

here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
src="$(dirname "$here")"
build="${BUILD_DIR:-$src/build-bench}"
bin="$build/bench/sheetflow_bench"
out="$build/profile"
mkdir -p "$out"
[[ -x "$bin" ]] || { echo "no $bin: run bench/run.sh first" >&2; exit 1; }
beds=("$@")
[[ ${#beds[@]} -gt 0 ]] || beds=(spheres_2000 composites_1000)

for bed in "${beds[@]}"; do
  echo "=== $bed: perf, time samples (software cpu-clock where the machine has no hardware counters)"
  perf record -F 1999 -o "$out/perf_$bed.data" -- "$bin" --benchmark_filter="SettledBed/$bed/" \
    --benchmark_min_time=5 >/dev/null 2>"$out/perf_$bed.log"
  perf report -i "$out/perf_$bed.data" --stdio --sort=symbol --percent-limit=0.3 2>/dev/null |
    grep -v -e '^#' -e '^$' | sed 's/ *$//'

  echo "=== $bed: callgrind, instructions of 100 steps inside Simulation::step"
  valgrind --tool=callgrind --callgrind-out-file="$out/callgrind_$bed.out" \
    --toggle-collect='sheetflow::Simulation::step()' "$bin" --benchmark_filter="SettledBed/$bed/" \
    --benchmark_min_time=0.01 >/dev/null 2>"$out/callgrind_$bed.log"
  callgrind_annotate --auto=no "$out/callgrind_$bed.out" | sed -n '/file:function/,$p' | grep -v -e '^-' -e '^$' |
    head -n 16
done

# Pair loop against wall loop inside the contact forces: instructions per add_contact_forces call with the
# floor wall and with the walls removed (StepPart benchmarks; same settled state, same pair list).
ir_per_call() {
  python3 - "$1" <<'PY'
import re, sys
names, current, calls, total = {}, None, 0, 0
for line in open(sys.argv[1]):
    m = re.match(r'cfn=\((\d+)\)(?: (.*))?', line)
    if m:
        if m.group(2): names[m.group(1)] = m.group(2)
        current = names.get(m.group(1), '')
        continue
    m = re.match(r'calls=(\d+)', line)
    if m and 'add_contact_forces' in (current or ''): calls += int(m.group(1))
    if line.startswith('totals:') or line.startswith('summary:'): total = int(line.split()[1])
print(f'{total / calls:.0f} instructions per call ({calls} calls)')
PY
}
for bed in "${beds[@]}"; do
  "$bin" --benchmark_list_tests --benchmark_filter="StepPart/$bed/" 2>/dev/null | grep -q . || continue
  for part in contact_forces contact_pairs_only; do
    valgrind --tool=callgrind --callgrind-out-file="$out/callgrind_${bed}_$part.out" \
      --toggle-collect='sheetflow::ContactStats sheetflow::add_contact_forces*' "$bin" \
      --benchmark_filter="StepPart/$bed/$part/" >/dev/null 2>"$out/callgrind_${bed}_$part.log"
    echo "=== $bed $part: $(ir_per_call "$out/callgrind_${bed}_$part.out")"
  done
done
