#!/usr/bin/env bash
# bench/pipeline/run.sh: hexsheet mesh against OpenFOAM's snappyHexMesh, same models, same cell
# counts, same run. Prints markdown tables for docs/benchmarks.md on stdout; progress on stderr.
set -uo pipefail

here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
root=$(cd "$here/../.." && pwd)
py=/usr/bin/python3   # Debian's python: numpy and meshio (the pyenv one on PATH has no meshio)
helper=$here/pipeline.py

data_dir=${HEXSHEET_DATA_DIR:-$HOME/.cache/hexsheet/data}
models="bunny00 hand femur elephant knot fandisk"
cells="30000 120000"
hexsheet=$root/build/tools/hexsheet
features=implicit
snap_iterations=100
workdir=""
keep=0
lock=/tmp/hexsheet-build.lock
install=1
tools="snappy,hexsheet"
hexsheet_threads=""
repeat=1

usage() {
    cat <<EOF
Usage: bench/pipeline/run.sh [OPTIONS]

Runs OpenFOAM's snappyHexMesh (installed with apt-get if missing: Debian package openfoam, v1912)
and, when the build has it, 'hexsheet mesh' on the same closed surfaces at the same target cell
counts, one after the other, and prints a markdown table (model, triangles, target, tool, cells,
hex share, inverted hexes, min / mean scaled Jacobian, volume change, wall time, peak RSS) with the
time ratio snappy / hexsheet per model and size. Nothing is written to the repository.

snappyHexMesh: serial; blockMesh grid of cubes of edge (V / N)^(1/3) over the bounding box
enlarged by 5 % (V: the volume the surface encloses, N: the target); surface refinement level 0,
castellate + snap, no layers. Timed: blockMesh + snappyHexMesh (+ surfaceFeatureExtract with
--features explicit). Then checkMesh (cell shapes, total volume) and foamToVTK (the hexes, whose
scaled Jacobian comes from 'hexsheet quality' when it reads them, else from pipeline.py).
hexsheet: 'hexsheet mesh MODEL.off -o OUT.vtu --cells N --json -q', figures from its JSON.
Each timed run holds $lock, as the project's other benchmarks do.

Options:
  --models "A B ..."      models in DATA/data/meshes/ (default: $models); commas work too
  --cells "N M ..."       target cell counts (default: $cells)
  --tools LIST            snappy,hexsheet (default), or one of them
  --hexsheet PATH         the hexsheet binary (default: build/tools/hexsheet)
  --hexsheet-threads N    pass --threads N to hexsheet mesh (default: its own default, all
                          cores; snappyHexMesh runs serial)
  --features MODE         snappy's feature snapping: implicit (OpenFOAM's default, the default
                          here), explicit (surfaceFeatureExtract, included angle 150), none
  --snap-iterations N     snapControls nSolveIter (default $snap_iterations, OpenFOAM's caseDicts value)
  --repeat R              R rounds of (snappy, hexsheet) per model and size; times are medians
                          (default 1)
  --workdir DIR           keep the cases, logs and meshes in DIR (default: a temporary folder,
                          removed at the end)
  --keep                  keep the temporary folder
  --no-lock               do not take $lock around timed runs
  --no-install            fail instead of running apt-get
  -h, --help              this help

Environment: HEXSHEET_DATA_DIR (default ~/.cache/hexsheet/data); the models are read from
\$HEXSHEET_DATA_DIR/data/meshes/, unpacked from /usr/share/doc/libcgal-dev/data.tar.gz if absent.
EOF
}

split_list() { echo "$1" | tr ',' ' '; }

while [ $# -gt 0 ]; do
    case "$1" in
        --models) models=$(split_list "$2"); shift 2 ;;
        --cells) cells=$(split_list "$2"); shift 2 ;;
        --tools) tools=$2; shift 2 ;;
        --hexsheet) hexsheet=$2; shift 2 ;;
        --hexsheet-threads) hexsheet_threads=$2; shift 2 ;;
        --features) features=$2; shift 2 ;;
        --snap-iterations) snap_iterations=$2; shift 2 ;;
        --workdir) workdir=$2; shift 2 ;;
        --repeat) repeat=$2; shift 2 ;;
        --keep) keep=1; shift ;;
        --no-lock) lock=""; shift ;;
        --no-install) install=0; shift ;;
        -h|--help) usage; exit 0 ;;
        *) echo "run.sh: unknown option '$1' (see --help)" >&2; exit 2 ;;
    esac
