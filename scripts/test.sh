#!/usr/bin/env bash
# The README's second command (and CI): build with warnings as errors and run every test, then again
# under AddressSanitizer + UndefinedBehaviorSanitizer, then a short fuzzing of the readers.
set -euo pipefail
cd "$(dirname "$0")/.."

scripts/setup.sh --test
jobs="$(nproc)"

cmake -S . -B build-ci -DCMAKE_BUILD_TYPE=Release -DSHEETFLOW_WERROR=ON >/dev/null
cmake --build build-ci -j"$jobs"
ctest --test-dir build-ci --output-on-failure -j"$jobs"

cmake -S . -B build-asan -DCMAKE_BUILD_TYPE=RelWithDebInfo -DSHEETFLOW_WERROR=ON -DSHEETFLOW_SANITIZE=ON \
  -DSHEETFLOW_BUILD_BENCH=OFF >/dev/null
cmake --build build-asan -j"$jobs"
ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
  ctest --test-dir build-asan --output-on-failure -j"$jobs"

# The readers under libFuzzer (clang, ASan+UBSan): 5000 inputs per target from fuzz/corpus (fuzz/README.md).
scripts/fuzz.sh --smoke
echo "test: all tests passed (Release -Werror and ASan+UBSan builds, fuzz smoke run)"
