#!/usr/bin/env bash
# Builds the libFuzzer targets with clang and runs each reader's fuzzer.
#   scripts/fuzz.sh [SECONDS]     run each for SECONDS (default 180) from its corpus in build-fuzz/corpus/
#                                 and its seeds in fuzz/seeds/ where it has some
#   scripts/fuzz.sh --smoke       a short deterministic run of each (fixed seed, 300,000 runs), as CI does
set -euo pipefail
cd "$(dirname "$0")/.."
mode=${1:-180}
cmake -S . -B build-fuzz -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_COMPILER=clang++-14 -DHEXSHEET_BUILD_FUZZ=ON >/dev/null
cmake --build build-fuzz -j "$(nproc 2>/dev/null || echo 2)"
for reader in vtk_legacy vtu gmsh medit ovm surface; do
  corpus=build-fuzz/corpus/$reader
  mkdir -p "$corpus"
  seeds=()
  [ -d "fuzz/seeds/$reader" ] && seeds=("fuzz/seeds/$reader")
  echo "=== fuzzing $reader ==="
  if [ "$mode" = "--smoke" ]; then
    build-fuzz/fuzz/${reader}_fuzz -seed=1 -runs=300000 -max_len=4096 "$corpus" "${seeds[@]}"
  else
    build-fuzz/fuzz/${reader}_fuzz -max_total_time="$mode" -max_len=65536 "$corpus" "${seeds[@]}"
  fi
done
