#!/usr/bin/env bash
# Long-run check (not CI): a sheet-flow case for a full wave period under AddressSanitizer +
# UndefinedBehaviorSanitizer, once uninterrupted and once killed with SIGKILL at random moments and resumed
# each time from its checkpoint; the two runs' outputs must be equal (CSV bytes, snapshot values).
#
#   scripts/soak.sh [--case CASE.toml] [--kills N] [--work DIR] [--checkpoint-minutes M] [--seed S]
#
# Defaults: the quick King case (200 composites, one 4.64 s period: ~6 M steps), 6 kills at random moments
# 1-8 min apart, checkpoints every minute, work folder runs/soak. Takes about an hour per run on a free core
# (the two runs go side by side, one per core). Report: WORK/soak_report.txt.
set -euo pipefail
cd "$(dirname "$0")/.."

case_file=examples/king1991/quick.toml
kills=6
work=runs/soak
minutes=1
seed=$RANDOM
while (($#)); do
  case "$1" in
    --case) case_file=$2; shift 2 ;;
    --kills) kills=$2; shift 2 ;;
    --work) work=$2; shift 2 ;;
    --checkpoint-minutes) minutes=$2; shift 2 ;;
    --seed) seed=$2; shift 2 ;;
    *) echo "soak: unknown argument $1 (see the top of $0)" >&2; exit 2 ;;
  esac
done
RANDOM=$seed

scripts/setup.sh
cmake -S . -B build-asan -DCMAKE_BUILD_TYPE=RelWithDebInfo -DSHEETFLOW_WERROR=ON -DSHEETFLOW_SANITIZE=ON \
  -DSHEETFLOW_BUILD_BENCH=OFF >/dev/null
cmake --build build-asan -j"$(nproc)" --target sheetflow
bin="$PWD/build-asan/sheetflow"
export ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1

rm -rf "$work"
mkdir -p "$work"
report="$work/soak_report.txt"
log() { echo "$(date -u +%FT%TZ) $*" | tee -a "$report"; }
log "soak: case $case_file, $kills kills, checkpoints every $minutes min, seed $seed, binary $bin (ASan+UBSan)"

# The reference, uninterrupted, in the background.
"$bin" sheet-flow "$case_file" --output "$work/reference" --no-plot -q >"$work/reference.log" 2>&1 &
ref_pid=$!

# The killed run: started, killed with SIGKILL after a random 1-8 min, resumed, ... then left to finish.
start=("$bin" sheet-flow "$case_file" --output "$work/killed" --no-plot -q --checkpoint-minutes "$minutes")
resumes=0
for ((k = 1; k <= kills; k++)); do
  if ((k == 1)); then "${start[@]}" >>"$work/killed.log" 2>&1 & else "$bin" resume "$work/killed" -q --no-plot >>"$work/killed.log" 2>&1 & fi
  pid=$!
  wait_s=$((60 + RANDOM % 420))
  sleep "$wait_s"
  if ! kill -0 "$pid" 2>/dev/null; then
    log "the run ended before kill $k"
    wait "$pid" || { log "FAIL: the run exited with an error before kill $k (see $work/killed.log)"; exit 1; }
    break
  fi
  kill -KILL "$pid"
  wait "$pid" 2>/dev/null || true
  t=$(tail -n 1 "$work/killed/flux.csv.partial" 2>/dev/null | cut -d, -f1)
  log "kill $k (SIGKILL) after ${wait_s} s of this leg; last flux row t = ${t:-none} s"
  ((k < kills)) && ((resumes += 1))
done
if [ ! -f "$work/killed/summary.json" ]; then
  if ((kills == 0)); then "${start[@]}" >>"$work/killed.log" 2>&1 || { log "FAIL: the run failed"; exit 1; }
  else
    "$bin" resume "$work/killed" -q --no-plot >>"$work/killed.log" 2>&1 || { log "FAIL: the last resume failed (see $work/killed.log)"; exit 1; }
    ((resumes += 1))
  fi
fi
log "killed run finished after $resumes resumes"
wait "$ref_pid" || { log "FAIL: the reference run failed (see $work/reference.log)"; exit 1; }
log "reference run finished"

# Equal outputs: every CSV byte for byte, the snapshot datasets value for value.
status=0
# summary.json differs only in the wall time and the steps done by the last leg: compared without them.
grep -v '"wall_seconds"\|"steps"' "$work/reference/summary.json" >"$work/reference.summary" || true
grep -v '"wall_seconds"\|"steps"' "$work/killed/summary.json" >"$work/killed.summary" || true
if cmp -s "$work/reference.summary" "$work/killed.summary"; then log "equal: summary.json (but for wall_seconds, steps)"
else log "DIFFERENT: summary.json"; status=1; fi
for f in flux.csv cycles.csv profiles.csv final_state.csv; do
  if [ -f "$work/reference/$f" ] && cmp -s "$work/reference/$f" "$work/killed/$f"; then
    log "equal: $f ($(wc -c <"$work/reference/$f") bytes)"
  else
    log "DIFFERENT or missing: $f"; status=1
  fi
done
if /usr/bin/python3 tools/compare_snapshots.py "$work/reference/snapshots.h5" "$work/killed/snapshots.h5" | tee -a "$report"; then :; else status=1; fi
if grep -q "ERROR: AddressSanitizer\|runtime error:" "$work/reference.log" "$work/killed.log"; then
  log "FAIL: sanitizer reports in the logs"; status=1
fi
leftovers=$(find "$work/killed" -name '*.partial' -o -name '*.tmp.*' -o -name 'checkpoint.bin' | wc -l)
log "left-over .partial/.tmp/checkpoint files in the killed run: $leftovers"
((leftovers == 0)) || status=1
if ((status == 0)); then log "soak: PASSED — the run killed $kills times equals the uninterrupted one; nothing lost"
else log "soak: FAILED (see above)"; fi
exit $status
