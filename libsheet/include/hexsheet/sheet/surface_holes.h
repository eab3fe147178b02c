// The holes of an open triangle surface: each closed curve of boundary edges (edges with one
// triangle, after welding vertices at the same position), with its length and extent, and which
// triangle edges and corners lie on which hole's rim.
//
// The surface -> hex pipeline needs it where a hole is wider than a cell: the generalised winding
// number closes the hole (the mesh spans it), but there is no surface there to place the mesh's
// boundary nodes on, and projected onto the rim they fold the hexes over the hole (lion.off at
// 30k hexes: 2,941 inverted after the placement's smoothing, 40 left after the optimiser).
// `SurfaceHoles::hole_at` tells the placement which nodes' closest points lie on a rim.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "hexsheet/hex/vec3.h"
#include "hexsheet/opt/triangle_surface.h"

namespace hexsheet {

/// One hole: a connected set of boundary edges (two rims touching at a vertex are one hole).
struct SurfaceHole {
    std::size_t edges = 0;   ///< boundary edges around it
    double length = 0.0;     ///< their total length
    Vec3 box_min, box_max;   ///< the bounding box of its rim
    /// The diagonal of that box: how wide the hole is.
    double width() const;
};

struct SurfaceHoles {
    std::vector<SurfaceHole> holes;
    /// Per triangle and edge (i -> i+1): the hole that edge bounds, or -1.
    std::vector<std::array<std::int32_t, 3>> edge_hole;
    /// Per triangle and corner: a hole whose rim passes through that vertex, or -1.
    std::vector<std::array<std::int32_t, 3>> corner_hole;

    /// The hole whose rim holds `q` (a closest point of the surface the holes were found on:
    /// on one of its triangle's rim edges or rim corners, within a millionth of the edge's
    /// length), or -1 when q is inside the surface's triangles.
    std::int32_t hole_at(const SurfacePoint& q, std::span<const Vec3> points, std::span<const std::array<std::int32_t, 3>> triangles) const;
};

/// Finds the holes (O(T log T)). A closed surface has none.
SurfaceHoles find_surface_holes(std::span<const Vec3> points, std::span<const std::array<std::int32_t, 3>> triangles);

}  // namespace hexsheet
