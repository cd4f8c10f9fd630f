#!/usr/bin/env bash
# The README's first command: install packages, build a Release binary, run the main job on its built-in
# default case (a short King sheet-flow run, examples/king1991/quick.toml) and plot it.
set -euo pipefail
cd "$(dirname "$0")/.."

scripts/setup.sh
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build build -j"$(nproc)" --target sheetflow

out=runs/quick
./build/sheetflow sheet-flow examples/king1991/quick.toml --output "$out" --overwrite
echo
echo "results: $(pwd)/$out/  (flux.csv, cycles.csv, profiles.csv, summary.json, final_state.csv, case.resolved.toml,"
echo "         snapshots.h5 with snapshots.xmf for ParaView; formats in docs/OUTPUTS.md)"
echo "plots:   $(pwd)/$out/flux.png  $(pwd)/$out/profiles.png"
