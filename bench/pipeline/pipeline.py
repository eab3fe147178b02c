#!/usr/bin/python3
"""Helpers of bench/pipeline/run.sh: snappyHexMesh against hexsheet mesh on the same models.

Run with Debian's /usr/bin/python3 (numpy and meshio from python3-numpy, python3-meshio).

  pipeline.py prepare  --model M.off --cells N --template DIR --case DIR [--features ...]
      Surface facts (triangles, enclosed volume, genus), the uniform grid, a point inside, and a
      ready OpenFOAM case. Prints the surface facts as JSON.
  pipeline.py snappy   --case DIR --surface S.json --checkmesh LOG --time STAGE.ROUND.time ... [--hexsheet BIN]
      One result record (JSON) for a finished snappyHexMesh case.
  pipeline.py hexsheet --surface S.json --json OUT.json --time hexsheet.ROUND.time ... --cells N [--mesh OUT.vtu]
      One result record (JSON) from `hexsheet mesh --json`, its output checked independently.
  pipeline.py table    RECORDS.jsonl
      The markdown tables of run.sh.
"""

import argparse
import json
import math
import os
import re
import shutil
import subprocess
import sys
import tempfile

import numpy as np

DBL_MAX = sys.float_info.max
DBL_MIN = sys.float_info.min
MARGIN = 0.05  # the grid spans the bounding box enlarged by 5 % of its extent, as hexsheet's


# --------------------------------------------------------------------------------------------
# The surface


def read_off(path):
    """Points (n, 3) and triangles (m, 3) of an OFF file; polygons are split into fans, and
    anything after a face's indices (a colour) is ignored."""
    with open(path) as f:
        lines = [l.split("#", 1)[0].split() for l in f]
    lines = [l for l in lines if l]
    if not lines or lines[0][0] != "OFF":
        raise ValueError(f"{path}: not a plain OFF file")
    header = lines[0][1:] if len(lines[0]) > 1 else lines[1]
    first = 1 if len(lines[0]) > 1 else 2
    nv, nf = int(header[0]), int(header[1])
    points = np.array([l[:3] for l in lines[first:first + nv]], dtype=float)
    tris = []
    for l in lines[first + nv:first + nv + nf]:
        k = int(l[0])
        ids = [int(w) for w in l[1:1 + k]]
        for i in range(1, k - 1):
            tris.append((ids[0], ids[i], ids[i + 1]))
    return points, np.array(tris, dtype=np.int64)


def write_off(path, points, tris):
    with open(path, "w") as f:
        f.write(f"OFF\n{len(points)} {len(tris)} 0\n")
        np.savetxt(f, points, fmt="%.17g")
        np.savetxt(f, np.column_stack([np.full(len(tris), 3), tris]), fmt="%d")


def enclosed_volume(points, tris):
    """Signed volume by the divergence theorem: positive for outward-oriented triangles."""
    a, b, c = points[tris[:, 0]], points[tris[:, 1]], points[tris[:, 2]]
    return float(np.einsum("ij,ij->i", a, np.cross(b, c)).sum() / 6.0)


def surface_area(points, tris):
    a, b, c = points[tris[:, 0]], points[tris[:, 1]], points[tris[:, 2]]
    return float(0.5 * np.linalg.norm(np.cross(b - a, c - a), axis=1).sum())


class UnionFind:
    def __init__(self, n):
        self.parent = list(range(n))

    def find(self, i):
        parent = self.parent
        root = i
        while parent[root] != root:
            root = parent[root]
        while parent[i] != root:
            parent[i], i = root, parent[i]
        return root

    def union(self, i, j):
        ri, rj = self.find(i), self.find(j)
        if ri != rj:
            self.parent[ri] = rj

    def count(self):
        return len({self.find(i) for i in range(len(self.parent))})


def polygon_topology(faces):
    """Euler characteristic, components, genus and defects of a polygon surface.

    faces: a list of index sequences. Components are faces joined through shared edges. A
    pinch vertex (its faces form several fans, as where snappyHexMesh's boundary touches
    itself at a point) is counted, and split into one vertex per fan for the genus, which is
    sum over components of (2 - chi) / 2 and is given only when every edge is in exactly two
    faces."""
    edge_faces = {}
    fan_links = {}  # (vertex, edge) -> corners around the vertex that share the edge
    corners = []
    for f, face in enumerate(faces):
        k = len(face)
        for i in range(k):
            u, v = int(face[i]), int(face[(i + 1) % k])
            key = (u, v) if u < v else (v, u)
            edge_faces.setdefault(key, []).append(f)
            c = len(corners)
            corners.append(u)
            w = int(face[i - 1])
            for other in (v, w):
                edge = (u, other) if u < other else (other, u)
                fan_links.setdefault((u, edge), []).append(c)
    face_sets = UnionFind(len(faces))
    for fs in edge_faces.values():
        for f in fs[1:]:
            face_sets.union(fs[0], f)
    fans = UnionFind(len(corners))
    for cs in fan_links.values():
        for c in cs[1:]:
            fans.union(cs[0], c)
    fans_of_vertex = {}
    for c, v in enumerate(corners):
        fans_of_vertex.setdefault(v, set()).add(fans.find(c))
    extra_fans = sum(len(s) - 1 for s in fans_of_vertex.values())
    chi = len(fans_of_vertex) - len(edge_faces) + len(faces)
    comp = face_sets.count()
    open_edges = sum(1 for fs in edge_faces.values() if len(fs) == 1)
    nonmanifold_edges = sum(1 for fs in edge_faces.values() if len(fs) > 2)
    closed = open_edges == 0 and nonmanifold_edges == 0
    genus = None
    if closed:
        twice = 2 * comp - (chi + extra_fans)
        genus = twice // 2 if twice % 2 == 0 else twice / 2
    return {"euler": chi, "components": comp, "open_edges": open_edges,
            "nonmanifold_edges": nonmanifold_edges,
            "pinch_vertices": sum(1 for s in fans_of_vertex.values() if len(s) > 1),
            "closed": closed, "genus": genus}


