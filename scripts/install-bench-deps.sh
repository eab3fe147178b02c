#!/usr/bin/env bash
# Installs the optional benchmark peer: VTK 9 (Debian libvtk9-dev), used by bench/vtk_peer_bench.cpp
# to time the same mesh build, adjacency and scaled-Jacobian pass (VTK's copy of Verdict).
# Not needed for the normal build or CI: bench/CMakeLists.txt builds the peer only when VTK is found.
# Idempotent; run as root (or with sudo available). See docs/benchmarks.md.
set -euo pipefail
packages=(libvtk9-dev)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "install-bench-deps: all ${#packages[@]} packages already installed"
  exit 0
fi
SUDO=""
[ "$(id -u)" -eq 0 ] || SUDO="sudo"
echo "install-bench-deps: installing ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -q
$SUDO apt-get install -y -q --no-install-recommends "${missing[@]}"
