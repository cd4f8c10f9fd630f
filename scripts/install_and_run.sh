#!/usr/bin/env bash
# The README's first command: install packages, build a Release binary, run the built-in default case, plot it.
set -euo pipefail
cd "$(dirname "$0")/.."

scripts/setup.sh
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build build -j"$(nproc)" --target sheetflow

out=runs/default
./build/sheetflow run --output "$out" --overwrite
/usr/bin/python3 tools/plot_run.py "$out"
echo
echo "results: $(pwd)/$out/  (case.resolved.toml, timeseries.csv, final_state.csv, summary.json)"
echo "plots:   $(pwd)/$out/timeseries.png  $(pwd)/$out/bed.png"
