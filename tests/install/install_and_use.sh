#!/usr/bin/env bash
# Installs the built project into a temporary prefix and builds examples/ against it with
# find_package(hexsheet), as research code would; then runs the example and the installed command.
# Usage: install_and_use.sh BUILD_DIR SOURCE_DIR
set -euo pipefail
build=$1
source=$2
prefix=$(mktemp -d)
trap 'rm -rf "$prefix"' EXIT
cmake --install "$build" --prefix "$prefix" >/dev/null
test -f "$prefix/include/hexsheet/hex/mesh.h"
test -f "$prefix/include/hexsheet/opt/optimize.h"
test -f "$prefix/include/hexsheet/sheet/surface_to_hex.h"
cmake -S "$source/examples" -B "$prefix/examples-build" -DCMAKE_PREFIX_PATH="$prefix" -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build "$prefix/examples-build" >/dev/null
"$prefix/examples-build/grid_quality" "$prefix/twisted.vtu"
"$prefix/examples-build/untangle_grid" "$prefix/untangled.vtu" | grep -q "inverted [1-9][0-9]* -> 0"
python3 "$source/examples/surfaces/make_surface.py" blob "$prefix/blob.off" --resolution 24
"$prefix/examples-build/mesh_surface" "$prefix/blob.off" "$prefix/blob.vtu" 1500 | grep -q "inverted 0"
"$prefix/bin/hexsheet" -q info "$prefix/twisted.vtu" --json | grep -q '"cells": 512'
echo "installed package found, example built and ran"
