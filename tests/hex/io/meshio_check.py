#!/usr/bin/env python3
"""Reads MESH with meshio and compares it with REFERENCE (points and hexahedra written by the C++
test). Usage: meshio_check.py MESH REFERENCE [CELL_ARRAYS]; CELL_ARRAYS is a comma-separated list
of cell-data names that must be present. Exits 0 on agreement, 1 with a reason otherwise."""
import sys

import meshio
import numpy as np


def main():
    mesh_path, reference_path = sys.argv[1], sys.argv[2]
    wanted = [n for n in (sys.argv[3] if len(sys.argv) > 3 else "").split(",") if n]
    with open(reference_path) as f:
        n_points, n_hexes = map(int, f.readline().split())
        points = np.array([list(map(float, f.readline().split())) for _ in range(n_points)]).reshape(-1, 3)
        hexes = np.array([list(map(int, f.readline().split())) for _ in range(n_hexes)], dtype=np.int64).reshape(-1, 8)
    mesh = meshio.read(mesh_path)
    got_points = np.asarray(mesh.points, dtype=float)
    if got_points.shape[1] == 2:
        got_points = np.hstack([got_points, np.zeros((len(got_points), 1))])
    if got_points.shape != points.shape:
        sys.exit(f"points: meshio read {got_points.shape}, expected {points.shape}")
    if not np.allclose(got_points, points, rtol=1e-12, atol=1e-12):
        i = int(np.argmax(np.abs(got_points - points).max(axis=1)))
        sys.exit(f"point {i}: meshio read {got_points[i]}, expected {points[i]}")
    blocks = [c for c in mesh.cells if c.type == "hexahedron"]
    others = [c.type for c in mesh.cells if c.type != "hexahedron"]
    if others:
        sys.exit(f"unexpected cell blocks {others}")
    got_hexes = np.vstack([np.asarray(b.data, dtype=np.int64) for b in blocks]) if blocks else np.zeros((0, 8), np.int64)
    if got_hexes.shape != hexes.shape or not (got_hexes == hexes).all():
        sys.exit(f"hexahedra differ: meshio read {got_hexes.shape}, expected {hexes.shape}")
    for name in wanted:
        if name not in mesh.cell_data:
            sys.exit(f"cell data '{name}' missing; meshio sees {sorted(mesh.cell_data)}")
        total = sum(len(a) for a in mesh.cell_data[name])
        if total != n_hexes:
            sys.exit(f"cell data '{name}' has {total} values for {n_hexes} hexes")
    print(f"meshio {meshio.__version__}: {n_points} points, {n_hexes} hexahedra agree")


if __name__ == "__main__":
    main()
