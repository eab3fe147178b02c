#!/usr/bin/env python3
"""Writes the example surfaces of hexsheet as OFF files (closed, outward-oriented triangle meshes).

  make_surface.py bumpy-torus OUT.off [--resolution N]   a torus with a rippled tube (genus 1)
  make_surface.py blob OUT.off [--resolution N]          a lumpy sphere (genus 0)

Generated rather than shipped, so the repository holds no mesh data; no dependency beyond Python 3.
"""
import argparse
import math
import sys


def bumpy_torus(n):
    """Torus of radius 1 whose tube radius ripples: r = 0.4 (1 + 0.15 sin(3 u) cos(2 v))."""
    nu, nv = 2 * n, n
    points = []
    for i in range(nu):
        u = 2 * math.pi * i / nu
        for j in range(nv):
            v = 2 * math.pi * j / nv
            r = 0.4 * (1 + 0.15 * math.sin(3 * u) * math.cos(2 * v))
            points.append(((1 + r * math.cos(v)) * math.cos(u), (1 + r * math.cos(v)) * math.sin(u), r * math.sin(v)))
    tris = []
    for i in range(nu):
        for j in range(nv):
            a, b = i * nv + j, ((i + 1) % nu) * nv + j
            c, d = ((i + 1) % nu) * nv + (j + 1) % nv, i * nv + (j + 1) % nv
            tris += [(a, b, c), (a, c, d)]
    return points, tris


def blob(n):
    """A sphere with lumps: radius 1 + 0.2 sin(3 theta) cos(4 phi) + 0.1 cos(5 theta)."""
    nt, nphi = n, 2 * n
    points = [(0.0, 0.0, 1.0 + 0.1)]  # north pole: theta = 0 gives 1 + 0 + 0.1
    for i in range(1, nt):
        t = math.pi * i / nt
        for j in range(nphi):
            p = 2 * math.pi * j / nphi
            r = 1 + 0.2 * math.sin(3 * t) * math.cos(4 * p) + 0.1 * math.cos(5 * t)
            points.append((r * math.sin(t) * math.cos(p), r * math.sin(t) * math.sin(p), r * math.cos(t)))
    points.append((0.0, 0.0, -(1.0 - 0.1)))  # south pole: cos(5 pi) = -1
    south = len(points) - 1
    ring = lambda i, j: 1 + (i - 1) * nphi + j % nphi
    tris = [(0, ring(1, j), ring(1, j + 1)) for j in range(nphi)]
    for i in range(1, nt - 1):
        for j in range(nphi):
            tris += [(ring(i, j), ring(i + 1, j), ring(i + 1, j + 1)), (ring(i, j), ring(i + 1, j + 1), ring(i, j + 1))]
    tris += [(south, ring(nt - 1, j + 1), ring(nt - 1, j)) for j in range(nphi)]
    return points, tris


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("shape", choices=["bumpy-torus", "blob"])
    parser.add_argument("output")
    parser.add_argument("--resolution", type=int, default=60, help="samples around the short direction (default 60)")
    args = parser.parse_args()
    if args.resolution < 3:
        parser.error("--resolution must be at least 3")
    points, tris = (bumpy_torus if args.shape == "bumpy-torus" else blob)(args.resolution)
    try:
        with open(args.output + ".tmp", "w") as f:
            f.write("OFF\n%d %d 0\n" % (len(points), len(tris)))
            f.writelines("%.9g %.9g %.9g\n" % p for p in points)
            f.writelines("3 %d %d %d\n" % t for t in tris)
        import os
        os.replace(args.output + ".tmp", args.output)
    except OSError as e:
        sys.exit("make_surface.py: cannot write %s: %s" % (args.output, e))


if __name__ == "__main__":
    main()
