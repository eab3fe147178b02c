#!/usr/bin/env bash
# Makes the real models available in a cache folder (the project never commits them; see the "Data"
# section of /work/shared/DESIGN.md and docs/dependencies.md): installs Debian's libcgal-demo when
# its data archive is missing, then unpacks data/meshes/ and data/images/skull_2.9.inr from it.
# The archive's layout is kept (DIR/data/meshes/, DIR/data/images/), which is where
# bench/pipeline/run.sh reads them. Idempotent. DIR is the last line of stdout.
set -euo pipefail

archive=/usr/share/doc/libcgal-dev/data.tar.gz
members=(data/meshes/ data/images/skull_2.9.inr)

usage() {
  cat <<EOF
Usage: scripts/fetch-data.sh [--help]

Unpacks the CGAL models used by hexsheet's tests and benchmarks into DIR =
  \${HEXSHEET_DATA_DIR:-\$HOME/.cache/hexsheet/data}
(here: ${HEXSHEET_DATA_DIR:-$HOME/.cache/hexsheet/data}), keeping the archive's layout:
  DIR/data/meshes/        every file of the archive's data/meshes/ (bunny00.off, ...)
  DIR/data/images/skull_2.9.inr

The models come from Debian's libcgal-demo package ($archive); when that file
is missing the script installs the package with apt-get (as root, or through sudo).
Nothing is done when DIR already holds a complete copy (delete
DIR/data/.complete to unpack again). Messages go to stderr; stdout is DIR alone,
so  dir=\$(scripts/fetch-data.sh)  works.
EOF
}

case "${1:-}" in
  -h|--help) usage; exit 0 ;;
  "") ;;
  *) echo "fetch-data: unknown argument '$1' (see --help)" >&2; exit 2 ;;
esac

data_dir=${HEXSHEET_DATA_DIR:-$HOME/.cache/hexsheet/data}
# A marker written last, so an interrupted unpack is redone rather than taken as complete.
stamp="$data_dir/data/.complete"

if [ -f "$stamp" ] && [ -d "$data_dir/data/meshes" ] && [ -f "$data_dir/data/images/skull_2.9.inr" ]; then
  echo "fetch-data: already unpacked in $data_dir/data (meshes/, images/)" >&2
  echo "$data_dir"
  exit 0
fi

if [ ! -f "$archive" ]; then
  SUDO=""
  if [ "$(id -u)" -ne 0 ]; then
    command -v sudo >/dev/null || { echo "fetch-data: $archive is missing and neither root nor sudo is available to install libcgal-demo" >&2; exit 1; }
    SUDO="sudo"
  fi
  echo "fetch-data: $archive missing, installing libcgal-demo" >&2
  export DEBIAN_FRONTEND=noninteractive
  # The package lists may be absent (fresh containers): update only when the install cannot find it.
  $SUDO apt-get install -y -q --no-install-recommends libcgal-demo >&2 ||
    { $SUDO apt-get update -q >&2 && $SUDO apt-get install -y -q --no-install-recommends libcgal-demo >&2; }
  [ -f "$archive" ] || { echo "fetch-data: libcgal-demo installed but $archive is still missing" >&2; exit 1; }
fi

mkdir -p "$data_dir/data/images"
# Unpack beside the target and move into place, so the directory never holds half an archive.
staging=$(mktemp -d "$data_dir/.unpack.XXXXXX")
trap 'rm -rf "$staging"' EXIT
echo "fetch-data: unpacking ${members[*]} from $archive" >&2
tar -xzf "$archive" -C "$staging" --no-same-owner "${members[@]}"
# Only what this script unpacks is replaced; anything else under DIR/data (another unpack of the
# whole archive, say) stays.
rm -rf "$data_dir/data/meshes"
mv "$staging/data/meshes" "$data_dir/data/meshes"
mv -f "$staging/data/images/skull_2.9.inr" "$data_dir/data/images/"
date -u +%Y-%m-%dT%H:%M:%SZ >"$stamp"
echo "fetch-data: $(find "$data_dir/data/meshes" -type f | wc -l) files in $data_dir/data/meshes, the skull image in $data_dir/data/images" >&2
echo "$data_dir"
