#!/usr/bin/env bash
# Installs every build, test and benchmark dependency of hexsheet from Debian's packages.
# Idempotent; run as root (or with sudo available). See docs/dependencies.md for why each is here.
set -euo pipefail
packages=(
  build-essential cmake ninja-build pkg-config git
  libeigen3-dev libopenmesh-dev libceres-dev libsuitesparse-dev libcgal-dev libtbb-dev libgoogle-glog-dev
  libcli11-dev nlohmann-json3-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  libexodusii-dev libnetcdf-dev zlib1g-dev
  clang-14 libclang-rt-14-dev
  python3 python3-meshio python3-netcdf4 gmsh
)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#packages[@]} packages already installed"
  exit 0
fi
SUDO=""
[ "$(id -u)" -eq 0 ] || SUDO="sudo"
echo "install-deps: installing ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -q
$SUDO apt-get install -y -q --no-install-recommends "${missing[@]}"
