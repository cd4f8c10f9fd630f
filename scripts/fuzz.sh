#!/usr/bin/env bash
# Fuzzes the case-file, CSV, state-file and checkpoint readers with libFuzzer under ASan+UBSan (fuzz/README.md).
#
#   scripts/fuzz.sh --smoke     CI: 5000 executions per target over fuzz/corpus, fixed seed; fails on any crash,
#                               sanitizer report, leak, input slower than 10 s or process above 2 GB
#   scripts/fuzz.sh [SECONDS]   campaign: SECONDS per target (default 300); new inputs go to build-fuzz/corpus/,
#                               crashes to build-fuzz/artifacts/; prints executions and coverage per target
#   scripts/fuzz.sh --seeds     rewrites fuzz/corpus/checkpoint/valid_*.bin (after a version or format change)
#
# Builds build-fuzz with clang (SHEETFLOW_FUZZ=ON). SHEETFLOW_FUZZ_JOBS sets the build's parallelism (nproc).
set -euo pipefail
cd "$(dirname "$0")/.."

mode="${1:-300}"
case "$mode" in
  --smoke | --seeds) ;;
  *[!0-9]* | "") echo "usage: scripts/fuzz.sh [SECONDS_PER_TARGET | --smoke | --seeds]" >&2; exit 2 ;;
esac

build=build-fuzz
targets=(case_text sizes_csv series_csv state_file checkpoint)
jobs="${SHEETFLOW_FUZZ_JOBS:-$(nproc)}"

# -O1: the sanitizers' usual level (fast enough, exact stacks); no NDEBUG, so asserts count as crashes.
CC=clang CXX=clang++ cmake -S . -B "$build" -DSHEETFLOW_FUZZ=ON -DSHEETFLOW_BUILD_TESTS=OFF \
  -DSHEETFLOW_BUILD_BENCH=OFF -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g" >/dev/null
cmake --build "$build" -j"$jobs" --target fuzzers

if [ "$mode" = --seeds ]; then
  "$build/fuzz/checkpoint_seeds" fuzz/corpus/checkpoint
  echo "fuzz: wrote fuzz/corpus/checkpoint/valid_*.bin"
  exit 0
fi

# Leaks are errors (libFuzzer checks after every input that allocated more than it freed).
export ASAN_OPTIONS="${ASAN_OPTIONS:-detect_leaks=1}"
export UBSAN_OPTIONS="${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}"
if [ -x /usr/lib/llvm-14/bin/llvm-symbolizer ]; then export ASAN_SYMBOLIZER_PATH=/usr/lib/llvm-14/bin/llvm-symbolizer; fi

# A hang (one input past 10 s) or a memory blow-up (2 GB, or one allocation above 1 GB) is a failure.
limits=(-timeout=10 -rss_limit_mb=2048 -malloc_limit_mb=1024)
failed=()
summary=()
for t in "${targets[@]}"; do
  extra=()
  [ "$t" = case_text ] && extra+=(-dict=fuzz/toml.dict)
  [ "$t" = checkpoint ] && extra+=(-max_len=16384)  # its seeds are ~13 kB checkpoints
  artifacts="$build/artifacts/$t"
  mkdir -p "$artifacts"
  if [ "$mode" = --smoke ]; then
    # New inputs go to a scratch folder (first), never into the repository's corpus.
    scratch="$build/smoke-corpus/$t"
    rm -rf "$scratch" && mkdir -p "$scratch"
    run=(-runs=5000 -seed=1)
  else
    scratch="$build/corpus/$t"
    mkdir -p "$scratch"
    run=(-max_total_time="$mode" -print_final_stats=1)
  fi
  log="$build/fuzz-$t.log"
  echo "fuzz: $t ${run[*]}"
  # stdin from /dev/null: a fuzzed case naming /dev/stdin as its sizes file must not wait for a terminal.
  if "$build/fuzz/${t}_fuzzer" "${run[@]}" "${limits[@]}" "${extra[@]}" -artifact_prefix="$artifacts/" \
    "$scratch" "fuzz/corpus/$t" </dev/null >"$log" 2>&1; then
    done_line="$(grep -E '^#[0-9]+[[:space:]]+DONE' "$log" | tail -1 || true)"
    summary+=("$(printf '%-11s %s' "$t" "${done_line:-(no DONE line; see $log)}")")
  else
    failed+=("$t")
    summary+=("$(printf '%-11s FAILED: see %s and %s' "$t" "$log" "$artifacts")")
    grep -E 'ERROR|SUMMARY|Test unit written|uncaught|sheetflow fuzz:' "$log" | head -20 >&2 || true
  fi
done

echo "fuzz: target      executions, coverage (cov: edges, ft: features), corpus"
printf '  %s\n' "${summary[@]}"
if ((${#failed[@]})); then
  echo "fuzz: FAILED: ${failed[*]}" >&2
  exit 1
fi
if [ "$mode" = --smoke ]; then
  echo "fuzz: smoke run passed (${#targets[@]} targets, 5000 executions each)"
else
  echo "fuzz: campaign passed ($mode s per target); new inputs in $build/corpus/ (merge the useful ones into"
  echo "      fuzz/corpus/ with: $build/fuzz/<target>_fuzzer -merge=1 fuzz/corpus/<target> $build/corpus/<target>)"
fi
