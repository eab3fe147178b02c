#!/usr/bin/env bash
# The main job on a bundled example: builds hexsheet (Release) and runs it, printing the quality
# summary. Until the surface → hex pipeline lands this builds a structured grid, perturbs
# nothing, and reports its quality; see README.md.
set -euo pipefail
cd "$(dirname "$0")/.."
cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build build -j "$(nproc 2>/dev/null || echo 2)" --target hexsheet
mkdir -p out
./build/tools/hexsheet grid --dims 20 20 20 --box -1 -1 -1 1 1 1 -o out/grid.vtu
./build/tools/hexsheet check out/grid.vtu
./build/tools/hexsheet quality out/grid.vtu