done
case "$features" in implicit|explicit|none) ;; *) echo "run.sh: --features implicit|explicit|none" >&2; exit 2 ;; esac
for n in $cells; do
    case "$n" in ''|*[!0-9]*) echo "run.sh: --cells takes positive integers, not '$n'" >&2; exit 2 ;; esac
done
case "$repeat" in ''|*[!0-9]*|0) echo "run.sh: --repeat takes a positive integer" >&2; exit 2 ;; esac
want_snappy=0; want_hexsheet=0
case ",$tools," in *,snappy,*) want_snappy=1 ;; esac
case ",$tools," in *,hexsheet,*) want_hexsheet=1 ;; esac

say() { echo "run.sh: $*" >&2; }

# --- Tools ------------------------------------------------------------------------------------

apt_install() {   # apt_install PACKAGE...: install what is missing, idempotent
    local missing=()
    for p in "$@"; do dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p"); done
    [ ${#missing[@]} -eq 0 ] && return 0
    if [ "$install" -eq 0 ]; then say "missing packages: ${missing[*]} (--no-install)"; exit 1; fi
    local sudo=""
    [ "$(id -u)" -eq 0 ] || sudo=sudo
    if ! apt-cache policy "${missing[@]}" 2>/dev/null | grep -q "Candidate: [0-9]"; then
        $sudo apt-get update -qq >&2 || true
    fi
    say "installing ${missing[*]} with apt-get"
    local t0=$SECONDS
    DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends "${missing[@]}" >&2 \
        || { say "apt-get install ${missing[*]} failed"; exit 1; }
    say "installed ${missing[*]} in $((SECONDS - t0)) s"
}

packages=(time python3-numpy python3-meshio)
[ "$want_snappy" -eq 1 ] && packages+=(openfoam)
apt_install "${packages[@]}"

if [ "$want_snappy" -eq 1 ]; then
    # Debian installs the applications in /usr/bin and OpenFOAM's etc/ in /usr/share/openfoam;
    # the applications find etc/controlDict through WM_PROJECT_DIR.
    export WM_PROJECT_DIR=${WM_PROJECT_DIR:-/usr/share/openfoam}
    if ! blockMesh -help >/dev/null 2>&1; then
        say "blockMesh does not start (WM_PROJECT_DIR=$WM_PROJECT_DIR)"; exit 1
    fi
fi

# --- Data -------------------------------------------------------------------------------------

meshes=$data_dir/data/meshes
need_unpack=0
for m in $models; do [ -f "$meshes/$m.off" ] || need_unpack=1; done
if [ "$need_unpack" -eq 1 ]; then
    tarball=/usr/share/doc/libcgal-dev/data.tar.gz
    [ -f "$tarball" ] || apt_install libcgal-dev
    say "unpacking $tarball into $data_dir"
    if ! { mkdir -p "$data_dir" && tar -xzf "$tarball" -C "$data_dir"; }; then say "cannot unpack $tarball"; exit 1; fi
fi
for m in $models; do
    [ -f "$meshes/$m.off" ] || { say "no model $meshes/$m.off"; exit 2; }
done

# --- Work folder ------------------------------------------------------------------------------

if [ -n "$workdir" ]; then
    mkdir -p "$workdir" || exit 1
    workdir=$(cd "$workdir" && pwd)
else
    workdir=$(mktemp -d "${TMPDIR:-/tmp}/hexsheet-pipeline.XXXXXX") || exit 1
    if [ "$keep" -eq 0 ]; then trap 'rm -rf "$workdir"' EXIT; else say "work folder: $workdir"; fi
fi
records=$workdir/records.jsonl
: > "$records"

# Other engineers rebuild build/ while this runs: a snapshot of the binary and of the project's
# shared libraries (libhexsheet_*, wherever the binary finds them: build/ or an install's lib/;
# RUNPATH, so LD_LIBRARY_PATH wins) keeps one version for the whole run.
if [ -x "$hexsheet" ]; then
    snap=$workdir/hexsheet-bin
    mkdir -p "$snap"
    ( [ -z "$lock" ] || flock 9
      cp "$hexsheet" "$snap/hexsheet.bin" &&
      ldd "$hexsheet" | awk '$1 ~ /^libhexsheet_/ && $3 ~ /^\// {print $1, $3}' |
          while read -r soname path; do cp "$path" "$snap/$soname"; done ) 9>>"${lock:-/dev/null}"
    # shellcheck disable=SC2016  # $LD_LIBRARY_PATH and $@ are for the wrapper to expand
    printf '#!/bin/sh\nLD_LIBRARY_PATH="%s${LD_LIBRARY_PATH:+:$LD_LIBRARY_PATH}" exec "%s/hexsheet.bin" "$@"\n' "$snap" "$snap" > "$snap/hexsheet"
    chmod +x "$snap/hexsheet"
    hexsheet=$snap/hexsheet
fi

hexsheet_mesh=0
if [ "$want_hexsheet" -eq 1 ]; then
    if [ -x "$hexsheet" ] && "$hexsheet" mesh --help >/dev/null 2>&1; then
        hexsheet_mesh=1
    else
        echo "hexsheet mesh not available ($hexsheet)" >&2
    fi
fi

# Timed commands hold the lock, so that no build or other benchmark of ours runs beside them.
take_lock() { [ -z "$lock" ] && return 0; exec 9>>"$lock"; flock 9; }
drop_lock() { [ -z "$lock" ] && return 0; flock -u 9; exec 9>&-; }

timed() {   # timed NAME DIR COMMAND...: /usr/bin/time -v into DIR/NAME.time, output into DIR/NAME.log
    local name=$1 dir=$2; shift 2
    ( cd "$dir" && /usr/bin/time -v -o "$name.time" "$@" > "$name.log" 2>&1 )
}

snappy_prepare() {   # snappy_prepare MODEL N DIR: the surface facts and the case
    "$py" "$helper" prepare --model "$meshes/$1.off" --cells "$2" --template "$here/snappy_case" \
        --case "$3/case" --features "$features" --nsolveiter "$snap_iterations" > "$3/surface.json"
}

snappy_run() {   # snappy_run DIR REP: one timed meshing of the case; status 0 when every step ran
    local case=$1/case rep=$2 status=0
    # A fresh start: blockMesh does not remove snappy's cellLevel, pointLevel, ... files.
    rm -rf "$case/constant/polyMesh"
    take_lock
    if [ "$features" = explicit ]; then
        timed "surfaceFeatureExtract.$rep" "$case" surfaceFeatureExtract || status=1
    fi
    [ $status -eq 0 ] && { timed "blockMesh.$rep" "$case" blockMesh || status=1; }
    [ $status -eq 0 ] && { timed "snappyHexMesh.$rep" "$case" snappyHexMesh -overwrite || status=1; }
    drop_lock
    return $status
}

snappy_finish() {   # snappy_finish MODEL N DIR: checkMesh, foamToVTK, and the record
    local model=$1 n=$2 case=$3/case
    if [ -f "$case/constant/polyMesh/owner" ]; then
        ( cd "$case" && checkMesh > checkMesh.log 2>&1 )
        ( cd "$case" && foamToVTK -constant -poly-decomp -no-point-data > foamToVTK.log 2>&1 ) \
            || say "$model $n: foamToVTK failed"
    fi
    "$py" "$helper" snappy --case "$case" --surface "$3/surface.json" --checkmesh "$case/checkMesh.log" \
        --time "$case"/*.time --hexsheet "$hexsheet" | "$py" -c 'import json,sys; print(json.dumps(json.load(sys.stdin)))' >> "$records"
    # The meshes are large and no longer needed.
    [ "$keep" -eq 1 ] || rm -rf "$case/VTK" "$case/constant/polyMesh"
}

hexsheet_run() {   # hexsheet_run MODEL N DIR REP
    local model=$1 n=$2 dir=$3 rep=$4 status
    take_lock
    ( cd "$dir" && /usr/bin/time -v -o "hexsheet.$rep.time" "$hexsheet" mesh "$meshes/$model.off" -o hexsheet.vtu \
        --cells "$n" ${hexsheet_threads:+--threads "$hexsheet_threads"} --json -q > hexsheet.json 2> "hexsheet.$rep.log" )
    status=$?
    drop_lock
    [ $status -eq 0 ] || say "$model $n: hexsheet mesh exited with status $status (see $dir/hexsheet.$rep.log)"
}

hexsheet_finish() {   # hexsheet_finish MODEL N DIR
    local n=$2 dir=$3
    "$py" "$helper" hexsheet --surface "$dir/surface.json" --json "$dir/hexsheet.json" --time "$dir"/hexsheet.*.time \
        --cells "$n" --mesh "$dir/hexsheet.vtu" | "$py" -c 'import json,sys; print(json.dumps(json.load(sys.stdin)))' >> "$records"
    [ "$keep" -eq 1 ] || rm -f "$dir/hexsheet.vtu"
}

# --- Runs -------------------------------------------------------------------------------------

# For each model and size: prepare, then REPEAT rounds of (snappy, hexsheet), so that each pair of
# timings sees about the same load; the table gives the median of the rounds.
started=$(date -u '+%Y-%m-%d %H:%M UTC')
load=$(cut -d' ' -f1-3 /proc/loadavg)
for m in $models; do
    for n in $cells; do
        dir=$workdir/$m-$n
        rm -rf "$dir"
        mkdir -p "$dir"
        if [ "$want_snappy" -eq 1 ]; then
            snappy_prepare "$m" "$n" "$dir" || { say "$m $n: preparing the case failed"; continue; }
        else
            "$py" "$helper" prepare --model "$meshes/$m.off" --cells "$n" > "$dir/surface.json" || continue
        fi
        snappy_ok=$want_snappy
        for rep in $(seq 1 "$repeat"); do
            if [ "$snappy_ok" -eq 1 ]; then
                say "$m, $n cells, round $rep/$repeat: snappyHexMesh"
                snappy_run "$dir" "$rep" || { say "$m $n: snappyHexMesh failed (see $dir/case/*.log)"; snappy_ok=0; }
            fi
            if [ "$hexsheet_mesh" -eq 1 ]; then
                say "$m, $n cells, round $rep/$repeat: hexsheet mesh"
                hexsheet_run "$m" "$n" "$dir" "$rep"
            fi
        done
        [ "$want_snappy" -eq 1 ] && snappy_finish "$m" "$n" "$dir"
        [ "$hexsheet_mesh" -eq 1 ] && hexsheet_finish "$m" "$n" "$dir"
    done
done

# --- Report -----------------------------------------------------------------------------------

commit=$(git -C "$root" rev-parse --short HEAD 2>/dev/null || echo "?")
git -C "$root" diff --quiet HEAD 2>/dev/null || commit="$commit (working tree modified)"
openfoam=$(dpkg-query -W -f='${Version}' openfoam 2>/dev/null || echo "not installed")
hexsheet_version=$([ -x "$hexsheet" ] && echo "$("$hexsheet" --version 2>/dev/null | head -1), binary of $(date -u -r "$snap/hexsheet.bin" "+%H:%M UTC")" || echo "not built")
echo "Pipeline benchmark, $started, $(nproc) cores, load average at start $load; commit $commit;"
echo "Times: median of $repeat round(s). OpenFOAM $openfoam (snappyHexMesh serial, features $features, nSolveIter $snap_iterations); hexsheet: $hexsheet_version$([ "$hexsheet_mesh" -eq 1 ] && echo ", threads ${hexsheet_threads:-default (all)}" || echo ', mesh not available')."
echo
"$py" "$helper" table "$records"