def uniform_grid(lo, hi, h):
    """The grid of hexsheet's background_grid.cpp: cubes of edge h, ceil(1.05 extent / h) of
    them along each axis, centred on the bounding box."""
    extent = hi - lo
    n = np.maximum(1, np.ceil(extent * (1.0 + MARGIN) / h)).astype(int)
    centre = 0.5 * (lo + hi)
    half = 0.5 * n * h
    return n, centre - half, centre + half


def winding_numbers(queries, points, tris, chunk=8):
    """Generalised winding number of each query point (Jacobson et al. 2013): the solid angle
    of every triangle (Van Oosterom and Strackee) summed, over 4 pi."""
    a0, b0, c0 = points[tris[:, 0]], points[tris[:, 1]], points[tris[:, 2]]
    out = np.empty(len(queries))
    for s in range(0, len(queries), chunk):
        q = queries[s:s + chunk, None, :]
        a, b, c = a0[None] - q, b0[None] - q, c0[None] - q
        la, lb, lc = (np.linalg.norm(x, axis=2) for x in (a, b, c))
        det = np.einsum("ijk,ijk->ij", a, np.cross(b, c))
        den = (la * lb * lc + np.einsum("ijk,ijk->ij", a, b) * lc
               + np.einsum("ijk,ijk->ij", b, c) * la + np.einsum("ijk,ijk->ij", c, a) * lb)
        out[s:s + chunk] = 2.0 * np.arctan2(det, den).sum(axis=1) / (4.0 * math.pi)
    return out


