#!/usr/bin/env bash
# The main job on a bundled example: builds hexsheet (Release), generates the example surface (a
# rippled torus, examples/surfaces/make_surface.py) and meshes it with `hexsheet mesh`, which prints
# its summary: hexes, scaled Jacobian, inverted hexes, volume change, Hausdorff distance, time and
# memory per stage. Writes out/torus.off, out/torus.vtu (ParaView, meshio) and out/torus_sj.svg.
set -euo pipefail
cd "$(dirname "$0")/.."
cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build build -j "$(nproc 2>/dev/null || echo 2)" --target hexsheet
mkdir -p out
python3 examples/surfaces/make_surface.py bumpy-torus out/torus.off
./build/tools/hexsheet mesh out/torus.off -o out/torus.vtu --cells 12000 --histogram out/torus_sj.svg
./build/tools/hexsheet check out/torus.vtu
