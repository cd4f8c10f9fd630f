#!/usr/bin/env bash
# Builds and runs the settled-bed benchmarks (docs/PERFORMANCE.md).
#
#   bench/run.sh                       # configure build-bench/ (Release) if absent, build, run, print the table
#   bench/run.sh --benchmark_filter=SettledBed/spheres_2000   # extra arguments go to the benchmark program
#
# The first run settles each bed once (about 6 minutes on 2 cores, not timed) and caches the settled states
# in build-bench/bench/settled_beds/; later runs reuse them and take about 1.5 minutes. Set BUILD_DIR to use
# another build folder, JOBS for the build parallelism (default 2), REPETITIONS for the number of repeats
# of each benchmark (default 3; mean, median, stddev and cv are reported).
set -euo pipefail

here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
src="$(dirname "$here")"
build="${BUILD_DIR:-$src/build-bench}"
jobs="${JOBS:-2}"
repetitions="${REPETITIONS:-3}"

if [[ ! -f "$build/CMakeCache.txt" ]]; then
  cmake -S "$src" -B "$build" -DCMAKE_BUILD_TYPE=Release
fi
cmake --build "$build" -j"$jobs" --target sheetflow_bench

echo "machine: $(lscpu | sed -n 's/^Model name: *//p' | head -n 1), $(nproc) CPUs"
cxx="$(sed -n 's/^CMAKE_CXX_COMPILER:[A-Z]*=//p' "$build/CMakeCache.txt")"
echo "compiler: $("$cxx" --version | head -n 1)"
echo "flags: $(sed -n 's/^CXX_FLAGS = //p' "$build/CMakeFiles/sheetflow_core.dir/flags.make")"
"$build/bench/sheetflow_bench" --benchmark_counters_tabular=true --benchmark_min_time=2 --benchmark_repetitions="$repetitions" \
  --benchmark_report_aggregates_only=true "$@"