def inside_point(points, tris, n, grid_lo, h, max_columns=400):
    """A blockMesh cell centre inside the surface, far from it; for snappy's locationInMesh.

    Vertical rays through up to max_columns evenly spread columns of cell centres are cut with
    the triangles; in each column the centre deepest inside an inside stretch (odd crossing
    parity) is a candidate, scored by the smaller of its distance to the stretch's ends and to
    the nearest surface vertex. The best candidates are confirmed by their winding number (a ray
    through an edge or vertex can miscount crossings; the winding number does not)."""
    a, b, c = points[tris[:, 0]], points[tris[:, 1]], points[tris[:, 2]]
    tri_lo = np.minimum(np.minimum(a, b), c)
    tri_hi = np.maximum(np.maximum(a, b), c)
    step_i = max(1, int(math.ceil(math.sqrt(n[0] * n[1] / max_columns))))
    candidates = []
    for i in range(step_i // 2, n[0], step_i):
        x = grid_lo[0] + (i + 0.5) * h
        for j in range(step_i // 2, n[1], step_i):
            y = grid_lo[1] + (j + 0.5) * h
            near = np.nonzero((tri_lo[:, 0] <= x) & (tri_hi[:, 0] >= x)
                              & (tri_lo[:, 1] <= y) & (tri_hi[:, 1] >= y))[0]
            if len(near) == 0:
                continue
            pa, pb, pc = a[near], b[near], c[near]
            d = (pb[:, 0] - pa[:, 0]) * (pc[:, 1] - pa[:, 1]) - (pc[:, 0] - pa[:, 0]) * (pb[:, 1] - pa[:, 1])
            ok = np.abs(d) > 1e-300
            u = ((pb[:, 0] - x) * (pc[:, 1] - y) - (pc[:, 0] - x) * (pb[:, 1] - y))
            v = ((pc[:, 0] - x) * (pa[:, 1] - y) - (pa[:, 0] - x) * (pc[:, 1] - y))
            w = d - u - v
            with np.errstate(divide="ignore", invalid="ignore"):
                u, v, w = u / d, v / d, w / d
            hit = ok & (u >= 0) & (v >= 0) & (w >= 0)
            z = np.sort(u[hit] * pa[hit, 2] + v[hit] * pb[hit, 2] + w[hit] * pc[hit, 2])
            for k in range(0, len(z) - 1, 2):
                z0, z1 = z[k], z[k + 1]
                kc = np.arange(n[2])
                zc = grid_lo[2] + (kc + 0.5) * h
                inside = (zc > z0) & (zc < z1)
                if not inside.any():
                    continue
                depth = np.minimum(zc - z0, z1 - zc)
                best = int(np.argmax(np.where(inside, depth, -1.0)))
                candidates.append((float(depth[best]), (x, y, float(zc[best]))))
    if not candidates:
        return None
    candidates.sort(key=lambda t: -t[0])
    top = np.array([p for _, p in candidates[:200]])
    vertex_distance = np.array([np.sqrt(((points - p) ** 2).sum(axis=1)).min() for p in top])
    score = np.minimum(np.array([d for d, _ in candidates[:200]]), vertex_distance)
    order = np.argsort(-score)
    for idx in order[:20]:
        wn = winding_numbers(top[idx:idx + 1], points, tris)[0]
        if abs(abs(wn) - 1.0) < 1e-3:
            return {"point": [float(v) for v in top[idx]], "winding_number": float(wn),
                    "clearance": float(score[idx]), "clearance_cells": float(score[idx] / h)}
    return None


def cmd_prepare(args):
    points, tris = read_off(args.model)
    signed = enclosed_volume(points, tris)
    volume = abs(signed)
    used = np.unique(tris)
    lo, hi = points[used].min(axis=0), points[used].max(axis=0)
    topo = polygon_topology(tris.tolist())
    h = (volume / args.cells) ** (1.0 / 3.0)
    n, grid_lo, grid_hi = uniform_grid(lo, hi, h)
    inside = inside_point(points, tris, n, grid_lo, h)
    if inside is None:
        raise SystemExit(f"{args.model}: found no grid cell centre inside the surface")
    info = {
        "model": os.path.splitext(os.path.basename(args.model))[0],
        "path": os.path.abspath(args.model),
        "vertices": int(len(used)), "triangles": int(len(tris)),
        "volume": volume, "inside_out": signed < 0, "area": surface_area(points, tris),
        "bbox": [lo.tolist(), hi.tolist()],
        "diagonal": float(np.linalg.norm(hi - lo)),
        "topology": topo,
        "target_cells": args.cells, "h": h, "grid": n.tolist(),
        "grid_box": [grid_lo.tolist(), grid_hi.tolist()],
        "grid_cells": int(np.prod(n)),
        "location_in_mesh": inside,
        "features": args.features, "nsolveiter": args.nsolveiter,
    }
    if args.case:
        make_case(args, info, points, tris)
    json.dump(info, sys.stdout, indent=1)
    print()


def make_case(args, info, points, tris):
    if os.path.exists(args.case):
        shutil.rmtree(args.case)
    shutil.copytree(args.template, args.case)
    keep = os.path.join(args.case, "constant", "triSurface", ".keep")
    if os.path.exists(keep):
        os.remove(keep)
    # A clean copy of the same geometry (no comments, triangles only) that triSurface surely reads.
    write_off(os.path.join(args.case, "constant", "triSurface", "model.off"), points, tris)
    (x0, y0, z0), (x1, y1, z1) = info["grid_box"]
    features = '        { file "model.eMesh"; level 0; }' if args.features == "explicit" else ""
    tokens = {
        "X0": x0, "Y0": y0, "Z0": z0, "X1": x1, "Y1": y1, "Z1": z1,
        "NX": info["grid"][0], "NY": info["grid"][1], "NZ": info["grid"][2],
        "LOCATION": " ".join(f"{v:.17g}" for v in info["location_in_mesh"]["point"]),
        "FEATURES": features,
        "IMPLICIT": "true" if args.features == "implicit" else "false",
        "EXPLICIT": "true" if args.features == "explicit" else "false",
        "NSOLVEITER": args.nsolveiter,
    }
    for name in ("blockMeshDict", "snappyHexMeshDict"):
        path = os.path.join(args.case, "system", name)
        with open(path) as f:
            text = f.read()
        for key, value in tokens.items():
            text = text.replace(f"@{key}@", f"{value:.17g}" if isinstance(value, float) else str(value))
        code = re.sub(r"//.*", "", re.sub(r"/\*.*?\*/", "", text, flags=re.S))
        if re.search(r"@[A-Z][A-Z0-9_]*@", code):
            raise SystemExit(f"{path}: a token was left unreplaced")
        with open(path, "w") as f:
            f.write(text)


# --------------------------------------------------------------------------------------------
# Measuring a mesh


def parse_time_v(path):
    """Wall time (s), peak RSS (MB) and exit status from a `/usr/bin/time -v` report."""
    wall = rss = status = None
    with open(path, errors="replace") as f:
        for line in f:
            line = line.strip()
            if line.startswith("Elapsed (wall clock) time"):
                parts = [float(p) for p in line.rsplit(" ", 1)[1].split(":")]
                wall = 0.0
                for p in parts:
                    wall = wall * 60.0 + p
            elif line.startswith("Maximum resident set size (kbytes):"):
                rss = int(line.rsplit(" ", 1)[1]) / 1024.0
            elif line.startswith("Exit status:"):
                status = int(line.rsplit(" ", 1)[1])
    return {"seconds": wall, "peak_rss_mb": rss, "exit_status": status}


def timing_rounds(paths):
    """Timings of NAME.ROUND.time files: per round the sum over its stages; the median round
    (time), the median per stage, the peak RSS over all, and whether every command exited 0."""
    rounds = {}
    for path in paths:
        parts = os.path.basename(path).split(".")
        stage, rnd = parts[0], (parts[1] if len(parts) > 2 else "1")
        rounds.setdefault(rnd, {})[stage] = parse_time_v(path)
    totals = [sum(t["seconds"] or 0.0 for t in r.values()) for _, r in sorted(rounds.items(), key=lambda kv: int(kv[0]))]
    stages = sorted({s for r in rounds.values() for s in r}, key=lambda s: ["surfaceFeatureExtract", "blockMesh"].index(s)
                    if s in ("surfaceFeatureExtract", "blockMesh") else 9)
    statuses = [t["exit_status"] for r in rounds.values() for t in r.values()]
    return {
        "seconds": float(np.median(totals)) if totals else None,
        "round_seconds": totals,
        "stage_seconds": {s: float(np.median([r[s]["seconds"] for r in rounds.values() if s in r])) for s in stages},
        "peak_rss_mb": max((t["peak_rss_mb"] or 0.0) for r in rounds.values() for t in r.values()) if rounds else None,
        "ok": bool(statuses) and all(x == 0 for x in statuses),
        "exit_statuses": statuses,
    }


# Verdict's hex corners: at corner i the three edge vectors (xi, eta, zeta) that form its Jacobian.
CORNERS = [(0, 1, 3, 4), (1, 2, 0, 5), (2, 3, 1, 6), (3, 0, 2, 7),
           (4, 7, 5, 0), (5, 4, 6, 1), (6, 5, 7, 2), (7, 6, 4, 3)]


def hex_scaled_jacobian(p):
    """Verdict's hex scaled Jacobian (v_hex_scaled_jacobian) for an (m, 8, 3) array in VTK order:
    the minimum over the 8 corners and the centre of det[xi, eta, zeta] / (|xi| |eta| |zeta|),
    the centre's axes being the sums of the four parallel edges. A hex with a zero-length
    vector gets DBL_MAX, as in Verdict."""

    def normalised_det(x, y, z):
        lx, ly, lz = (np.einsum("ij,ij->i", v, v) for v in (x, y, z))
        det = np.einsum("ij,ij->i", x, np.cross(y, z))
        with np.errstate(divide="ignore", invalid="ignore"):
            nd = det / np.sqrt(lx * ly * lz)
        degenerate = (lx <= DBL_MIN) | (ly <= DBL_MIN) | (lz <= DBL_MIN)
        return nd, degenerate

    x1 = (p[:, 1] - p[:, 0]) + (p[:, 2] - p[:, 3]) + (p[:, 5] - p[:, 4]) + (p[:, 6] - p[:, 7])
    x2 = (p[:, 3] - p[:, 0]) + (p[:, 2] - p[:, 1]) + (p[:, 7] - p[:, 4]) + (p[:, 6] - p[:, 5])
    x3 = (p[:, 4] - p[:, 0]) + (p[:, 5] - p[:, 1]) + (p[:, 6] - p[:, 2]) + (p[:, 7] - p[:, 3])
    sj, degenerate = normalised_det(x1, x2, x3)
    for c, i, j, k in CORNERS:
        nd, deg = normalised_det(p[:, i] - p[:, c], p[:, j] - p[:, c], p[:, k] - p[:, c])
        sj = np.minimum(sj, nd)
        degenerate |= deg
    sj[degenerate] = DBL_MAX
    return sj


def parse_checkmesh(path):
    """Cell counts by shape, total volume and the verdict from a checkMesh log."""
    with open(path, errors="replace") as f:
        text = f.read()

    def number(pattern, cast=int):
        m = re.search(pattern, text)
        return cast(m.group(1)) if m else None

    shapes = {}
    for label in ("hexahedra", "prisms", "wedges", "pyramids", "tet wedges", "tetrahedra", "polyhedra"):
        m = re.search(rf"^\s*{label}:\s+(\d+)", text, re.M)
        shapes[label.replace(" ", "_")] = int(m.group(1)) if m else 0
    failed = re.search(r"Failed (\d+) mesh checks", text)
    regions = re.search(r"Number of regions:\s+(\d+)", text)
    return {
        "cells": number(r"\n\s*cells:\s+(\d+)"),
        "points": number(r"\n\s*points:\s+(\d+)"),
        "shapes": shapes,
        "total_volume": number(r"Total volume = ([-+]?\d+(?:\.\d*)?(?:[eE][-+]?\d+)?)", float),
        "mesh_ok": "Mesh OK." in text,
        "failed_checks": int(failed.group(1)) if failed else 0,
        "failed_lines": [l.strip() for l in text.splitlines() if l.strip().startswith("***")],
        "regions": int(regions.group(1)) if regions else None,
    }


def vtk_files(case):
    """The internal mesh and boundary files that foamToVTK wrote (v1912 XML layout)."""
    root = os.path.join(case, "VTK")
    internal, boundary = [], []
    for dirpath, _, files in os.walk(root):
        for name in files:
            path = os.path.join(dirpath, name)
            if name.endswith(".vtu"):
                internal.append(path)
            elif name.endswith(".vtp") and os.sep + "boundary" in dirpath[len(root):] or (
                    name.endswith(".vtp") and os.path.basename(dirpath) != "VTK"):
                boundary.append(path)
    return sorted(internal), sorted(boundary)


def read_foam_points(case):
    """constant/polyMesh/points in double precision (binary or ASCII, uncompressed), or None.

    foamToVTK writes Float32 coordinates; the polyMesh's own are doubles, and foamToVTK's
    internal mesh lists the polyMesh points first, in order (decomposed polyhedra only append
    their centres), so these replace the first points of the VTU."""
    path = os.path.join(case, "constant", "polyMesh", "points")
    if not os.path.exists(path):
        return None
    with open(path, "rb") as f:
        data = f.read()
    end = data.index(b"}") + 1
    header = data[:end].decode(errors="replace")
    m = re.search(rb"\n\s*(\d+)\s*\n?\(", data[end:])
    if not m:
        return None
    n = int(m.group(1))
    start = end + m.end()
    if "format      binary" in header or re.search(r"format\s+binary", header):
        if "scalar=64" not in header:
            return None
        return np.frombuffer(data, dtype="<f8", count=3 * n, offset=start).reshape(n, 3)
    body = data[start:].decode().replace("(", " ").replace(")", " ").split()
    return np.array(body[:3 * n], dtype=float).reshape(n, 3)


def read_vtp_polys(path):
    """The polygons of a VTK XML PolyData file as foamToVTK writes it (inline base64, UInt64
    headers, no compression); meshio 5 does not read .vtp."""
    import base64
    import xml.etree.ElementTree as ET
    root = ET.parse(path).getroot()
    if root.get("compressor"):
        raise ValueError(f"{path}: compressed VTK files are not read")
    header = np.uint64 if root.get("header_type", "UInt32") == "UInt64" else np.uint32
    types = {"Int32": np.int32, "Int64": np.int64, "UInt32": np.uint32, "UInt64": np.uint64}

    def array(name):
        node = root.find(f".//Polys/DataArray[@Name='{name}']")
        if node is None:
            return np.zeros(0, dtype=np.int64)
        raw = base64.b64decode("".join((node.text or "").split()))
        skip = np.dtype(header).itemsize
        return np.frombuffer(raw[skip:], dtype=types[node.get("type")]).astype(np.int64)

    connectivity, offsets = array("connectivity"), array("offsets")
    starts = np.concatenate([[0], offsets[:-1]])
    return [connectivity[a:b].tolist() for a, b in zip(starts, offsets)]


def hexsheet_quality(binary, points, hexes):
    """hexsheet quality --json on a hex-only copy: its summary, or {"error": why}."""
    import meshio
    if not (os.path.isfile(binary) and os.access(binary, os.X_OK)):
        return {"error": f"{binary} is not there (being rebuilt?)"}
    used, inverse = np.unique(hexes, return_inverse=True)
    tmp = tempfile.mkdtemp(prefix="hexes-")
    path = os.path.join(tmp, "hexes.vtu")
    try:
        meshio.write(path, meshio.Mesh(points[used], [("hexahedron", inverse.reshape(-1, 8))]), binary=True)
        run = subprocess.run([binary, "quality", path, "--json", "-q"], capture_output=True, text=True)
        if run.returncode != 0:
            return {"error": (run.stderr or run.stdout).strip()[-300:]}
        j = json.loads(run.stdout)
        sj = j["metrics"]["scaled_jacobian"]
        return {"cells": j["cells"], "inverted": j.get("inverted"), "min": sj["min"], "mean": sj["mean"]}
    finally:
        shutil.rmtree(tmp, ignore_errors=True)


def cmd_snappy(args):
    import meshio
    with open(args.surface) as f:
        surface = json.load(f)
    rounds = timing_rounds(args.time)
    rec = {"tool": "snappyHexMesh", "model": surface["model"], "triangles": surface["triangles"],
           "target": surface["target_cells"], "surface_genus": surface["topology"]["genus"],
           "features": surface.get("features"), "h": surface["h"], **rounds}
    check = parse_checkmesh(args.checkmesh) if os.path.exists(args.checkmesh) else None
    rec["checkmesh"] = check
    if check:
        rec["cells"] = check["cells"]
        rec["hexes"] = check["shapes"]["hexahedra"]
        if check["total_volume"] is not None:
            rec["volume"] = check["total_volume"]
            rec["volume_change"] = check["total_volume"] / surface["volume"] - 1.0
    internal, boundary = vtk_files(args.case)
    if internal:
        mesh = meshio.read(internal[0])
        hexes = np.concatenate([b.data for b in mesh.cells if b.type == "hexahedron"] or [np.zeros((0, 8), int)])
        types = {}
        for block in mesh.cells:
            types[block.type] = types.get(block.type, 0) + int(len(block.data))
        rec["vtk_cell_types"] = types  # polyhedra appear decomposed (foamToVTK -poly-decomp)
        points = np.asarray(mesh.points, dtype=float)
        exact = read_foam_points(args.case)
        if exact is not None and len(exact) <= len(points):
            drift = float(np.abs(points[:len(exact)] - exact).max())
            rec["vtk_point_drift"] = drift  # Float32 rounding only, or the orders differ
            if drift <= 1e-5 * surface["diagonal"]:
                points[:len(exact)] = exact
                rec["points_from"] = "polyMesh (double)"
        if len(hexes):
            sj = hex_scaled_jacobian(points[hexes])
            finite = sj[sj < DBL_MAX]
            rec["sj_python"] = {"min": float(finite.min()), "mean": float(finite.mean()),
                                "inverted": int((finite <= 0).sum()), "degenerate": int((sj == DBL_MAX).sum()),
                                "hexes": int(len(hexes))}
            rec["min_sj"], rec["mean_sj"], rec["inverted"] = (rec["sj_python"][k] for k in ("min", "mean", "inverted"))
            rec["sj_source"] = "python (Verdict's formula)"
            if args.hexsheet:
                q = hexsheet_quality(args.hexsheet, points, hexes)
                rec["sj_hexsheet"] = q
                if q and "error" not in q:
                    rec["min_sj"], rec["mean_sj"], rec["inverted"] = q["min"], q["mean"], q["inverted"]
                    rec["sj_source"] = "hexsheet quality"
            rec.setdefault("hexes", int(len(hexes)))
    if boundary:
        faces, offset = [], 0
        # Patches written separately share no point numbering, so only the surface patch (the
        # model's) is measured; the others (the grid's box) should be empty.
        for path in boundary:
            polys = read_vtp_polys(path)
            name = os.path.splitext(os.path.basename(path))[0]
            if not polys:
                continue
            if name.startswith("model") or len(boundary) == 1:
                faces.extend([[v + offset for v in f] for f in polys])
                offset += 1 + max(max(f) for f in polys)
            else:
                rec.setdefault("other_patches", {})[name] = len(polys)
        if faces:
            rec["boundary_topology"] = polygon_topology(faces)
            rec["mesh_genus"] = rec["boundary_topology"]["genus"]
    if rec.get("cells"):
        rec["hex_share"] = rec["hexes"] / rec["cells"]
    json.dump(rec, sys.stdout, indent=1)
    print()


def hexsheet_fields(j):
    """The figures the table needs from `hexsheet mesh --json`. The key names are the ones the
    brief of bench/pipeline expected; adapt them here, and only here, when the command settles."""

    def get(*names):
        for name in names:
            node = j
            for part in name.split("."):
                if not isinstance(node, dict) or part not in node:
                    node = None
                    break
                node = node[part]
            if node is not None:
                return node
        return None

    hexes = get("hexes", "mesh.hexes", "summary.hexes")
    return {
        "cells": get("cells", "mesh.cells") or hexes,
        "hexes": hexes,
        "min_sj": get("min_scaled_jacobian", "quality.min_scaled_jacobian", "scaled_jacobian.min"),
        "mean_sj": get("mean_scaled_jacobian", "quality.mean_scaled_jacobian", "scaled_jacobian.mean"),
        "inverted": get("inverted", "quality.inverted"),
        "volume_change": get("volume_change", "volume.relative_change"),
        "hausdorff_relative": get("hausdorff_relative", "hausdorff.relative"),
        "total_seconds": get("total_seconds", "time.total_seconds", "seconds"),
    }


def cmd_hexsheet(args):
    with open(args.surface) as f:
        surface = json.load(f)
    rec = {"tool": "hexsheet", "model": surface["model"], "triangles": surface["triangles"],
           "target": args.cells, "surface_genus": surface["topology"]["genus"], **timing_rounds(args.time)}
    try:
        with open(args.json) as f:
            j = json.load(f)
    except (OSError, ValueError) as e:
        rec["error"] = f"no JSON from hexsheet mesh: {e}"
        j = None
    if j is not None:
        fields = hexsheet_fields(j)
        rec.update({k: v for k, v in fields.items() if k != "total_seconds"})
        rec["reported_seconds"] = fields["total_seconds"]
        if rec.get("cells") and rec.get("hexes") is not None:
            rec["hex_share"] = rec["hexes"] / rec["cells"]
        stages = j.get("stages") if isinstance(j, dict) else None
        if isinstance(stages, list) and stages:
            rec["stage_seconds"] = {str(st.get("name")): st.get("seconds") for st in stages if isinstance(st, dict)}
        rec["json"] = j
    if args.mesh and os.path.exists(args.mesh):
        rec["check"] = check_hex_mesh(args.mesh)
        rec["mesh_genus"] = rec["check"].get("boundary_topology", {}).get("genus")
    json.dump(rec, sys.stdout, indent=1)
    print()


HEX_FACES = [(0, 3, 2, 1), (4, 5, 6, 7), (0, 1, 5, 4), (1, 2, 6, 5), (2, 3, 7, 6), (3, 0, 4, 7)]


def check_hex_mesh(path):
    """An independent look at hexsheet's output: cell types, Verdict's scaled Jacobian by
    hex_scaled_jacobian above, and the topology of the boundary (faces in one hex only)."""
    import meshio
    mesh = meshio.read(path)
    types = {}
    for block in mesh.cells:
        types[block.type] = types.get(block.type, 0) + int(len(block.data))
    out = {"cell_types": types}
    hexes = np.concatenate([b.data for b in mesh.cells if b.type == "hexahedron"] or [np.zeros((0, 8), int)])
    if len(hexes) == 0:
        return out
    sj = hex_scaled_jacobian(np.asarray(mesh.points, dtype=float)[hexes])
    finite = sj[sj < DBL_MAX]
    out["sj"] = {"min": float(finite.min()), "mean": float(finite.mean()), "inverted": int((finite <= 0).sum()),
                 "degenerate": int((sj == DBL_MAX).sum())}
    faces = hexes[:, np.array(HEX_FACES)].reshape(-1, 4)
    keys = np.sort(faces, axis=1)
    _, first, counts = np.unique(keys, axis=0, return_index=True, return_counts=True)
    out["boundary_topology"] = polygon_topology(faces[first[counts == 1]].tolist())
    out["nonconformal_faces"] = int((counts > 2).sum())
    # Solid pieces: hexes joined through shared faces.
    _, inverse = np.unique(keys, axis=0, return_inverse=True)
    inverse = inverse.reshape(-1)
    order = np.argsort(inverse, kind="stable")
    cell_of_face = (np.arange(len(faces)) // 6)[order]
    same = inverse[order][1:] == inverse[order][:-1]
    pieces = UnionFind(len(hexes))
    for a, b in zip(cell_of_face[:-1][same], cell_of_face[1:][same]):
        pieces.union(int(a), int(b))
    out["solid_components"] = pieces.count()
    return out


# --------------------------------------------------------------------------------------------
# The table


def fmt(value, kind):
    if value is None:
        return "—"
    if kind == "int":
        return f"{int(value):,}"
    if kind == "pct":
        return f"{100.0 * value:.1f} %"
    if kind == "signed_pct":
        return f"{100.0 * value:+.2f} %"
    if kind == "sj":
        return f"{value:.3f}"
    if kind == "s":
        return f"{value:.1f}"
    if kind == "mb":
        return f"{value:.0f}"
    return str(value)


def cmd_table(args):
    records = []
    with open(args.records) as f:
        for line in f:
            if line.strip():
                records.append(json.loads(line))
    print("| model | triangles | target | tool | cells | hex share | inverted | min SJ | mean SJ "
          "| volume change | time s | peak RSS MB |")
    print("|---|---:|---:|---|---:|---:|---:|---:|---:|---:|---:|---:|")
    for r in records:
        bad = sorted({x for x in r.get("exit_statuses", []) if x != 0 and x is not None})
        failed = "" if r.get("ok", True) else f" (exit {', '.join(map(str, bad)) or '?'})"
        print(f"| {r['model']} | {fmt(r['triangles'], 'int')} | {fmt(r['target'], 'int')} | {r['tool']}{failed} "
              f"| {fmt(r.get('cells'), 'int')} | {fmt(r.get('hex_share'), 'pct')} | {fmt(r.get('inverted'), 'int')} "
              f"| {fmt(r.get('min_sj'), 'sj')} | {fmt(r.get('mean_sj'), 'sj')} "
              f"| {fmt(r.get('volume_change'), 'signed_pct')} | {fmt(r.get('seconds'), 's')} "
              f"| {fmt(r.get('peak_rss_mb'), 'mb')} |")
    print()
    print("| model | target | snappy / hexsheet time | goal (issue 5) |")
    print("|---|---:|---:|---|")
    pairs = {}
    for r in records:
        pairs.setdefault((r["model"], r["target"]), {})[r["tool"]] = r
    for (model, target), tools in pairs.items():
        s, h = tools.get("snappyHexMesh"), tools.get("hexsheet")
        if s and h and s.get("seconds") and h.get("seconds"):
            ratio = s["seconds"] / h["seconds"]
            note = "".join(f" ({name} exited non-zero)" for name, r in (("snappy", s), ("hexsheet", h)) if not r.get("ok"))
            print(f"| {model} | {fmt(target, 'int')} | {ratio:.2f}×{note} | ≥ 3× {'met' if ratio >= 3 else 'not met'} |")
        else:
            print(f"| {model} | {fmt(target, 'int')} | — ({'no hexsheet run' if not h else 'no snappy run' if not s else 'no time'}) | ≥ 3× |")
    print()
    print("Details:")
    print()
    print("| model | target | tool | stages s | genus surface → mesh | checkMesh | SJ from | other |")
    print("|---|---:|---|---|---|---|---|---|")
    for r in records:
        stages = ", ".join(f"{k} {v:.1f}" for k, v in (r.get("stage_seconds") or {}).items() if v is not None)
        if len(r.get("round_seconds") or []) > 1:
            stages += "; rounds " + ", ".join(f"{v:.1f}" for v in r["round_seconds"])
        check = r.get("checkmesh")
        verdict = "—" if not check else ("Mesh OK" if check["mesh_ok"] else f"{check['failed_checks']} failed")
        other = []
        if r["tool"] == "snappyHexMesh":
            py, hs = r.get("sj_python"), r.get("sj_hexsheet")
            if py and hs and "error" not in hs:
                other.append(f"python SJ min {py['min']:.4f} / mean {py['mean']:.4f} / inverted {py['inverted']}")
            elif hs and "error" in hs:
                other.append(f"no hexsheet quality: {hs['error'][:120]}")
            if r.get("features"):
                other.append(f"features {r['features']}")
            if r.get("other_patches"):
                other.append(f"faces on other patches {r['other_patches']}")
        else:
            check = r.get("check") or {}
            if check.get("sj"):
                c = check["sj"]
                other.append(f"python SJ of the output min {c['min']:.4f} / mean {c['mean']:.4f} / inverted {c['inverted']}")
            if check.get("cell_types") and set(check["cell_types"]) != {"hexahedron"}:
                other.append(f"cell types {check['cell_types']}")
            if r.get("hausdorff_relative") is not None:
                other.append(f"Hausdorff {100.0 * r['hausdorff_relative']:.2f} % of diagonal")
            if r.get("reported_seconds") is not None:
                other.append(f"own total {r['reported_seconds']:.1f} s")
            if r.get("error"):
                other.append(r["error"])
        genus = f"{r.get('surface_genus')} → {fmt(r.get('mesh_genus'), 'str')}"
        topo = r.get("boundary_topology") or (r.get("check") or {}).get("boundary_topology") or {}
        if topo.get("components", 1) > 1:
            genus += f" ({topo['components']} boundary surfaces)"
        if topo.get("nonmanifold_edges") or topo.get("open_edges"):
            genus += f" ({topo.get('nonmanifold_edges', 0)} non-manifold, {topo.get('open_edges', 0)} open edges)"
        if topo.get("pinch_vertices"):
            genus += f" ({topo['pinch_vertices']} pinch points)"
        pieces = (r.get("check") or {}).get("solid_components") or (r.get("checkmesh") or {}).get("regions")
        if pieces and pieces > 1:
            genus += f", {pieces} solid pieces"
        print(f"| {r['model']} | {fmt(r['target'], 'int')} | {r['tool']} | {stages or '—'} | {genus} | {verdict} "
              f"| {r.get('sj_source', 'own JSON' if r['tool'] == 'hexsheet' else '—')} | {'; '.join(other)} |")


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    sub = parser.add_subparsers(dest="command", required=True)
    p = sub.add_parser("prepare")
    p.add_argument("--model", required=True)
    p.add_argument("--cells", type=int, required=True)
    p.add_argument("--template")
    p.add_argument("--case")
    p.add_argument("--features", choices=["implicit", "explicit", "none"], default="implicit")
    p.add_argument("--nsolveiter", type=int, default=100)
    p.set_defaults(func=cmd_prepare)
    p = sub.add_parser("snappy")
    p.add_argument("--case", required=True)
    p.add_argument("--surface", required=True)
    p.add_argument("--checkmesh", required=True)
    p.add_argument("--time", nargs="+", required=True)
    p.add_argument("--hexsheet")
    p.set_defaults(func=cmd_snappy)
    p = sub.add_parser("hexsheet")
    p.add_argument("--surface", required=True)
    p.add_argument("--json", required=True)
    p.add_argument("--time", nargs="+", required=True)
    p.add_argument("--cells", type=int, required=True)
    p.add_argument("--mesh", help="hexsheet's output mesh, checked independently")
    p.set_defaults(func=cmd_hexsheet)
    p = sub.add_parser("table")
    p.add_argument("records")
    p.set_defaults(func=cmd_table)
    args = parser.parse_args()
    args.func(args)


if __name__ == "__main__":
    main()
